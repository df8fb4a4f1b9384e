# Whole solves from a problem file (pipeline.h, shoot.h, compare.h).
ro_sources += files(
  'solve.c',
  'shoot.c',
  'shoot_eval.c',
  'shoot_metric.c',
  'shoot_nm.c',
  'compare.c',
)
