# CUnit test programs.  Each entry: [name, [sources], suite, library].  Long cases go in
# suite 'slow' (kept out of .ci/run only when a faster test covers the same code).
# library 'public': the test is a client of the public API (include/ only, the shared
# librailopt, as a program using the installed package); 'internal': it tests private
# pieces (src/*_impl.h) and links the static archive of the same objects
# (docs/architecture.md, "Public surface").
test_env = environment()
test_env.set('RAILOPT_SOURCE_ROOT', meson.project_source_root())
test_env.set('RAILOPT_PROJECT_VERSION', meson.project_version())

ro_tests = []

# --- util -----------------------------------------------------------------
ro_tests += [['util', ['test_util.c'], 'fast', 'public']]

# --- geometry (issue 2) ---------------------------------------------------
ro_tests += [['geometry', ['test_geometry.c'], 'fast', 'public']]
ro_tests += [['bc', ['test_bc.c'], 'fast', 'public']]
ro_tests += [['contact', ['test_contact.c'], 'fast', 'public']]


# --- problem files and CLI (issue 2) ---------------------------------------
# test_cli runs the built railopt binary, found through RAILOPT_CLI.
test_env.set('RAILOPT_CLI', railopt_exe.full_path())
ro_tests += [['problem', ['test_problem.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['fileio', ['test_fileio.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['cli', ['test_cli.c', 'pkit.c'], 'fast', 'public']]


# --- model (issue 3) ------------------------------------------------------
ro_tests += [['wagon2', ['test_wagon2.c'], 'fast', 'internal']]
ro_tests += [['vehicle', ['test_vehicle.c'], 'fast', 'internal']]
ro_tests += [['vehicle_kin', ['test_vehicle_kin.c'], 'fast', 'internal']]


# --- simulation (issue 3) -------------------------------------------------
ro_tests += [['sim', ['test_sim.c'], 'fast', 'public']]
ro_tests += [['sim_generic', ['test_sim_generic.c'], 'fast', 'public']]
ro_tests += [['simulate_cli', ['test_simulate_cli.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['vehicle_cli', ['test_vehicle_cli.c', 'pkit.c'], 'fast', 'public']]


# --- transcription and NLP (issue 4) ----------------------------------------
ro_tests += [['colloc', ['test_colloc.c'], 'fast', 'internal']]
ro_tests += [['design', ['test_design.c'], 'fast', 'public']]
ro_tests += [['refine', ['test_refine.c'], 'fast', 'internal']]
ro_tests += [['refine_case2', ['test_refine_case2.c'], 'slow', 'public']]
ro_tests += [['hessian', ['test_hessian.c'], 'fast', 'public']]
ro_tests += [['solve_cli', ['test_solve_cli.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['validate_cli', ['test_validate_cli.c', 'pkit.c'], 'fast', 'public']]


# --- shooting, comparison, sweep (issue 5) ---------------------------------
ro_tests += [['shoot', ['test_shoot.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['sweep', ['test_sweep.c', 'pkit.c'], 'fast', 'public']]


test_deps = {
  'public': [railopt_dep, cunit_dep, cjson_dep, gsl_dep, m_dep],
  'internal': [railopt_internal_dep, cunit_dep],
}
foreach t : ro_tests
  exe = executable('test_' + t[0], t[1] + ['testkit.c'],
    dependencies: test_deps[t[3]])
  test(t[0], exe, suite: t[2], env: test_env, timeout: 600,
    workdir: meson.project_source_root())
endforeach


# --- public surface: the shared library exports exactly what include/ declares -------
test('exports', find_program(meson.project_source_root() / 'tools' / 'check-exports'),
  args: [librailopt, meson.project_source_root() / 'include',
         meson.project_build_root() / 'include'],
  suite: 'fast', workdir: meson.project_source_root())

# --- determinism: the same solve twice gives the same results (issue 11 point 23) ---
test('determinism', find_program(meson.project_source_root() / 'tools' / 'check-determinism'),
  args: [railopt_exe, meson.project_source_root() / 'problems' / 'zboinski2021' / 'case02.ini'],
  suite: 'fast', workdir: meson.project_source_root())

# --- doc-refs: every docs/<name>.md that a source comment cites exists ------------
test('doc-refs', find_program(meson.project_source_root() / 'tools' / 'check-doc-refs'),
  args: [meson.project_source_root()], suite: 'fast', workdir: meson.project_source_root())

# --- layers: the folders of src/ call each other one way only; each public header ---
# --- declares the functions of one folder ---------------------------------------
test('layers', find_program(meson.project_source_root() / 'tools' / 'check-layers'),
  args: [meson.project_build_root() / 'librailopt_internal.a.p',
         meson.project_source_root() / 'src', meson.project_source_root() / 'include',
         meson.project_build_root() / 'include'],
  depends: ro_internal, suite: 'fast', workdir: meson.project_source_root())
