# Benchmarks: programs that print figures (never timed unit tests).  Run them from the
# build directory, e.g. `build/bench/bench_validation`.  Clients of the public API
# (include/ only, the shared librailopt).
executable('bench_validation', 'validation.c',
  dependencies: [railopt_dep, m_dep])
executable('bench_geometry', 'bench_geometry.c',
  dependencies: [railopt_dep, m_dep])
executable('bench_wagon2', 'bench_wagon2.c',
  dependencies: [railopt_dep, gsl_dep, m_dep])
executable('bench_sim', 'bench_sim.c',
  dependencies: [railopt_dep, m_dep])
executable('bench_solve', ['bench_solve.c', 'child.c'],
  dependencies: [railopt_dep, m_dep])
executable('bench_shoot', ['bench_shoot.c', 'shootkit.c'],
  dependencies: [railopt_dep, m_dep])
executable('bench_sens', 'bench_sens.c',
  dependencies: [railopt_dep, gsl_dep, m_dep])
# bench_hess --kkt calls MUMPS itself (the sequential build Debian's Ipopt links)
mumps_deps = [cc.find_library('dmumps_seq'), cc.find_library('mumps_common_seq'),
              cc.find_library('mpiseq_seq')]
executable('bench_hess', ['bench_hess.c', 'kkt_layout.c'],
  dependencies: [railopt_dep, m_dep, mumps_deps])
executable('bench_vehicle', 'bench_vehicle.c',
  dependencies: [railopt_dep, m_dep])
executable('bench_refine', ['bench_refine.c', 'child.c', 'shootkit.c'],
  dependencies: [railopt_dep, m_dep])
executable('bench_contact', 'bench_contact.c',
  dependencies: [railopt_dep, m_dep])
executable('bench_scenarios', 'bench_scenarios.c',
  dependencies: [railopt_dep, m_dep])
