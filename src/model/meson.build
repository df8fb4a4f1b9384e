# Sources of the model stage (owner: see docs/architecture.md).
ro_sources += files(
  'equilibrium.c',
  'model.c',
  'model_hess_diff.c',
  'wagon2.c',
  'wagon2_contact.c',
  'wagon2_kin.c',
  'wagon2_params.c',
  'wagon2_susp.c',
)
