/* The terminal cost and the free final time of the OCP interface (ocp.h;
 * docs/collocation.md sections 1.1 and 5.5; docs/validation.md): the two validation
 * problems against their analytic optima, a minimum-time problem in Mayer form (phi = tf)
 * and one with t0 != 0 built here, the derivatives of the new terms against central
 * differences, and the inputs refused. */
#include "testkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railopt/railopt.h"

static ro_benchmark_run solve(const char *name, ro_scheme sch, double h, int check)
{
  ro_benchmark_run r;
  ro_error err;
  memset(&r, 0, sizeof r);
  r.status = RO_SOLVE_ERROR;
  if (ro_benchmark_solve(name, sch, h, NULL, check, &r, &err) != RO_OK) printf("%s\n", err.msg);
  return r;
}

/* min-time, tf* = 2.  Even number of intervals: the switch tau = 1/2 is a node, the
 * bang-bang control is a feasible point of the collocated problem and tf = 2 its
 * optimum, so the error is the solver's (tol 1e-9 on the scaled KKT conditions;
 * measured 2.6e-11 at h = 0.05).  Odd number: the switch lies inside an interval and tf
 * converges at order 2 (measured radau3: 2.37e-4 at h = 1/21, 1.07e-5 at h = 1/99,
 * e ~ 0.105 h^2): asserted e <= 0.2 h^2 and an observed order in [1.7, 2.3]. */
static void test_min_time(void)
{
  ro_benchmark_run r = solve("min-time", RO_SCHEME_RADAU3, 0.05, 1);
  CU_ASSERT_EQUAL(r.status, RO_SOLVE_CONVERGED);
  CU_ASSERT(fabs(r.p0 - 2.0) <= 1e-8);
  CU_ASSERT(fabs(r.objective - r.p0) <= 1e-12); /* J = int_0^1 tf dtau */
  CU_ASSERT(r.deriv_checked && r.deriv.jac_failed == 0 && r.deriv.hess_failed == 0);
  printf("\n    even mesh: tf - 2 = %.2e, %d iterations", r.p0 - 2.0, r.iterations);
  double h[2] = {1.0 / 21.0, 1.0 / 99.0}, e[2];
  for (int k = 0; k < 2; k++) {
    r = solve("min-time", RO_SCHEME_RADAU3, h[k], 0);
    CU_ASSERT_EQUAL(r.status, RO_SOLVE_CONVERGED);
    e[k] = r.p0 - 2.0;
    CU_ASSERT(fabs(e[k]) <= 0.2 * h[k] * h[k]);
    printf("\n    h = 1/%.0f: tf - 2 = %.3e, %d iterations", 1.0 / h[k], e[k], r.iterations);
  }
  double q = log(fabs(e[0] / e[1])) / log(h[0] / h[1]);
  printf("\n    observed order %.2f ", q);
  CU_ASSERT(q >= 1.7 && q <= 2.3);
}

/* terminal-cost, J* = w / (2 (1 + w S)): radau3 (order 5) at h = 0.05 within 1e-9
 * (measured 2.6e-11, C h^5 with C ~ 1e-4); the trapezoidal rule at order 2 (measured
 * 2.42e-4 and 6.26e-5 at h = 0.05, 0.025): e <= 0.2 h^2 and an order in [1.7, 2.3]. */
static void test_terminal_cost(void)
{
  ro_ocp *o;
  ro_benchmark b;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_benchmark_create("terminal-cost", &o, &b, &err), RO_OK);
  ro_ocp_free(o);
  CU_ASSERT(fabs(b.J_ref - 2.0 / (1.0 + 2.0 * (1.0 - exp(-2.0)))) <= 1e-15);
  ro_benchmark_run r = solve("terminal-cost", RO_SCHEME_RADAU3, 0.05, 1);
  CU_ASSERT_EQUAL(r.status, RO_SOLVE_CONVERGED);
  CU_ASSERT(fabs(r.error) <= 1e-9);
  CU_ASSERT(r.deriv_checked && r.deriv.jac_failed == 0 && r.deriv.hess_failed == 0);
  printf("\n    radau3 h = 0.05: J - J* = %.2e, %d iterations", r.error, r.iterations);
  double e[2];
  for (int k = 0; k < 2; k++) {
    double hk = 0.05 / (1 << k);
    r = solve("terminal-cost", RO_SCHEME_TRAPEZOIDAL, hk, 0);
    CU_ASSERT_EQUAL(r.status, RO_SOLVE_CONVERGED);
    e[k] = r.error;
    CU_ASSERT(fabs(e[k]) <= 0.2 * hk * hk);
  }
  double q = ro_observed_order(e[0], e[1]);
  printf("\n    trapezoidal: %.3e, %.3e, order %.2f ", e[0], e[1], q);
  CU_ASSERT(q >= 1.7 && q <= 2.3);
}

/* phi = tf over W = (x1, x2, tf): gradient (0, 0, 1), Hessian zero (one declared entry). */
static int phi_tf(void *d, const double *x1, const double *p, double *phi, double *gx,
                  double *gp, double *H)
{
  (void)d, (void)x1;
  if (phi) *phi = p[0];
  if (gx) gx[0] = gx[1] = 0.0;
  if (gp) gp[0] = 1.0;
  if (H) H[0] = 0.0;
  return 0;
}

/* min-time with its running cost replaced by the terminal cost phi = tf (obj -1). */
static ro_ocp *mayer_min_time(ro_benchmark *b)
{
  ro_ocp *o;
  ro_error err;
  if (ro_benchmark_create("min-time", &o, b, &err) != RO_OK) return NULL;
  unsigned char mask[9] = {0, 0, 0, 0, 0, 0, 0, 0, 1};
  o->terminal = phi_tf;
  o->pat_terminal = ro_csc_from_mask(3, 3, mask);
  return o;
}

typedef struct guess_ctx {
  const ro_benchmark *b;
  const ro_ocp *o;
} guess_ctx;

static ro_status bench_init(void *ctx, ro_colloc *c, double *v, ro_error *err)
{
  const guess_ctx *g = ctx;
  return ro_benchmark_guess(c, g->o, g->b, v, err);
}

/* The same tf* = 2 from the Mayer form, through the refinement pipeline (ro_ocp_solve,
 * one mesh of 20 radau3 intervals): the terminal cost's gradient in p is all of the
 * objective's. */
static void test_mayer(void)
{
  ro_benchmark b;
  ro_ocp *o = mayer_min_time(&b);
  CU_ASSERT_PTR_NOT_NULL_FATAL(o);
  ro_mesh_settings ms = ro_mesh_settings_default();
  ms.h_max = ms.h_min = 0.05, ms.tol = 0.0;
  ro_solver_settings set = ro_solver_settings_default();
  set.progress = 0;
  ro_design_result r;
  ro_error err;
  guess_ctx g = {&b, o};
  ro_status st = ro_ocp_solve(o, &ms, &set, RO_OBJ_INTEGRAL, -1, bench_init, &g, &r, &err);
  CU_ASSERT_EQUAL_FATAL(st, RO_OK);
  CU_ASSERT(r.converged);
  CU_ASSERT(fabs(r.z[0] - 2.0) <= 1e-8);
  CU_ASSERT(fabs(r.objective - r.z[0]) <= 1e-15); /* the verified objective is phi = tf */
  printf("\n    Mayer form: tf - 2 = %.2e, %d iterations ", r.z[0] - 2.0, r.info.iterations);
  ro_design_result_clear(&r);
  ro_ocp_free(o);
}

/* Central differences of the NLP objective at v against its gradient. */
typedef struct fctx {
  const ro_nlp *nlp;
} fctx;

static int nlp_f(void *ctx, const double *x, double *out)
{
  const ro_nlp *n = ((fctx *)ctx)->nlp;
  return n->eval_f(n->data, x, 1, out);
}

/* The NLP of o (radau3, 10 intervals, objective (kind, obj)) at a random point: its
 * objective gradient against central differences of f (1e-7 relative, 1e-9 absolute:
 * the rounding of f over the step, eps |f| / h ~ 2e-11, is below it), its Jacobian and
 * Hessian of the Lagrangian (random multipliers) against the checker's extrapolated
 * differences: worst <= 1e-7, none outside the patterns. */
static void check_nlp(const ro_ocp *o, ro_int obj, const char *label)
{
  ro_mesh_settings ms = ro_mesh_settings_default();
  ms.h_max = ms.h_min = (o->s1 - o->s0) / 10.0, ms.tol = 0.0;
  ro_colloc *c;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_colloc_create(o, &ms, RO_OBJ_INTEGRAL, obj, &c, &err), RO_OK);
  const ro_nlp *nlp = ro_colloc_nlp(c);
  double *v = malloc(sizeof(double) * (size_t)nlp->n), *g = malloc(sizeof(double) * (size_t)nlp->n);
  double *lam = malloc(sizeof(double) * (size_t)nlp->m);
  for (ro_int j = 0; j < nlp->n; j++) v[j] = tk_rand(-0.5, 0.5);
  for (ro_int j = 0; j < o->np; j++) v[j] = tk_rand(1.5, 3.0); /* tf > t0 */
  for (ro_int i = 0; i < nlp->m; i++) lam[i] = tk_rand(-1, 1);
  CU_ASSERT_EQUAL(nlp->eval_grad_f(nlp->data, v, 1, g), 0);
  fctx fc = {nlp};
  double worst;
  CU_ASSERT_EQUAL(tk_check_jacobian(nlp_f, &fc, 1, (int)nlp->n, v, g, NULL, 1e-5, 1e-7, 1e-9,
                                    &worst, label), 0);
  ro_deriv_check chk;
  CU_ASSERT_EQUAL(ro_nlp_check_derivatives_tol(nlp, v, lam, 0.0, 1e-9, &chk, &err), RO_OK);
  printf("\n    %s: gradient %.1e, Jacobian %.1e, Hessian %.1e (%d entries), %d + %d outside",
         label, worst, chk.jac_worst, chk.hess_worst, chk.hess_checked, chk.jac_missing,
         chk.hess_missing);
  CU_ASSERT(chk.jac_worst <= 1e-7 && chk.hess_worst <= 1e-7 && chk.hess_checked > 0);
  CU_ASSERT(chk.jac_missing == 0 && chk.hess_missing == 0);
  free(v), free(g), free(lam);
  ro_colloc_free(c);
}

/* phi = 2 (x1 - 1)^2 + c x1^3 / 3 over W = (x1), c = *terminal_data. */
static int phi_cubic(void *d, const double *x1, const double *p, double *phi, double *gx,
                     double *gp, double *H)
{
  (void)p, (void)gp;
  double e = x1[0] - 1.0, c = *(const double *)d;
  if (phi) *phi = 2.0 * e * e + c * x1[0] * x1[0] * x1[0] / 3.0;
  if (gx) gx[0] = 4.0 * e + c * x1[0] * x1[0];
  if (H) H[0] = 4.0 + 2.0 * c * x1[0];
  return 0;
}

/* hypersensitive with x(10) free and the terminal cost phi_cubic (c = 0: a QP): phi's
 * (x1, x1) triplet repeats the (x, x) entry of the last point's block. */
static ro_ocp *hyper_terminal(ro_benchmark *b, const double *c)
{
  ro_ocp *o;
  ro_error err;
  if (ro_benchmark_create("hypersensitive", &o, b, &err) != RO_OK) return NULL;
  unsigned char one = 1;
  o->x1_lo[0] = -HUGE_VAL, o->x1_hi[0] = HUGE_VAL;
  o->terminal = phi_cubic, o->terminal_data = (void *)c;
  o->pat_terminal = ro_csc_from_mask(1, 1, &one);
  return o;
}

/* The repeated triplet summed by Ipopt: the QP (c = 0) is solved in one Newton step, as
 * terminal-cost is (an entry lost or doubled would cost more iterations); the objective
 * as verified equals Ipopt's. */
static void test_repeated_triplets(void)
{
  static const double c0 = 0.0;
  ro_benchmark b;
  ro_ocp *o = hyper_terminal(&b, &c0);
  CU_ASSERT_PTR_NOT_NULL_FATAL(o);
  ro_mesh_settings ms = ro_mesh_settings_default();
  ms.h_max = ms.h_min = 0.5, ms.tol = 0.0;
  ro_solver_settings set = ro_solver_settings_default();
  set.progress = 0;
  ro_design_result r;
  ro_error err;
  guess_ctx g = {&b, o};
  CU_ASSERT_EQUAL_FATAL(ro_ocp_solve(o, &ms, &set, RO_OBJ_INTEGRAL, 0, bench_init, &g, &r, &err), RO_OK);
  CU_ASSERT(r.converged);
  CU_ASSERT(r.info.iterations <= 1);
  CU_ASSERT(fabs(r.check.objective - r.check.objective_nlp) <= 1e-12);
  printf("\n    %d iteration(s), J = %.10f ", r.info.iterations, r.check.objective);
  ro_design_result_clear(&r);
  ro_ocp_free(o);
}

/* min-time's OCP (time-scaled f, y and their exact Hessian, tf a parameter) at random
 * points through the OCP checker, and three NLPs through check_nlp. */
static void test_derivatives(void)
{
  ro_ocp *o;
  ro_benchmark b;
  ro_error err;
  tk_seed(11);
  CU_ASSERT_EQUAL_FATAL(ro_benchmark_create("min-time", &o, &b, &err), RO_OK);
  for (int t = 0; t < 5; t++) {
    double V[4] = {tk_rand(-1, 1), tk_rand(-1, 1), tk_rand(-1, 1), tk_rand(1, 3)};
    double wf[2] = {tk_rand(-1, 1), tk_rand(-1, 1)}, wy[2] = {tk_rand(-1, 1), tk_rand(-1, 1)};
    ro_deriv_check chk;
    CU_ASSERT_EQUAL(ro_ocp_check_point(o, tk_rand(0, 1), 1, V, wf, wy, 0.0, 1e-9, &chk, &err), RO_OK);
    CU_ASSERT(chk.jac_worst <= 1e-7 && chk.hess_worst <= 1e-7 && chk.hess_checked > 0);
    CU_ASSERT(chk.jac_missing == 0 && chk.hess_missing == 0);
  }
  check_nlp(o, 1, "min-time");
  ro_ocp_free(o);
  CU_ASSERT_EQUAL_FATAL(ro_benchmark_create("terminal-cost", &o, &b, &err), RO_OK);
  check_nlp(o, 0, "terminal-cost");
  ro_ocp_free(o);
  o = mayer_min_time(&b);
  CU_ASSERT_PTR_NOT_NULL_FATAL(o);
  check_nlp(o, -1, "min-time, Mayer form");
  ro_ocp_free(o);
  static const double c1 = 1.0;
  o = hyper_terminal(&b, &c1);
  CU_ASSERT_PTR_NOT_NULL_FATAL(o);
  check_nlp(o, 0, "hypersensitive + cubic phi (repeated triplet)");
  ro_ocp_free(o);
}

/* A nonlinear inner problem with a parameter and an exact hess, V = (x, u, p):
 *   f = -x^2 + x u + p x,  y0 = x u^2 + p^2 (the running cost),  y1 = sin x,
 * Hessian lower triangle by columns (x,x) (u,x) (p,x) (u,u) (p,u) (p,p). */
static int nl_eval(void *d, double t, int side, const double *x, const double *u,
                   const double *p, double *f, double *y, double *fx, double *fu, double *fp,
                   double *yx, double *yu, double *yp)
{
  (void)d, (void)t, (void)side;
  double X = x[0], U = u[0], P = p[0];
  if (f) f[0] = -X * X + X * U + P * X;
  if (y) y[0] = X * U * U + P * P, y[1] = sin(X);
  if (fx) fx[0] = -2.0 * X + U + P;
  if (fu) fu[0] = X;
  if (fp) fp[0] = X;
  if (yx) yx[0] = U * U, yx[1] = cos(X);
  if (yu) yu[0] = 2.0 * X * U, yu[1] = 0.0;
  if (yp) yp[0] = 2.0 * P, yp[1] = 0.0;
  return 0;
}

static int nl_hess(void *d, double t, int side, const double *x, const double *u,
                   const double *p, const double *wf, const double *wy, int with_p, double *H)
{
  (void)d, (void)t, (void)side, (void)p, (void)with_p;
  H[0] = -2.0 * wf[0] - sin(x[0]) * wy[1];
  H[1] = wf[0] + 2.0 * u[0] * wy[0];
  H[2] = wf[0];
  H[3] = 2.0 * x[0] * wy[0];
  H[4] = 0.0;
  H[5] = 2.0 * wy[0];
  return 0;
}

/* Its free-time OCP (t0 = 0.5, cost y0) at random points through the OCP checker: the
 * scaled Jacobians, the inner Hessian under the weights (T wf, wy + T w_c e_c) and the
 * row of tf, entry by entry (worst <= 1e-7, none outside the dense patterns). */
static void test_nonlinear_points(void)
{
  ro_ocp *in = ro_ocp_alloc(1, 1, 1, 2, 0), *o;
  ro_error err;
  CU_ASSERT_PTR_NOT_NULL_FATAL(in);
  unsigned char lower[9] = {1, 1, 1, 0, 1, 1, 0, 0, 1};
  in->s0 = 0.5, in->s1 = 2.0, in->eval = nl_eval, in->hess = nl_hess;
  in->pat_hess = ro_csc_from_mask(3, 3, lower);
  CU_ASSERT_EQUAL_FATAL(ro_ocp_free_time_create(in, 0, 0.6, 10.0, 1.0, &o, &err), RO_OK);
  tk_seed(5);
  double worst = 0.0;
  for (int t = 0; t < 5; t++) {
    double V[4] = {tk_rand(-1, 1), tk_rand(-1, 1), tk_rand(-1, 1), tk_rand(1, 3)};
    double wf[1] = {tk_rand(-1, 1)}, wy[3] = {tk_rand(-1, 1), tk_rand(-1, 1), tk_rand(-1, 1)};
    ro_deriv_check chk;
    CU_ASSERT_EQUAL(ro_ocp_check_point(o, tk_rand(0, 1), 1, V, wf, wy, 0.0, 1e-9, &chk, &err), RO_OK);
    CU_ASSERT(chk.jac_worst <= 1e-7 && chk.hess_worst <= 1e-7 && chk.hess_checked >= 6);
    CU_ASSERT(chk.jac_missing == 0 && chk.hess_missing == 0);
    worst = fmax(worst, fmax(chk.jac_worst, chk.hess_worst));
  }
  printf("\n    worst %.1e ", worst);
  ro_ocp_free(o);
}

/* x' = u, |u| <= 1, x(t0) = 0, x(tf) = 1, min int 1 dt on t0 = 3: tf* = 4; no hess (the
 * free-time OCP then has none either: the transcription differences its Jacobians). */
static int unit_eval(void *d, double t, int side, const double *x, const double *u,
                     const double *p, double *f, double *y, double *fx, double *fu, double *fp,
                     double *yx, double *yu, double *yp)
{
  (void)d, (void)t, (void)side, (void)x, (void)p, (void)fp, (void)yp;
  if (f) f[0] = u[0];
  if (y) y[0] = 1.0;
  if (fx) fx[0] = 0.0;
  if (fu) fu[0] = 1.0;
  if (yx) yx[0] = 0.0;
  if (yu) yu[0] = 0.0;
  return 0;
}

static ro_ocp *unit_inner(void)
{
  static const char *const xn[] = {"x"}, *const un[] = {"u"}, *const yn[] = {"one"};
  ro_ocp *in = ro_ocp_alloc(1, 1, 0, 1, 0);
  if (!in) return NULL;
  in->s0 = 3.0, in->s1 = 5.0;
  in->x_names = xn, in->u_names = un, in->y_names = yn;
  in->x0_lo[0] = in->x0_hi[0] = 0.0, in->x1_lo[0] = in->x1_hi[0] = 1.0;
  in->u_lo[0] = -1.0, in->u_hi[0] = 1.0;
  in->eval = unit_eval;
  return in;
}

static ro_status unit_init(void *ctx, ro_colloc *c, double *v, ro_error *err)
{
  (void)ctx;
  double s[2] = {0.0, 1.0}, x[2] = {0.0, 1.0}, u[2] = {0.5, 0.5}, p = 6.0;
  return ro_colloc_guess(c, &p, 2, s, x, u, v, err);
}

static void test_t0(void)
{
  ro_ocp *o;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_ocp_free_time_create(unit_inner(), 0, 3.5, 20.0, 1.0, &o, &err), RO_OK);
  CU_ASSERT_PTR_NULL(o->hess);
  CU_ASSERT_EQUAL(o->np, 1);
  CU_ASSERT_STRING_EQUAL(o->p_names[0], "tf");
  CU_ASSERT_STRING_EQUAL(o->y_names[1], "dt*one");
  ro_mesh_settings ms = ro_mesh_settings_default();
  ms.h_max = ms.h_min = 0.1, ms.tol = 0.0;
  ro_solver_settings set = ro_solver_settings_default();
  set.progress = 0;
  ro_design_result r;
  CU_ASSERT_EQUAL_FATAL(ro_ocp_solve(o, &ms, &set, RO_OBJ_INTEGRAL, 1, unit_init, NULL, &r, &err), RO_OK);
  CU_ASSERT(r.converged);
  CU_ASSERT(fabs(r.z[0] - 4.0) <= 1e-8);        /* u = 1 is exact on any mesh */
  CU_ASSERT(fabs(r.objective - 1.0) <= 1e-8);   /* J = tf - t0 */
  printf("\n    t0 = 3: tf - 4 = %.2e, J - 1 = %.2e ", r.z[0] - 4.0, r.objective - 1.0);
  ro_design_result_clear(&r);
  ro_ocp_free(o);
}

/* Refused: tf bounds not above t0, a cost output out of range, an inner OCP with a
 * terminal cost or breakpoints (inner freed in every case: the ASan build checks), a
 * terminal cost without its Hessian pattern or with an upper-triangle entry. */
static void test_refused(void)
{
  ro_ocp *o = NULL;
  ro_error err;
  CU_ASSERT_EQUAL(ro_ocp_free_time_create(unit_inner(), 0, 3.0, 20.0, 1.0, &o, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NULL(o);
  CU_ASSERT(strstr(err.msg, "tf_lo") != NULL);
  CU_ASSERT_EQUAL(ro_ocp_free_time_create(unit_inner(), 1, 3.5, 20.0, 1.0, &o, &err), RO_ERR_INPUT);
  CU_ASSERT_EQUAL(ro_ocp_free_time_create(unit_inner(), 0, 5.0, 4.0, 1.0, &o, &err), RO_ERR_INPUT);
  ro_ocp *in = unit_inner();
  in->nbreak = 1, in->breaks[0] = 4.0;
  CU_ASSERT_EQUAL(ro_ocp_free_time_create(in, 0, 3.5, 20.0, 1.0, &o, &err), RO_ERR_INPUT);
  CU_ASSERT(strstr(err.msg, "breakpoints") != NULL);
  in = unit_inner();
  in->terminal = phi_tf;
  CU_ASSERT_EQUAL(ro_ocp_free_time_create(in, 0, 3.5, 20.0, 1.0, &o, &err), RO_ERR_INPUT);
  CU_ASSERT(strstr(err.msg, "terminal") != NULL);
  ro_benchmark b;
  CU_ASSERT_EQUAL_FATAL(ro_benchmark_create("min-time", &o, &b, &err), RO_OK);
  o->terminal = phi_tf;
  ro_mesh_settings ms = ro_mesh_settings_default();
  ro_colloc *c = NULL;
  CU_ASSERT_EQUAL(ro_colloc_create(o, &ms, RO_OBJ_INTEGRAL, -1, &c, &err), RO_ERR_INPUT);
  CU_ASSERT(strstr(err.msg, "pat_terminal") != NULL);
  unsigned char upper[9] = {0, 0, 0, 0, 0, 0, 1, 0, 0}; /* entry (0, 2) */
  o->pat_terminal = ro_csc_from_mask(3, 3, upper);
  CU_ASSERT_EQUAL(ro_colloc_create(o, &ms, RO_OBJ_INTEGRAL, -1, &c, &err), RO_ERR_INPUT);
  CU_ASSERT(strstr(err.msg, "lower triangle") != NULL);
  CU_ASSERT_PTR_NULL(c);
  ro_ocp_free(o);
}

int main(void)
{
  static CU_TestInfo tests[] = {
      {"min-time: tf* = 2, exact on even meshes, order 2 on odd", test_min_time},
      {"terminal-cost: J* analytic, orders 5 and 2", test_terminal_cost},
      {"min-time in Mayer form phi = tf", test_mayer},
      {"derivatives of the new terms against differences", test_derivatives},
      {"repeated Hessian triplets summed: a QP in one step", test_repeated_triplets},
      {"free time of a nonlinear problem: derivatives", test_nonlinear_points},
      {"free time with t0 = 3, no hess", test_t0},
      {"refused inputs", test_refused},
      CU_TEST_INFO_NULL};
  static CU_SuiteInfo suites[] = {{"ocp_terms", NULL, NULL, NULL, NULL, tests},
                                  CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
