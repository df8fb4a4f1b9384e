# Sources of the problem stage: problem files (docs/problem-file.md).
ro_sources += files(
  'case_list.c',
  'param.c',
  'problem.c',
  'read_coefficients.c',
  'read_boundary.c',
  'read_curve.c',
  'read_meta.c',
  'read_numerics.c',
  'read_objective.c',
  'read_pct.c',
  'read_route.c',
  'read_sizes.c',
  'read_vehicle.c',
)
