# CUnit test programs.  Each entry: [name, [sources], suite].  Long cases go in
# suite 'slow' (kept out of .ci/run only when a faster test covers the same code).
test_env = environment()
test_env.set('RAILOPT_SOURCE_ROOT', meson.project_source_root())

ro_tests = []

# --- util -----------------------------------------------------------------
ro_tests += [['util', ['test_util.c'], 'fast']]

# --- geometry (issue 2) ---------------------------------------------------
ro_tests += [['geometry', ['test_geometry.c'], 'fast']]
ro_tests += [['bc', ['test_bc.c'], 'fast']]


# --- problem files and CLI (issue 2) ---------------------------------------
# test_cli runs the built railopt binary, found through RAILOPT_CLI.
test_env.set('RAILOPT_CLI', railopt_exe.full_path())
ro_tests += [['problem', ['test_problem.c', 'pkit.c'], 'fast']]
ro_tests += [['fileio', ['test_fileio.c', 'pkit.c'], 'fast']]
ro_tests += [['cli', ['test_cli.c', 'pkit.c'], 'fast']]


# --- model (issue 3) ------------------------------------------------------
ro_tests += [['wagon2', ['test_wagon2.c'], 'fast']]
ro_tests += [['vehicle', ['test_vehicle.c'], 'fast']]


# --- simulation (issue 3) -------------------------------------------------
ro_tests += [['sim', ['test_sim.c'], 'fast']]
ro_tests += [['simulate_cli', ['test_simulate_cli.c', 'pkit.c'], 'fast']]


# --- transcription and NLP (issue 4) ----------------------------------------
ro_tests += [['colloc', ['test_colloc.c'], 'fast']]
ro_tests += [['design', ['test_design.c'], 'fast']]
ro_tests += [['hessian', ['test_hessian.c'], 'fast']]
ro_tests += [['solve_cli', ['test_solve_cli.c', 'pkit.c'], 'fast']]
ro_tests += [['validate_cli', ['test_validate_cli.c', 'pkit.c'], 'fast']]


# --- shooting, comparison, sweep (issue 5) ---------------------------------
ro_tests += [['shoot', ['test_shoot.c', 'pkit.c'], 'fast']]
ro_tests += [['sweep', ['test_sweep.c', 'pkit.c'], 'fast']]


foreach t : ro_tests
  exe = executable('test_' + t[0], t[1] + ['testkit.c'],
    include_directories: inc,
    dependencies: [railopt_dep, cunit_dep])
  test(t[0], exe, suite: t[2], env: test_env, timeout: 600,
    workdir: meson.project_source_root())
endforeach
