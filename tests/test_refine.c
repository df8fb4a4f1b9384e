/* Tests of issue 10's collocation parts (docs/collocation.md sections 5, 13, 14): the
 * exact integral of |p| and its derivatives, the objective's order of convergence on a
 * kinked integrand with a known optimum (abs-sine, docs/validation.md), the NLP's
 * derivatives with the interpolant, the error estimates and the refinement loop against
 * known errors, and warm starts (their file, a re-solve from a solution, a neighbouring
 * case).  References: closed forms (abs-sine, the midpoint rule on 2e6 points), central
 * differences, and the same problems solved cold. */
#include "testkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "railopt/benchmarks.h"
#include "railopt/pipeline.h"
#include "railopt/railopt.h"
#include "../src/transcription/polyabs.h"

/* p(t) = sum_j y_j l_j(t) at t. */
static double interp_at(const double *M, int n, const double *y, double t)
{
  double p = 0.0;
  for (int j = 0; j < n; j++) p += y[j] * ro_poly_eval(M + j * n, n, t);
  return p;
}

/* int_0^1 |p| (and the Huber function) against the midpoint rule on 2e5 points; the
 * gradient and the Hessian against central differences at random node values. */
static void test_abs_integral(void)
{
  const double c[4] = {0.0, (4 - sqrt(6.0)) / 10, (4 + sqrt(6.0)) / 10, 1.0};
  double M[16], worst_g = 0.0, worst_h = 0.0;
  ro_poly_lagrange(c, 4, M);
  tk_seed(11);
  for (int t = 0; t < 200; t++) {
    double y[4], g[4], H[16], yp[4], gp[4], gm[4], delta = t % 2 ? 0.05 : 0.0;
    for (int j = 0; j < 4; j++) y[j] = tk_rand(-1, 1);
    double A = ro_poly_huber_integral(M, 4, y, delta, g, H), q = 0.0;
    const int N = 200000;
    for (int k = 0; k < N; k++) {
      double p = fabs(interp_at(M, 4, y, (k + 0.5) / N));
      q += (p <= delta && delta > 0 ? p * p / (2 * delta) + delta / 2 : p) / N;
    }
    CU_ASSERT_DOUBLE_EQUAL(A, q, 1e-8);
    for (int j = 0; j < 4; j++) {
      const double h = 1e-6;
      memcpy(yp, y, sizeof y);
      yp[j] += h;
      double Ap = ro_poly_huber_integral(M, 4, yp, delta, gp, NULL);
      yp[j] -= 2 * h;
      double Am = ro_poly_huber_integral(M, 4, yp, delta, gm, NULL);
      worst_g = fmax(worst_g, fabs((Ap - Am) / (2 * h) - g[j]));
      for (int i = 0; i < 4; i++) worst_h = fmax(worst_h, fabs((gp[i] - gm[i]) / (2 * h) - H[j * 4 + i]) / fmax(1.0, fabs(H[j * 4 + i])));
    }
  }
  printf("\n    worst gradient error %.1e, Hessian %.1e ", worst_g, worst_h);
  /* the differences' own error: the jumps of the second derivative at the band's edges
   * and at sign changes within the step */
  CU_ASSERT(worst_g < 1e-6);
  CU_ASSERT(worst_h < 1e-4);
}

/* Sign changes of (t - 0.2)(t - 0.5)(t - 0.9) found to rounding; a double root is none. */
static void test_roots(void)
{
  double a[4] = {-0.09, 0.73, -1.6, 1.0}, r[4];
  CU_ASSERT_EQUAL_FATAL(ro_poly_sign_roots(a, 4, r), 3);
  CU_ASSERT_DOUBLE_EQUAL(r[0], 0.2, 1e-14);
  CU_ASSERT_DOUBLE_EQUAL(r[1], 0.5, 1e-14);
  CU_ASSERT_DOUBLE_EQUAL(r[2], 0.9, 1e-14);
  double b[3] = {0.25, -1.0, 1.0}; /* (t - 0.5)^2 */
  CU_ASSERT_EQUAL(ro_poly_sign_roots(b, 3, r), 0);
}

static double abs_sine_error(ro_scheme sch, double h, ro_abs_quad aq, int *iters)
{
  ro_mesh_settings ms = ro_mesh_settings_default();
  ms.scheme = sch, ms.h_max = ms.h_min = h, ms.abs_quad = aq, ms.tol = 0.0;
  ro_benchmark_run r;
  ro_error err;
  if (ro_benchmark_solve_refined("abs-sine", &ms, NULL, &r, &err) != RO_OK) return NAN;
  CU_ASSERT_EQUAL(r.status, RO_SOLVE_CONVERGED);
  if (iters) *iters = r.iterations;
  return fabs(r.error);
}

/* The objective at the scheme's order with the interpolant (trapezoidal 2,
 * Hermite-Simpson 4, Radau IIA 5) on both halvings; with slacks the kinks of
 * |sin s - p| between the nodes leave Hermite-Simpson and Radau IIA irregular and at
 * least 10 times less accurate on the finest mesh. */
static void test_order_abs_sine(void)
{
  const int order[RO_SCHEME_COUNT] = {2, 4, 5};
  for (int sc = 0; sc < RO_SCHEME_COUNT; sc++) {
    double e[2][3];
    for (int aq = RO_ABS_INTERPOLANT; aq <= RO_ABS_SLACKS; aq++) {
      for (int k = 0; k < 3; k++) e[aq][k] = abs_sine_error(sc, 0.5 / (1 << k), aq, NULL);
      printf("\n    %s %s: errors %.2e %.2e %.2e, orders %.2f %.2f ", ro_scheme_name(sc),
             ro_abs_quad_name(aq), e[aq][0], e[aq][1], e[aq][2], log2(e[aq][0] / e[aq][1]),
             log2(e[aq][1] / e[aq][2]));
    }
    CU_ASSERT(log2(e[0][0] / e[0][1]) >= order[sc] - 0.5);
    CU_ASSERT(log2(e[0][1] / e[0][2]) >= order[sc] - 0.5);
    if (sc > 0) CU_ASSERT(e[RO_ABS_SLACKS][2] >= 10.0 * e[RO_ABS_INTERPOLANT][2]);
  }
}

/* Every Jacobian and Hessian entry of the interpolant NLP (eta rows, int |p| and its root
 * terms; the Huber band too) at a point near the solution of abs-sine, where y crosses
 * zero between nodes. */
static void test_derivatives_interp(void)
{
  ro_ocp *o;
  ro_benchmark b;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_benchmark_create("abs-sine", &o, &b, &err), RO_OK);
  for (int sc = 0; sc < RO_SCHEME_COUNT; sc++)
    for (int band = 0; band < 2; band++) {
      ro_mesh_settings ms = ro_mesh_settings_default();
      ms.scheme = sc, ms.h_max = ms.h_min = 0.7;
      ro_colloc *c;
      CU_ASSERT_EQUAL_FATAL(ro_colloc_create(o, &ms, b.kind, b.obj_output, &c, &err), RO_OK);
      ro_colloc_set_abs_band(c, band ? 0.05 : 0.0);
      const ro_nlp *nlp = ro_colloc_nlp(c);
      enum { N = 401 };
      double s[N], x[2 * N], p = 0.3, *v = malloc(sizeof(double) * (size_t)nlp->n);
      for (int k = 0; k < N; k++) s[k] = 10.0 * k / (N - 1), x[2 * k] = sin(s[k]), x[2 * k + 1] = cos(s[k]);
      CU_ASSERT_EQUAL_FATAL(ro_colloc_guess(c, &p, N, s, x, NULL, v, &err), RO_OK);
      ro_deriv_check dc;
      CU_ASSERT_EQUAL_FATAL(ro_nlp_check_derivatives(nlp, v, NULL, 1e-9, &dc, &err), RO_OK);
      printf("\n    %s band %d: Jacobian worst %.1e, Hessian worst %.1e (%d entries) ",
             ro_scheme_name(sc), band, dc.jac_worst, dc.hess_worst, dc.hess_checked);
      CU_ASSERT(dc.jac_worst <= 1e-6);
      CU_ASSERT(dc.hess_worst <= 1e-4);
      CU_ASSERT_EQUAL(dc.jac_missing + dc.hess_missing, 0);
      free(v);
      ro_colloc_free(c);
    }
  ro_ocp_free(o);
}

/* The estimate of J* - J_h against the true error on meshes of validation problems with
 * known optima: within a factor of 2 (abs-sine, no controls) or 4 (hypersensitive, with
 * controls) of it; brackets it within the factor of 10 that issue 10 asks for. */
static void test_estimates(void)
{
  const char *names[] = {"abs-sine", "hypersensitive"};
  const double hs[] = {0.5, 0.5}, fac[] = {2.0, 4.0};
  for (int k = 0; k < 2; k++)
    for (int sc = 0; sc < RO_SCHEME_COUNT; sc++) {
      ro_mesh_settings ms = ro_mesh_settings_default();
      ms.scheme = sc, ms.h_max = ms.h_min = hs[k], ms.tol = 0.0;
      ro_benchmark_run r;
      ro_error err;
      CU_ASSERT_EQUAL_FATAL(ro_benchmark_solve_refined(names[k], &ms, NULL, &r, &err), RO_OK);
      double ratio = r.estimate / -r.error; /* error = J_h - J*, estimate of J* - J_h */
      printf("\n    %s %s: true %.2e, estimated %.2e, ratio %.2f ", names[k],
             ro_scheme_name(sc), -r.error, r.estimate, ratio);
      CU_ASSERT(ratio >= 1.0 / fac[k] && ratio <= fac[k]);
    }
}

/* The refinement loop from a coarse mesh reaches mesh_tol on abs-sine: the true error is
 * within the tolerance, the final estimate brackets it within a factor of 10. */
static void test_refinement(void)
{
  for (int sc = RO_SCHEME_HERMITE_SIMPSON; sc <= RO_SCHEME_RADAU3; sc++) {
    ro_mesh_settings ms = ro_mesh_settings_default();
    ms.scheme = sc, ms.h_max = ms.h_min = 2.0, ms.tol = 1e-8;
    ro_benchmark_run r;
    ro_error err;
    CU_ASSERT_EQUAL_FATAL(ro_benchmark_solve_refined("abs-sine", &ms, NULL, &r, &err), RO_OK);
    double J = r.objective - r.error, rel = fabs(r.error) / J, est = fabs(r.estimate) / J;
    printf("\n    %s: %d NLPs, %d estimates, %d intervals, true error %.2e, estimated %.2e ",
           ro_scheme_name(sc), r.nlps, r.nestimates, r.nintervals, rel, est);
    CU_ASSERT_EQUAL(r.status, RO_SOLVE_CONVERGED);
    CU_ASSERT(r.nlps >= 3); /* it did refine */
    CU_ASSERT(r.nestimates >= 1 && r.nestimates <= r.nlps - 1); /* no repeat at the end */
    CU_ASSERT(rel <= 1e-8);
    CU_ASSERT(est <= 1e-8);
    CU_ASSERT(est >= 0.1 * rel && est <= 10.0 * rel);
  }
}

static ro_problem case2, case4;

static int load(const char *rel, ro_problem *p, ro_scheme sch, double h)
{
  ro_error err;
  if (ro_problem_load(tk_path(rel), p, &err) != RO_OK) {
    printf("%s\n", err.msg);
    return -1;
  }
  p->mesh.scheme = sch;
  p->mesh.h_max = p->mesh.h_min = h;
  p->mesh.tol = 0.0;
  p->solver.progress = 0;
  return 0;
}

/* The warm-start file round trip, and a re-solve of case 2 (coarse mesh) from its own
 * solution: converged in at most 3 iterations (issue 10), the same optimum. */
static void test_warm_same(void)
{
  CU_ASSERT_EQUAL_FATAL(load("problems/zboinski2021/case02.ini", &case2, RO_SCHEME_HERMITE_SIMPSON, 4.0), 0);
  ro_design_result r, w;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_design_solve(&case2, NULL, NULL, NULL, &r, &err), RO_OK);
  CU_ASSERT_FATAL(r.converged && r.warm != NULL);
  int estimated = 0; /* each NLP's solution estimated once at most: no repeat at the end */
  for (int k = 0; k < r.nmesh; k++) estimated += !isnan(r.mesh[k].err_objective);
  CU_ASSERT(r.nestimates >= 1 && r.nestimates == estimated);
  char dir[] = "/tmp/railopt_warmXXXXXX";
  CU_ASSERT_PTR_NOT_NULL_FATAL(mkdtemp(dir));
  ro_warm_start *back = NULL;
  CU_ASSERT_EQUAL_FATAL(ro_warm_start_write(dir, r.warm, &err), RO_OK);
  CU_ASSERT_EQUAL_FATAL(ro_warm_start_load(dir, &back, &err), RO_OK);
  CU_ASSERT_EQUAL(back->nnodes, r.warm->nnodes);
  CU_ASSERT_EQUAL(memcmp(back->nodes, r.warm->nodes, sizeof(double) * (size_t)back->nnodes), 0);
  ro_design_options opt = {.warm = back, .warm_mesh = 1};
  CU_ASSERT_EQUAL_FATAL(ro_design_solve(&case2, &opt, NULL, NULL, &w, &err), RO_OK);
  printf("\n    cold %d iterations, warm %d; objective %.12f, %.12f ", r.info.iterations,
         w.info.iterations, r.objective, w.objective);
  CU_ASSERT(w.converged);
  CU_ASSERT(w.info.iterations <= 3);
  CU_ASSERT_DOUBLE_EQUAL(w.objective, r.objective, 1e-9 * r.objective);
  char path[64];
  snprintf(path, sizeof path, "%s/warm_start.json", dir);
  remove(path);
  rmdir(dir);
  ro_warm_start_free(back);
  ro_design_result_clear(&r);
  ro_design_result_clear(&w);
}

/* Case 4 (24.26 -> 30.79 m/s, another length: the same route topology) from case 2's
 * solution: the same optimum as a cold solve, in fewer iterations. */
static void test_warm_neighbour(void)
{
  CU_ASSERT_EQUAL_FATAL(load("problems/zboinski2021/case02.ini", &case2, RO_SCHEME_HERMITE_SIMPSON, 4.0), 0);
  CU_ASSERT_EQUAL_FATAL(load("problems/zboinski2021/case04.ini", &case4, RO_SCHEME_HERMITE_SIMPSON, 4.0), 0);
  ro_design_result r2, cold, warm;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_design_solve(&case2, NULL, NULL, NULL, &r2, &err), RO_OK);
  CU_ASSERT_EQUAL_FATAL(ro_design_solve(&case4, NULL, NULL, NULL, &cold, &err), RO_OK);
  ro_design_options opt = {.warm = r2.warm, .warm_mesh = 1}; /* another route: case 4's own mesh */
  CU_ASSERT_EQUAL_FATAL(ro_design_solve(&case4, &opt, NULL, NULL, &warm, &err), RO_OK);
  printf("\n    case 4 cold %d iterations, from case 2 %d; objective %.12f, %.12f ",
         cold.info.iterations, warm.info.iterations, cold.objective, warm.objective);
  CU_ASSERT(cold.converged && warm.converged);
  CU_ASSERT(warm.info.iterations < cold.info.iterations);
  CU_ASSERT_DOUBLE_EQUAL(warm.objective, cold.objective, 1e-7 * cold.objective);
  ro_design_result_clear(&r2);
  ro_design_result_clear(&cold);
  ro_design_result_clear(&warm);
}

/* [collocation] h_first (docs/collocation.md 13.3): the slacks' NLP on a mesh coarser than
 * h_max, the interpolant's NLP then on h_max's own first mesh, so that the refinement, its
 * meshes and the optimum are those of the default sequence: the same meshes after the first,
 * the same CVODES QF1 within 1e-8 relative (the NLPs' tolerance), mesh_tol reached. */
static void test_first_mesh(void)
{
  ro_problem q;
  ro_design_result r[2];
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(load("tests/data/case02-short.ini", &q, RO_SCHEME_RADAU3, 4.0), 0);
  q.mesh.tol = 1e-3;
  for (int k = 0; k < 2; k++) {
    q.mesh.h_first = k ? 2.0 * q.mesh.h_max : 0.0;
    CU_ASSERT_EQUAL_FATAL(ro_design_solve(&q, NULL, NULL, NULL, &r[k], &err), RO_OK);
    printf("\n    h_first %g: %d NLPs (intervals", q.mesh.h_first, r[k].nmesh);
    for (int m = 0; m < r[k].nmesh; m++) printf(" %d", (int)r[k].mesh[m].nintervals);
    printf("), %d iterations, QF1 %.12f ", r[k].info.iterations, r[k].objective_sim);
    CU_ASSERT(r[k].converged && r[k].mesh_reached);
  }
  /* about half the intervals (each piece between breakpoints rounds up) */
  CU_ASSERT(10 * r[1].mesh[0].nintervals <= 6 * r[0].mesh[0].nintervals);
  CU_ASSERT_EQUAL_FATAL(r[1].nmesh, r[0].nmesh);
  for (int m = 1; m < r[0].nmesh; m++)
    CU_ASSERT_EQUAL(r[1].mesh[m].nintervals, r[0].mesh[m].nintervals);
  CU_ASSERT_EQUAL(r[1].sizes.nnodes, r[0].sizes.nnodes);
  CU_ASSERT_DOUBLE_EQUAL(r[1].objective_sim, r[0].objective_sim, 1e-8 * r[0].objective_sim);
  for (int k = 0; k < 2; k++) ro_design_result_clear(&r[k]);
}

int main(void)
{
  CU_TestInfo tests[] = {
      {"int |p| and the Huber integral, derivatives", test_abs_integral},
      {"sign changes of a cubic", test_roots},
      {"abs-sine: objective at the scheme's order", test_order_abs_sine},
      {"interpolant NLP: Jacobian and Hessian entry by entry", test_derivatives_interp},
      {"error estimates against known errors", test_estimates},
      {"refinement reaches mesh_tol", test_refinement},
      {"warm start: file, re-solve in <= 3 iterations", test_warm_same},
      {"warm start from a neighbouring case", test_warm_neighbour},
      {"h_first: a coarse first NLP, the same meshes after it", test_first_mesh},
      CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"refine", NULL, NULL, NULL, NULL, tests}, CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
