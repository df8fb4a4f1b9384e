# CUnit test programs.  Each entry: [name, [sources], suite, library].  Long cases go in
# suite 'slow' (kept out of .ci/run only when a faster test covers the same code;
# docs/testing.md lists them).
# library 'public': the test is a client of the public API (include/ only, the shared
# librailopt, as a program using the installed package); 'internal': it tests private
# pieces (src/*_impl.h) and links the static archive of the same objects
# (docs/architecture.md, "Public surface").
test_env_vars = {'RAILOPT_SOURCE_ROOT': meson.project_source_root(),
                 'RAILOPT_PROJECT_VERSION': meson.project_version()}

# Sanitizer builds (-Db_sanitize=address,undefined: build-asan of tools/test,
# docs/testing.md): leaks checked, and any ASan, LSan or UBSan report ends the program
# with a non-zero status (GCC's UBSan otherwise prints and continues: exit 0).  Leaks in
# the uninstrumented third-party libraries only are suppressed (tests/lsan.supp).
san_env = {}
if get_option('b_sanitize') != 'none'
  san_env = {
    'ASAN_OPTIONS': 'detect_leaks=1:halt_on_error=1:abort_on_error=0:print_summary=1',
    'UBSAN_OPTIONS': 'halt_on_error=1:print_stacktrace=1:print_summary=1',
    'LSAN_OPTIONS': 'suppressions=' + meson.current_source_dir() / 'lsan.supp' +
                    ':print_suppressions=0',
  }
endif
test_env_vars += san_env
script_env = environment(san_env)

ro_tests = []

# --- util -----------------------------------------------------------------
ro_tests += [['util', ['test_util.c'], 'fast', 'public']]

# --- geometry (issue 2) ---------------------------------------------------
ro_tests += [['geometry', ['test_geometry.c'], 'fast', 'public']]
ro_tests += [['bc', ['test_bc.c'], 'fast', 'public']]
ro_tests += [['setout', ['test_setout.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['spline', ['test_spline.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['ifc', ['test_ifc.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['contact', ['test_contact.c'], 'fast', 'public']]
ro_tests += [['contact_smooth', ['test_contact_smooth.c'], 'fast', 'public']]


# --- problem files and CLI (issue 2) ---------------------------------------
# test_cli runs the built railopt binary, found through RAILOPT_CLI.
test_env_vars += {'RAILOPT_CLI': railopt_exe.full_path()}
test_env = environment(test_env_vars)
ro_tests += [['problem', ['test_problem.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['fileio', ['test_fileio.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['cli', ['test_cli.c', 'pkit.c'], 'fast', 'public']]


# --- model (issue 3) ------------------------------------------------------
ro_tests += [['wagon2', ['test_wagon2.c'], 'fast', 'internal']]
ro_tests += [['vehicle', ['test_vehicle.c'], 'fast', 'internal']]
ro_tests += [['vehicle_kin', ['test_vehicle_kin.c'], 'fast', 'internal']]


# --- simulation (issue 3) -------------------------------------------------
ro_tests += [['sim', ['test_sim.c'], 'fast', 'public']]
ro_tests += [['comfort', ['test_comfort.c'], 'fast', 'public']]
ro_tests += [['sim_generic', ['test_sim_generic.c'], 'fast', 'public']]
ro_tests += [['simulate_cli', ['test_simulate_cli.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['vehicle_cli', ['test_vehicle_cli.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['profile_cli', ['test_profile_cli.c', 'pkit.c'], 'fast', 'public']]


# --- transcription and NLP (issue 4) ----------------------------------------
ro_tests += [['colloc', ['test_colloc.c'], 'fast', 'internal']]
ro_tests += [['design', ['test_design.c'], 'fast', 'public']]
ro_tests += [['spline_solve', ['test_spline_solve.c'], 'fast', 'public']]
ro_tests += [['refine', ['test_refine.c'], 'fast', 'internal']]
# refine_case2 (slow): case 2 refined to mesh_tol; covered by refine (the refinement
# loop to mesh_tol on abs-sine, every scheme; warm starts on case 2).
ro_tests += [['refine_case2', ['test_refine_case2.c'], 'slow', 'public']]
ro_tests += [['hessian', ['test_hessian.c'], 'fast', 'public']]
ro_tests += [['obj_terms', ['test_obj_terms.c', 'pkit.c'], 'fast', 'internal']]
ro_tests += [['solve_cli', ['test_solve_cli.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['free_length', ['test_free_length.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['multistart', ['test_multistart.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['pareto', ['test_pareto.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['validate_cli', ['test_validate_cli.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['ocp_terms', ['test_ocp_terms.c'], 'fast', 'public']]
ro_tests += [['sensitivity', ['test_sensitivity.c'], 'fast', 'public']]


# --- shooting, comparison, sweep (issue 5) ---------------------------------
ro_tests += [['shoot', ['test_shoot.c', 'pkit.c'], 'fast', 'public']]
ro_tests += [['sweep', ['test_sweep.c', 'pkit.c'], 'fast', 'public']]


# --- allocation failures: every allocation of a load and a small solve (issue 11) ---
ro_tests += [['nomem', ['test_nomem.c', 'pkit.c'], 'fast', 'public']]

# Programs whose long cases are split off (tk_main, tests/testkit.h): the test NAME runs
# the fast cases, NAME_slow (suite 'slow', `test_NAME --slow`) the long ones.  Each long
# case and the fast case that covers the same code:
#   shoot_slow   QF1 gradient, every column      <- shoot: the same check, 2 columns
#   design_slow  design NLP derivatives, every   <- design: the same check on a sample
#                column, every scheme               of 40 columns, every scheme
#   profile_cli_slow  compare with the profile   <- profile_cli: solve and shoot with it
#                coach (40 s CPU on case 2)       (and simulate_cli: simulate)
#   shoot_slow   Nelder-Mead restart, comparison <- shoot: the same tests on case 2's
#                on case 2                          short variant (tests/data/)
#   sim_slow     all 24 seed cases at three      <- sim: all 24 at rtol 1e-6, the two
#                tolerances                         regression cases at all three
ro_split = ['shoot', 'design', 'profile_cli', 'sim']

# tools/test runs each test of the suite 'fast' once (docs/testing.md section 2): in the
# sanitizer build (build-asan/) all of it but the suite 'noasan', and in the plain build/
# the suite 'plain', which is 'noasan' plus the tests of what the sanitizer build compiles
# differently (ad.c's constant-stride and AVX2 kernels of the vehicle models' tape:
# vehicle, vehicle_kin, run in both builds).  'noasan' holds the programs whose sanitized
# run does not fit CI's 10 minutes beside the rest (measured: 541 s CPU sanitized against
# 130 s plain, docs/testing.md section 2) and the scripts exports, doc-refs and layers,
# which run no railopt code (symbols, docs, object files of the shipped build).
# `tools/test --asan-all` sanitizes 'noasan' too; `tools/test --no-asan` runs the whole
# suite 'fast' in build/.  A new test is sanitized unless it is listed here.
ro_noasan = ['solve_cli', 'free_length', 'shoot', 'sensitivity', 'profile_cli', 'pareto',
             'sim', 'vehicle_cli', 'sweep', 'multistart', 'spline_solve']
# Programs whose costly solve cases run in the plain build only (`NAME_plain`, suites
# 'noasan' and 'plain', TK_CASES = the listed cases), the rest sanitized as NAME
# (TK_CASES = '!' + the list): each listed case's code is sanitized by the cheap cases
# named beside it.
#   obj_terms  mixed kinds on case02-short, worst case of two speeds / of two identical
#              scenarios, two objective scenarios of weight 0.5  <- obj_terms: mixed kinds'
#              and the worst case's values and derivatives on every validation problem,
#              one term of weight 2 (a whole solve with terms), the worst case's report
#   comfort    QF2, the roll term of P_CT and P_CT as objective and bound (five solves of
#              the short case 2)  <- comfort: the wrapper's Jacobians and Hessian, its
#              filters in CVODES; obj_terms: composite rows and windows (P_CT's rows)
ro_part = {'obj_terms': 'on case02-short|of two speeds|of two identical|of weight 0.5',
           'comfort': 'QF2, the roll term'}
ro_plain = ['vehicle', 'vehicle_kin']
# The longest programs start first (meson's priority: the first of this list highest), so
# that with two at a time none of them is the tail of a run (the clean-clone CI's nomem and
# design came last: 587 s; on 2026-12-18 obj_terms, 60 s sanitized, started last and ran
# alone for 55 s: 572 s).  Ordered by the measured cost of the run each is in
# (docs/testing.md section 2): sanitized, then plain.
ro_first = ['refine', 'design', 'obj_terms', 'nomem', 'vehicle', 'solve_cli',
            'shoot', 'vehicle_cli', 'obj_terms_plain', 'pareto', 'free_length', 'sensitivity',
            'comfort_plain', 'sweep']

test_deps = {
  'public': [railopt_dep, cunit_dep, cjson_dep, gsl_dep, m_dep],
  'internal': [railopt_internal_dep, cunit_dep],
}
foreach t : ro_tests
  exe = executable('test_' + t[0], t[1] + ['testkit.c'],
    dependencies: test_deps[t[3]])
  suites = [t[2]]
  if ro_noasan.contains(t[0])
    suites += ['noasan', 'plain']
  elif ro_plain.contains(t[0])
    suites += ['plain']
  endif
  prio = 0
  rank = ro_first.length()
  foreach f : ro_first
    prio = f == t[0] ? 10 + rank : prio
    rank = rank - 1
  endforeach
  env = test_env
  if ro_part.has_key(t[0])
    env = environment(test_env_vars + {'TK_CASES': '!' + ro_part[t[0]]})
    rank = ro_first.length()
    pprio = 0
    foreach f : ro_first
      pprio = f == t[0] + '_plain' ? 10 + rank : pprio
      rank = rank - 1
    endforeach
    test(t[0] + '_plain', exe, suite: [t[2], 'noasan', 'plain'], priority: pprio,
      env: environment(test_env_vars + {'TK_CASES': ro_part[t[0]]}),
      timeout: 600, workdir: meson.project_source_root())
  endif
  test(t[0], exe, suite: suites, env: env, priority: prio,
    timeout: 600, workdir: meson.project_source_root())
  if ro_split.contains(t[0])
    test(t[0] + '_slow', exe, args: ['--slow'], suite: 'slow', env: test_env,
      timeout: 600, workdir: meson.project_source_root())
  endif
endforeach


# --- public surface: the shared library exports exactly what include/ declares -------
test('exports', find_program(meson.project_source_root() / 'tools' / 'check-exports'),
  args: [librailopt, meson.project_source_root() / 'include',
         meson.project_build_root() / 'include'],
  env: script_env, suite: ['fast', 'noasan', 'plain'], timeout: 300, workdir: meson.project_source_root())

# --- determinism: the same solve twice gives the same results (issue 11 point 23) ---
# (sanitized in tools/test: its two CLI solves run railopt's code; 17 s CPU under ASan)
test('determinism', find_program(meson.project_source_root() / 'tools' / 'check-determinism'),
  args: [railopt_exe, meson.project_source_root() / 'problems' / 'zboinski2021' / 'case02.ini'],
  env: script_env, suite: 'fast', priority: 5, timeout: 300,
  workdir: meson.project_source_root())

# --- doc-refs: every docs/<name>.md that a source comment cites exists ------------
test('doc-refs', find_program(meson.project_source_root() / 'tools' / 'check-doc-refs'),
  args: [meson.project_source_root()], env: script_env, suite: ['fast', 'noasan', 'plain'],
  timeout: 300, workdir: meson.project_source_root())

# --- layers: the folders of src/ call each other one way only; each public header ---
# --- declares the functions of one folder ---------------------------------------
test('layers', find_program(meson.project_source_root() / 'tools' / 'check-layers'),
  args: [meson.project_build_root() / 'librailopt_internal.a.p',
         meson.project_source_root() / 'src', meson.project_source_root() / 'include',
         meson.project_build_root() / 'include'],
  depends: ro_internal, env: script_env, suite: ['fast', 'noasan', 'plain'], timeout: 300, workdir: meson.project_source_root())

# --- fuzz: the problem-file and vehicle-file readers over a seed corpus and ---------
# --- deterministic mutations of it (issue 11 point 21; docs/robustness.md) ----------
fuzz_corpus = [meson.project_source_root() / 'problems' / 'zboinski2021',
               meson.project_source_root() / 'problems' / 'vehicles',
               meson.project_source_root() / 'tests' / 'fuzz' / 'corpus']
fuzz_replay = executable('fuzz_replay',
  ['fuzz/fuzz_replay.c', 'fuzz/fuzz_readers.c'], dependencies: [railopt_dep])
test('fuzz_replay', fuzz_replay, args: ['-n', '5000'] + fuzz_corpus, suite: 'fast', priority: 5,
  env: test_env, timeout: 300, workdir: meson.project_source_root())
if get_option('fuzz')
  executable('fuzz_readers', ['fuzz/fuzz_main.c', 'fuzz/fuzz_readers.c'],
    dependencies: [railopt_dep], c_args: ['-fsanitize=fuzzer'],
    link_args: ['-fsanitize=fuzzer'])
endif
