# Sources of the model stage (owner: see docs/architecture.md).
ro_sources += files(
  'equilibrium.c',
  'model.c',
  'stability.c',
  'model_hess_diff.c',
  'stack.c',
  'comfort_wrap.c',
  'wagon2.c',
  'wagon2_contact.c',
  'wagon2_kin.c',
  'wagon2_params.c',
  'wagon2_susp.c',
)

# The element-based vehicle models (vehicle.h; docs/vehicle-model.md).
ro_sources += files(
  'ad.c',
  'veh_body.c',
  'veh_check.c',
  'veh_contract.c',
  'veh_creep.c',
  'veh_elem.c',
  'veh_eval.c',
  'veh_file.c',
  'veh_info.c',
  'veh_frame.c',
  'veh_groups.c',
  'veh_layout.c',
  'veh_model.c',
  'veh_statics.c',
  'veh_wagon2.c',
  'veh_wheelset.c',
)
