# Whole solves from a problem file (pipeline.h) and sweeps over folders of them (sweep.h).
ro_sources += files(
  'solve.c',
  'case_list.c',
  'classify.c',
  'merge.c',
  'sweep.c',
  'sweep_case.c',
  'sweep_ref.c',
  'worker.c',
)
