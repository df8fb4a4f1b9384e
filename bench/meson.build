# Benchmarks: programs that print figures (never timed unit tests).  Run them from the
# build directory, e.g. `build/bench/bench_validation`.
executable('bench_validation', 'validation.c',
  include_directories: inc, dependencies: [railopt_dep])
executable('bench_geometry', 'bench_geometry.c',
  include_directories: inc, dependencies: [railopt_dep])
executable('bench_wagon2', 'bench_wagon2.c',
  include_directories: inc, dependencies: [railopt_dep])
executable('bench_sim', 'bench_sim.c',
  include_directories: inc, dependencies: [railopt_dep])
executable('bench_solve', 'bench_solve.c',
  include_directories: inc, dependencies: [railopt_dep])
executable('bench_shoot', 'bench_shoot.c',
  include_directories: inc, dependencies: [railopt_dep])
executable('bench_sens', 'bench_sens.c',
  include_directories: inc, dependencies: [railopt_dep, gsl_dep])
executable('bench_hess', 'bench_hess.c',
  include_directories: inc, dependencies: [railopt_dep])
