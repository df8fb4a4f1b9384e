# Whole solves from a problem file (pipeline.h, shoot.h, compare.h) and sweeps over
# folders of them (sweep.h).
ro_sources += files(
  'design_sim.c',
  'solve.c',
  'multistart.c',
  'multistart_draw.c',
  'feasibility.c',
  'solve_check.c',
  'solve_mesh.c',
  'solve_ocp.c',
  'warm.c',
  'shoot.c',
  'shoot_eval.c',
  'shoot_metric.c',
  'shoot_nm.c',
  'shoot_polish.c',
  'compare.c',
  'merge.c',
  'sweep.c',
  'sweep_case.c',
  'sweep_ref.c',
)
