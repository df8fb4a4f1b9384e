/* Tests of the collocation transcription and the Ipopt adapter on problems with known
 * optima (src/benchmarks/, docs/validation.md): derivatives entry by entry, optima
 * within the scheme's discretisation error with the observed order of convergence,
 * mesh construction, initial-guess interpolation, status mapping and options. */
#include "testkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "railopt/benchmarks.h"
#include "railopt/railopt.h"
#include "../src/transcription/colloc_impl.h"

typedef struct run {
  ro_solve_status status;
  int iters;
  double J, p, defect, kkt;
  ro_int nvar;
} run;

/* Solve a benchmark from its starting guess (ro_benchmark_solve), optionally checking
 * the derivatives at the guess first. */
static int solve_bench(const char *name, ro_scheme sch, double h, const ro_solver_settings *set,
                       ro_deriv_check *dc, run *out)
{
  ro_benchmark_run r;
  ro_error err;
  if (ro_benchmark_solve(name, sch, h, set, dc != NULL, &r, &err) != RO_OK) return -1;
  if (dc) *dc = r.deriv;
  out->status = r.status, out->iters = r.iterations, out->J = r.objective, out->p = r.p0;
  out->defect = r.defect, out->kkt = r.kkt, out->nvar = r.nvar;
  return 0;
}

static double ref_of(const char *name, int want_p)
{
  ro_ocp *o;
  ro_benchmark b;
  ro_error err;
  if (ro_benchmark_create(name, &o, &b, &err) != RO_OK) return NAN;
  ro_ocp_free(o);
  return want_p ? b.p_ref : b.J_ref;
}

/* Every Jacobian and Hessian entry of every benchmark and scheme at the guess. */
static void test_derivatives(void)
{
  const char *const *names = ro_benchmark_names();
  for (int k = 0; names[k]; k++)
    for (int sc = 0; sc < RO_SCHEME_COUNT; sc++) {
      ro_deriv_check dc;
      run r;
      ro_solver_settings set = ro_solver_settings_default();
      set.max_iter = 0;
      CU_ASSERT_EQUAL_FATAL(solve_bench(names[k], sc, 0.1 * (k == 4 ? 10 : 1), &set, &dc, &r), 0);
      CU_ASSERT(dc.jac_checked > 0);
      CU_ASSERT(dc.jac_worst <= 1e-6);
      CU_ASSERT_EQUAL(dc.jac_missing, 0);
      CU_ASSERT(dc.hess_worst <= 1e-6);
      CU_ASSERT_EQUAL(dc.hess_missing, 0);
    }
}

/* Observed orders q1 = log2(e(h)/e(h/2)) and q2 = log2(e(h/2)/e(h/4)) on a smooth
 * problem (Betts-Huffman's parameter, hypersensitive's objective).  q1 may still be
 * pre-asymptotic: it must reach the scheme's order less 0.5.  q2, on the finest pair, is
 * in the asymptotic range: within 0.5 of the order on either side (measured: 1.87 to
 * 2.00 for trapezoidal, 4.01 to 4.11 for Hermite-Simpson, 4.87 to 5.42 for Radau; the
 * finest errors, 2e-8 and above, are far from the solver's tolerance, so rounding does
 * not enter the ratio). */
static void check_order(const char *name, int use_p, ro_scheme sch, double h, double order,
                        double tol_fine)
{
  double ref = ref_of(name, use_p), e[3];
  for (int r = 0; r < 3; r++) {
    run out;
    CU_ASSERT_EQUAL_FATAL(solve_bench(name, sch, h / (1 << r), NULL, NULL, &out), 0);
    CU_ASSERT_EQUAL(out.status, RO_SOLVE_CONVERGED);
    CU_ASSERT(out.defect < 1e-9);
    e[r] = fabs((use_p ? out.p : out.J) - ref);
  }
  double q1 = log2(e[0] / e[1]), q2 = log2(e[1] / e[2]);
  printf("\n    %s %s: errors %.3e %.3e %.3e, observed order %.2f %.2f ", name,
         ro_scheme_name(sch), e[0], e[1], e[2], q1, q2);
  CU_ASSERT(q1 >= order - 0.5);
  CU_ASSERT(fabs(q2 - order) <= 0.5);
  CU_ASSERT(e[2] <= tol_fine);
}

static void test_order_betts_huffman(void)
{
  check_order("betts-huffman", 1, RO_SCHEME_TRAPEZOIDAL, 0.05, 2, 1e-3);
  check_order("betts-huffman", 1, RO_SCHEME_HERMITE_SIMPSON, 0.05, 4, 1e-7);
  check_order("betts-huffman", 1, RO_SCHEME_RADAU3, 0.1, 5, 1e-7);
}

static void test_order_hypersensitive(void)
{
  check_order("hypersensitive", 0, RO_SCHEME_TRAPEZOIDAL, 0.5, 2, 2e-2);
  check_order("hypersensitive", 0, RO_SCHEME_HERMITE_SIMPSON, 0.5, 4, 1e-5);
  check_order("hypersensitive", 0, RO_SCHEME_RADAU3, 1.0, 5, 1e-5);
}

/* Problems whose optima are polynomials the schemes represent exactly (min-energy,
 * target-line) or piecewise so on a mesh through the junctions 1/3, 2/3 of
 * Bryson-Denham: the optimum to the solver tolerance; trapezoidal converges at order 2. */
static void test_exact_problems(void)
{
  const char *names[] = {"min-energy", "target-line", "bryson-denham"};
  double hs[] = {0.1, 0.1, 1.0 / 30};
  for (int k = 0; k < 3; k++) {
    double ref = ref_of(names[k], 0);
    for (int sc = RO_SCHEME_HERMITE_SIMPSON; sc <= RO_SCHEME_RADAU3; sc++) {
      run out;
      CU_ASSERT_EQUAL_FATAL(solve_bench(names[k], sc, hs[k], NULL, NULL, &out), 0);
      CU_ASSERT_EQUAL(out.status, RO_SOLVE_CONVERGED);
      CU_ASSERT(fabs(out.J - ref) <= 1e-7 * fabs(ref));
      CU_ASSERT(out.iters < 30);
    }
    check_order(names[k], 0, RO_SCHEME_TRAPEZOIDAL, hs[k], 2, 0.05);
  }
}

static void test_mesh(void)
{
  double br[] = {0.3, 0.35}, *nodes = NULL;
  ro_int n = 0;
  ro_mesh_settings ms = ro_mesh_settings_default();
  ms.h_max = 0.1, ms.h_min = 0.01, ms.growth = 2.0;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_mesh_build(0.0, 1.0, br, 2, &ms, &nodes, &n, &err), RO_OK);
  int has1 = 0, has2 = 0;
  for (ro_int k = 0; k < n; k++) {
    has1 |= nodes[k] == 0.3;
    has2 |= nodes[k] == 0.35;
    if (k) CU_ASSERT(nodes[k] > nodes[k - 1]);
    if (k) CU_ASSERT(nodes[k] - nodes[k - 1] <= 0.1 + 1e-12);
  }
  CU_ASSERT(has1 && has2);
  /* widths 0.01, 0.02, 0.04, 0.08, 0.1, 0.1 cover 0.35, scaled to fit the 0.3 piece */
  CU_ASSERT_DOUBLE_EQUAL(nodes[1] - nodes[0], 0.01 * 0.3 / 0.35, 1e-12);
  CU_ASSERT_EQUAL(nodes[n - 1], 1.0);
  free(nodes);
  ms.growth = 0.5;
  CU_ASSERT_EQUAL(ro_mesh_build(0.0, 1.0, br, 2, &ms, &nodes, &n, &err), RO_ERR_INPUT);
}

/* The closed-form count (ro_mesh_piece_intervals) is the built one, and a mesh above
 * RO_MESH_MAX_INTERVALS is refused before the loop that would build it (h_min = 1e-300
 * with growth 1 + 1e-10 asked for 2e13 intervals: before, the loop ran for hours). */
static void test_mesh_size(void)
{
  double br[] = {0.3, 0.35}, *nodes = NULL;
  ro_int n = 0;
  ro_mesh_settings ms = ro_mesh_settings_default();
  ro_error err;
  const double h[][3] = {{0.1, 0.01, 2.0}, {0.07, 0.07, 1.5}, {0.05, 0.003, 1.3}};
  for (int i = 0; i < 3; i++) {
    ms.h_max = h[i][0], ms.h_min = h[i][1], ms.growth = h[i][2];
    CU_ASSERT_EQUAL_FATAL(ro_mesh_build(0.0, 1.0, br, 2, &ms, &nodes, &n, &err), RO_OK);
    double est = ro_mesh_piece_intervals(0.3, &ms) + ro_mesh_piece_intervals(0.05, &ms) +
                 ro_mesh_piece_intervals(0.65, &ms);
    CU_ASSERT_DOUBLE_EQUAL(est, (double)(n - 1), 0.0);
    free(nodes);
  }
  ms.h_max = 2.0, ms.h_min = 1e-300, ms.growth = 1.0000000001;
  CU_ASSERT_EQUAL(ro_mesh_build(0.0, 300.0, NULL, 0, &ms, &nodes, &n, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "intervals (allowed at most 50000)"));
  ms.h_max = ms.h_min = 1e-3;
  CU_ASSERT_EQUAL(ro_mesh_build(0.0, 300.0, NULL, 0, &ms, &nodes, &n, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "would need 3e+05 intervals"));
}

/* Statuses: iteration limit, time limit and a stop request each end the solve with
 * their own status, the last iterate returned and its KKT figures computed. */
static void test_statuses(void)
{
  ro_solver_settings set = ro_solver_settings_default();
  run out;
  set.max_iter = 2;
  CU_ASSERT_EQUAL(solve_bench("bryson-denham", RO_SCHEME_RADAU3, 0.05, &set, NULL, &out), 0);
  CU_ASSERT_EQUAL(out.status, RO_SOLVE_MAX_ITER);
  CU_ASSERT_EQUAL(out.iters, 2);
  CU_ASSERT(isfinite(out.kkt) && out.kkt > 1e-9);
  set = ro_solver_settings_default();
  set.time_limit = 1e-9;
  CU_ASSERT_EQUAL(solve_bench("bryson-denham", RO_SCHEME_RADAU3, 0.05, &set, NULL, &out), 0);
  CU_ASSERT_EQUAL(out.status, RO_SOLVE_TIME_LIMIT);
  CU_ASSERT(out.iters <= 1);
}

static void stop_at_3(void *ctx, const ro_iter *it)
{
  (void)ctx;
  if (it->iter == 3) ro_solver_request_stop();
}

/* A stop request (what the CLI's SIGINT handler sends) ends the solve at the next
 * iteration as "interrupted". */
static void test_interrupt(void)
{
  ro_ocp *o;
  ro_benchmark b;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_benchmark_create("bryson-denham", &o, &b, &err), RO_OK);
  ro_mesh_settings ms = ro_mesh_settings_default();
  ms.scheme = RO_SCHEME_RADAU3, ms.h_max = ms.h_min = 0.05;
  ro_colloc *c = NULL;
  TK_ASSERT_OR(ro_colloc_create(o, &ms, b.kind, b.obj_output, &c, &err) == RO_OK, done);
  const ro_nlp *nlp = ro_colloc_nlp(c);
  double *v = calloc((size_t)nlp->n, sizeof(double)), s[2] = {0, 1}, x[4] = {0}, u[2] = {0}, p = 0;
  CU_ASSERT_EQUAL(ro_colloc_guess(c, &p, 2, s, x, u, v, &err), RO_OK);
  ro_solver_settings set = ro_solver_settings_default();
  ro_solve_info info;
  CU_ASSERT_EQUAL(ro_solver_solve(nlp, &set, v, NULL, NULL, NULL, stop_at_3, NULL, &info, &err), RO_OK);
  CU_ASSERT_EQUAL(info.status, RO_SOLVE_INTERRUPTED);
  CU_ASSERT_EQUAL(info.iterations, 3);
  CU_ASSERT_EQUAL(info.nhist, 4);
  ro_solve_info_clear(&info);
  free(v);
done:
  ro_colloc_free(c);
  ro_ocp_free(o);
}

/* No ./ipopt.opt is read unless named; a named one is; a bad pass-through option is
 * rejected with its name. */
static void test_options(void)
{
  char cwd[1024], dir[] = "/tmp/railopt_optXXXXXX";
  CU_ASSERT_PTR_NOT_NULL_FATAL(getcwd(cwd, sizeof cwd));
  CU_ASSERT_PTR_NOT_NULL_FATAL(mkdtemp(dir));
  CU_ASSERT_EQUAL_FATAL(chdir(dir), 0);  /* nothing owned yet */
  FILE *fp = fopen("ipopt.opt", "w");
  TK_ASSERT_OR(fp != NULL, back);  /* back to the working folder first */
  fputs("max_iter 1\n", fp);
  fclose(fp);
  run out;
  CU_ASSERT_EQUAL(solve_bench("bryson-denham", RO_SCHEME_RADAU3, 0.05, NULL, NULL, &out), 0);
  CU_ASSERT_EQUAL(out.status, RO_SOLVE_CONVERGED);
  ro_solver_settings set = ro_solver_settings_default();
  snprintf(set.option_file, sizeof set.option_file, "%s/ipopt.opt", dir);
  CU_ASSERT_EQUAL(solve_bench("bryson-denham", RO_SCHEME_RADAU3, 0.05, &set, NULL, &out), 0);
  CU_ASSERT_EQUAL(out.status, RO_SOLVE_MAX_ITER);
  remove("ipopt.opt");
back:
  CU_ASSERT_EQUAL(chdir(cwd), 0);
  rmdir(dir);
  set = ro_solver_settings_default();
  set.nopt = 1;
  snprintf(set.opt[0].key, sizeof set.opt[0].key, "no_such_option");
  snprintf(set.opt[0].value, sizeof set.opt[0].value, "3");
  set.opt[0].line = 7;
  CU_ASSERT_EQUAL(solve_bench("bryson-denham", RO_SCHEME_RADAU3, 0.05, &set, NULL, &out), -1);
}

/* The divergence guard's rules (ro_solver_diverging, docs/collocation.md 9.1) on the
 * history of issue 11 point 1's diverging solve (iterations 26-33 of `railopt solve` on
 * u_1 within 3.474 mm and dh within 1/1200, R = 1200 m, 36 m/s, without the feasibility
 * phase): it stops at iteration 32, the fourth growth above 1e8 being there; a converging
 * history with one slow iteration of 2 s, or a spike that falls again, does not stop. */
static void test_divergence_guard(void)
{
  static const double du[] = {7.31e4, 3.88e5, 4.42e5, 5.97e5, 7.03e6, 1.98e7, 4.26e8, 2.77e9};
  ro_iter h[16];
  char why[96] = "";
  for (int k = 0; k < 8; k++)
    h[k] = (ro_iter){.iter = 26 + k, .inf_du = du[k], .wall_s = 0.45 * k};
  for (int n = 1; n < 7; n++) CU_ASSERT_FALSE(ro_solver_diverging(h, n, why, sizeof why));
  CU_ASSERT_TRUE(ro_solver_diverging(h, 7, why, sizeof why));
  CU_ASSERT_PTR_NOT_NULL(strstr(why, "inf_du 4.26e+08 grew 4"));
  h[5].inf_du = 1e9; /* a spike that falls again is no trend */
  CU_ASSERT_FALSE(ro_solver_diverging(h, 7, why, sizeof why));
  for (int k = 0; k < 12; k++) /* converging, 0.4 s per iteration */
    h[k] = (ro_iter){.iter = k, .inf_du = 1.0 / (k + 1), .wall_s = 0.4 * k};
  h[11].wall_s = h[10].wall_s + 2.0;
  CU_ASSERT_FALSE(ro_solver_diverging(h, 12, why, sizeof why));
  h[11].wall_s = h[10].wall_s + 40.0; /* 100 x the median and above 30 s */
  CU_ASSERT_TRUE(ro_solver_diverging(h, 12, why, sizeof why));
  CU_ASSERT_PTR_NOT_NULL(strstr(why, "iteration 11 took 40.0 s"));
  h[4].wall_s = h[3].wall_s + 40.0; /* too few iterations before it to judge */
  CU_ASSERT_FALSE(ro_solver_diverging(h, 5, why, sizeof why));
}

int main(void)
{
  CU_TestInfo tests[] = {
      {"divergence guard: inf_du growth, slow iteration", test_divergence_guard},
      {"Jacobian and Hessian entry by entry", test_derivatives},
      {"Betts-Huffman: p -> pi at the scheme's order", test_order_betts_huffman},
      {"hypersensitive: J -> 1.6730940 at the scheme's order", test_order_hypersensitive},
      {"min-energy, target-line, Bryson-Denham optima", test_exact_problems},
      {"mesh through breakpoints, graded", test_mesh},
      {"mesh size bound", test_mesh_size},
      {"iteration limit and time limit statuses", test_statuses},
      {"stop request: interrupted", test_interrupt},
      {"Ipopt options file and pass-through options", test_options},
      CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"collocation", NULL, NULL, NULL, NULL, tests}, CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
