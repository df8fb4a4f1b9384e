# Transcription: the OCP interface and direct collocation (docs/collocation.md).
ro_sources += files(
  'bounds.c',
  'colloc.c',
  'design_hess.c',
  'design_ocp.c',
  'eval.c',
  'guess.c',
  'hess.c',
  'layout.c',
  'mesh.c',
  'objective.c',
  'ocp.c',
  'ocp_check.c',
  'pattern.c',
  'scheme.c',
  'verify.c',
)
