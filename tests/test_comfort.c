/* Tests of EN 12299's P_CT (comfort.h; docs/comfort.md): the formula on hand-computed
 * values, the processing on sinusoids whose filtered maxima are known in closed form,
 * bad input, and P_CT of a re-simulated case-2 run independent of the sampling. */
#include "testkit.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "railopt/alloc.h"
#include "railopt/comfort.h"
#include "railopt/geometry.h"
#include "railopt/model.h"
#include "railopt/pipeline.h"
#include "railopt/problem.h"
#include "railopt/sim.h"

/* P_CT = max(0, A a + B j - C) + D r^E by hand (docs/comfort.md section 1):
 * standing, a 1 m/s^2, j 0.5 m/s^3, r 2 deg/s: 28.54 + 10.345 - 11.1 = 27.785 and
 * 0.185 * 2^2.283 = 0.185 * 4.866889 = 0.900374, total 28.685375;
 * seated: 8.97 + 4.84 - 5.9 = 7.91 and 0.120 * 2^1.626 = 0.120 * 3.086560 = 0.370387,
 * total 8.280387; a small motion (0.1, 0.1, 0) leaves only max(0, ...) = 0. */
static void test_formula(void)
{
  ro_pct_consts st = ro_pct_standing(), se = ro_pct_seated();
  CU_ASSERT_DOUBLE_EQUAL(ro_pct_value(&st, 1.0, 0.5, 2.0), 28.685375, 2e-6);
  CU_ASSERT_DOUBLE_EQUAL(ro_pct_value(&se, 1.0, 0.5, 2.0), 8.280387, 2e-6);
  CU_ASSERT_EQUAL(ro_pct_value(&st, 0.1, 0.1, 0.0), 0.0);
  CU_ASSERT_EQUAL(ro_pct_value(&se, 0.1, 0.1, 0.0), 0.0);
}

/* Sinusoids of f = 0.2 Hz sampled every 1 ms for 60 s, evaluated over [30, 60] s, where
 * the filters' transients (decay rate 2 pi 0.3 / sqrt 2 = 1.33 /s) are below 1e-17:
 * a 2nd-order Butterworth of cut-off fc passes amplitude 1 / sqrt(1 + (f/fc)^4), so
 * y''_m = 0.8 / sqrt(1 + (2/3)^4) = 0.731049 m/s^2; the 1 s difference of a sinusoid of
 * amplitude Y has amplitude 2 Y |sin(pi f T)|: y'''_m = 2 * 0.731049 * sin(0.2 pi)
 * = 0.859400 m/s^3; roll 0.05 rad/s = 2.864789 deg/s through 1 Hz: phidot_m =
 * 2.864789 / sqrt(1 + 0.0016) = 2.862500 deg/s.  Standing: 28.54 * 0.731049 + 20.69 *
 * 0.859400 - 11.1 = 27.545130, plus 0.185 * 2.862500^2.283 = 2.041370: 29.586499.
 * Seated: 8.97 * 0.731049 + 9.68 * 0.859400 - 5.9 = 8.976503, plus 0.120 *
 * 2.862500^1.626 = 0.663513: 9.640016. */
static void test_sinusoids(void)
{
  ro_int n = 60001;
  double *w = ro_malloc(sizeof(double) * 3 * (size_t)n), f = 0.2;
  CU_ASSERT_PTR_NOT_NULL_FATAL(w);
  double *t = w, *ay = w + n, *dr = w + 2 * n;
  for (ro_int k = 0; k < n; k++) {
    t[k] = 1e-3 * (double)k;
    ay[k] = 0.8 * sin(2 * RO_PI * f * t[k]);
    dr[k] = 0.05 * sin(2 * RO_PI * f * t[k] + 1.0);
  }
  ro_pct p;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_pct_signals(t, ay, dr, n, 30.0, 60.0, NULL, &p, &err), RO_OK);
  CU_ASSERT_DOUBLE_EQUAL(p.acc_max, 0.731049, 2e-6);
  CU_ASSERT_DOUBLE_EQUAL(p.jerk_max, 0.859400, 2e-6);
  CU_ASSERT_DOUBLE_EQUAL(p.roll_max, 2.862500, 2e-6);
  CU_ASSERT_DOUBLE_EQUAL(p.standing, 29.586499, 1e-4);
  CU_ASSERT_DOUBLE_EQUAL(p.seated, 9.640016, 1e-4);
  /* the same signals without a filter would give 0.8 m/s^2: the filter is applied */
  CU_ASSERT(p.acc_max < 0.75);
  ro_free(w);
}

static void test_bad_input(void)
{
  double t[3] = {0.0, 1.0, 0.5}, y[3] = {0};
  ro_pct p;
  ro_error err;
  CU_ASSERT_EQUAL(ro_pct_signals(t, y, y, 3, 0, 1, NULL, &p, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "non-decreasing"));
  CU_ASSERT(isnan(p.standing));
  CU_ASSERT_EQUAL(ro_pct_signals(t, y, y, 1, 0, 1, NULL, &p, &err), RO_ERR_INPUT);
  ro_pct_settings s = ro_pct_settings_default();
  s.window = 0;
  CU_ASSERT_EQUAL(ro_pct_signals(t, y, y, 2, 0, 1, &s, &p, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "window"));
}

/* Case 2's route (R 600 m, H 0.15 m, the standard 9th, l0 by the rule at v). */
static ro_route case2_route(double v)
{
  ro_curve c;
  ro_error err;
  ro_curve_standard(9, &c, &err);
  return ro_route_make(600.0, 0.15, ro_length_rule(9, 0.15, v, 0.056), c);
}

/* Case 2 (R 600 m, H 0.15 m, 24.26 m/s, standard 9th, l0 by the rule): the run reports
 * P_CT, the same (1e-3 relative) with the trajectory every 0.25 m and every 0.05 m, and
 * no P_CT without a trajectory. */
static void test_case2(void)
{
  double v = 24.26;
  ro_error err;
  ro_route r = case2_route(v);
  ro_model *m = NULL;
  CU_ASSERT_EQUAL_FATAL(ro_model_create("wagon2", NULL, v, &m, &err), RO_OK);
  ro_sim_settings s = ro_sim_settings_default();
  ro_sim_result a, b;
  s.ds_out = 0.25;
  CU_ASSERT_EQUAL_FATAL(ro_sim_run(m, &r, &s, &a, &err), RO_OK);
  s.ds_out = 0.05;
  CU_ASSERT_EQUAL_FATAL(ro_sim_run(m, &r, &s, &b, &err), RO_OK);
  CU_ASSERT_FATAL(a.ok && b.ok);
  printf("\n    case 2: y''_m %.6f m/s^2, y'''_m %.6f m/s^3, phidot_m %.6f deg/s, P_CT "
         "standing %.4f %%, seated %.4f %% (0.05 m: %.4f, %.4f)\n", a.pct.acc_max,
         a.pct.jerk_max, a.pct.roll_max, a.pct.standing, a.pct.seated, b.pct.standing,
         b.pct.seated);
  CU_ASSERT(a.pct.acc_max > 0 && a.pct.jerk_max > 0 && a.pct.roll_max > 0);
  CU_ASSERT(fabs(a.pct.standing - b.pct.standing) <= 1e-3 * b.pct.standing);
  CU_ASSERT(fabs(a.pct.seated - b.pct.seated) <= 1e-3 * b.pct.seated);
  CU_ASSERT(fabs(a.pct.jerk_max - b.pct.jerk_max) <= 1e-3 * b.pct.jerk_max);
  ro_sim_result_clear(&a);
  s.ds_out = 0;
  CU_ASSERT_EQUAL_FATAL(ro_sim_run(m, &r, &s, &a, &err), RO_OK);
  CU_ASSERT(isnan(a.pct.standing) && isnan(a.pct.seated));
  ro_sim_result_clear(&a);
  ro_sim_result_clear(&b);
  ro_model_free(m);
}

/* F(v) = (f, y) / rs of a model at v = (x, g), s = 3 m, rows scaled by rs (the row's
 * value or its change over one scale of the inputs), for tk_check_jacobian. */
typedef struct wctx {
  const ro_model *m;
  const double *rs;
} wctx;

static int wrap_fy(void *ctx, const double *v, double *out)
{
  const wctx *c = ctx;
  const ro_model *m = c->m;
  int rc = m->eval(m->data, 3.0, v, v + m->nx, out, out + m->nx, NULL, NULL, NULL, NULL);
  for (ro_int r = 0; r < m->nx + m->ny; r++) out[r] /= c->rs[r];
  return rc;
}

/* Row scales rs[nf] of the dense Jacobian J (nf x nv) at values fy, input scales sc; J's
 * rows divided by them. */
static void row_scale(ro_int nf, ro_int nv, const double *fy, const double *sc, double *J,
                      double *rs)
{
  for (ro_int r = 0; r < nf; r++) {
    rs[r] = fabs(fy[r]);
    for (ro_int c = 0; c < nv; c++) rs[r] = fmax(rs[r], fabs(J[r + nf * c]) * sc[c]);
    if (!(rs[r] > 0)) rs[r] = 1.0;
    for (ro_int c = 0; c < nv; c++) J[r + nf * c] /= rs[r];
  }
}

/* A random point of the wrapped wagon2: states within 0.3 of their scales, samples of a
 * canted curve (k ~ 1/600 1/m, phi ~ 0.1 rad) with random factors in [0.5, 1). */
static void wrap_point(const ro_model *M, double *v)
{
  static const double gs[RO_GS_N] = {1.0 / 600, 1e-4, 1e-5, 1e-3, 0.01, 0.1, 1e-3, 1e-4};
  for (ro_int k = 0; k < M->nx; k++) v[k] = tk_rand(-0.3, 0.3) * M->state_scale[k];
  for (ro_int k = 0; k < M->ng; k++) v[M->nx + k] = tk_rand(0.5, 1.0) * gs[k % RO_GS_N];
}

/* Worst difference of the model's Hessian H from the differenced D (pattern Q), relative
 * to the largest entry, the same over columns c0.. c1 - 1 relative to each entry, and the
 * largest difference entry outside the model's pattern. */
static void hess_compare(const ro_model *M, const ro_csc *Q, const double *H, const double *D,
                         ro_int c0, ro_int c1, double *rel, double *rel_cols, double *outside)
{
  const ro_csc *P = M->pat_hess;
  double hmax = 0, hdiff = 0, out = 0, cols = 0;
  for (ro_int c = 0; c < Q->n; c++)
    for (ro_int e = Q->p[c]; e < Q->p[c + 1]; e++) {
      ro_int r = Q->i[e], q = P->p[c];
      while (q < P->p[c + 1] && P->i[q] != r) q++;
      double h = q < P->p[c + 1] ? H[q] : 0.0;
      if (q == P->p[c + 1]) out = fmax(out, fabs(D[e]));
      hmax = fmax(hmax, fabs(h)), hdiff = fmax(hdiff, fabs(h - D[e]));
      if (c >= c0 && c < c1 && fabs(D[e]) > 0) cols = fmax(cols, fabs(h - D[e]) / fabs(D[e]));
    }
  *rel = hdiff / hmax, *rel_cols = cols, *outside = out / hmax;
}

/* The dense (f; y) x (x, g) Jacobian J of the blocks. */
static void stack_jac(const ro_model *M, const double *fx, const double *fg, const double *yx,
                      const double *yg, double *J)
{
  ro_int nx = M->nx, ny = M->ny, nf = nx + ny;
  for (ro_int c = 0; c < nx + M->ng; c++)
    for (ro_int r = 0; r < nf; r++)
      J[r + nf * c] = c < nx ? (r < nx ? fx[r + nx * c] : yx[r - nx + ny * c])
                             : (r < nx ? fg[r + nx * (c - nx)] : yg[r - nx + ny * (c - nx)]);
}

/* The comfort wrapper (model.h ro_model_comfort, docs/comfort.md section 9) of wagon2
 * with the p-norm states (p = 8): its Jacobians against central differences of its
 * values (1e-6 relative, 1e-7 of the row scale absolute), its exact Hessian against ro_model_hess_diff (differences of
 * its Jacobians, 1e-6 of the largest entry); the inner model's values pass unchanged. */
static void test_wrap_derivatives(void)
{
  ro_model *in = NULL, *M = NULL, *ref = NULL;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_model_create("wagon2", NULL, 24.26, &in, &err), RO_OK);
  CU_ASSERT_EQUAL_FATAL(ro_model_create("wagon2", NULL, 24.26, &ref, &err), RO_OK);
  ro_comfort_settings cs = ro_comfort_settings_default();
  cs.p = 8;
  CU_ASSERT_EQUAL_FATAL(ro_model_comfort(in, &cs, &M, &err), RO_OK);
  CU_ASSERT_EQUAL(M->nx, ref->nx + 8);
  CU_ASSERT_EQUAL(M->ny, ref->ny + 4);
  CU_ASSERT(ro_model_output_index(M, "jerk_b") == ref->ny + 3);
  ro_int nx = M->nx, ny = M->ny, ng = M->ng, nv = nx + ng, nf = nx + ny;
  double *w = ro_calloc((size_t)(3 * nf * nv + 2 * nv * nv + 4 * nv + 4 * nf), sizeof(double));
  CU_ASSERT_PTR_NOT_NULL_FATAL(w);
  double *fx = w, *fg = fx + nx * nx, *yx = fg + nx * ng, *yg = yx + ny * nx, *J = yg + ny * ng;
  double *v = J + nf * nv, *sc = v + nv, *H = sc + nv, *D = H + nv * nv, *wt = D + nv * nv;
  double *fy = wt + nf, *fyi = fy + nf, *rs = fyi + nf;
  tk_seed(11);
  wrap_point(M, v);
  CU_ASSERT_EQUAL_FATAL(M->eval(M->data, 3.0, v, v + nx, fy, fy + nx, fx, fg, yx, yg), 0);
  CU_ASSERT_EQUAL(ref->eval(ref->data, 3.0, v, v + nx, fyi, fyi + ref->nx, NULL, NULL, NULL, NULL), 0);
  double same = 0;
  for (ro_int k = 0; k < ref->nx; k++) same = fmax(same, fabs(fy[k] - fyi[k]));
  for (ro_int k = 0; k < ref->ny; k++) same = fmax(same, fabs(fy[nx + k] - fyi[ref->nx + k]));
  CU_ASSERT_EQUAL(same, 0.0);
  stack_jac(M, fx, fg, yx, yg, J);
  for (ro_int k = 0; k < nv; k++) sc[k] = k < nx ? M->state_scale[k] : fabs(v[k]);
  row_scale(nf, nv, fy, sc, J, rs);
  wctx wc = {M, rs};
  double worst = 0, rel = 0, outside = 0;
  int bad = tk_check_jacobian(wrap_fy, &wc, (int)nf, (int)nv, v, J, sc, 1e-5, 1e-6, 1e-7, &worst,
                              "wrapper");
  CU_ASSERT_EQUAL(bad, 0);
  for (ro_int k = 0; k < nf; k++) wt[k] = tk_rand(-1, 1);
  ro_model_hdiff *hd = NULL;
  CU_ASSERT_PTR_NOT_NULL_FATAL(M->hess);
  CU_ASSERT_EQUAL_FATAL(ro_model_hdiff_create(M, &hd, &err), RO_OK);
  CU_ASSERT_EQUAL(M->hess(M->data, 3.0, v, v + nx, wt, wt + nx, H), 0);
  CU_ASSERT_EQUAL(ro_model_hess_diff(hd, 3.0, v, v + nx, wt, wt + nx, D), 0);
  double rel_aux = 0;
  hess_compare(M, ro_model_hdiff_pattern(hd), H, D, ref->nx, nx, &rel, &rel_aux, &outside);
  printf("\n    wrapper: Jacobian worst %.1e relative, Hessian vs differences %.2e relative "
         "(added states' columns %.2e of each entry), outside pattern %.1e\n", worst, rel,
         rel_aux, outside);
  CU_ASSERT(rel <= 1e-6);
  CU_ASSERT(rel_aux <= 1e-6);
  CU_ASSERT(outside <= 1e-6);
  /* weights on the added rows only: the Hessian is the inner one at the shifted weights */
  for (ro_int k = 0; k < nf; k++)
    if (k < ref->nx || (k >= nx && k < nx + ref->ny)) wt[k] = 0.0;
  CU_ASSERT_EQUAL(M->hess(M->data, 3.0, v, v + nx, wt, wt + nx, H), 0);
  CU_ASSERT_EQUAL(ro_model_hess_diff(hd, 3.0, v, v + nx, wt, wt + nx, D), 0);
  hess_compare(M, ro_model_hdiff_pattern(hd), H, D, ref->nx, nx, &rel, &rel_aux, &outside);
  printf("    weights on the added rows only: %.2e relative\n", rel);
  CU_ASSERT(rel <= 1e-6);
  CU_ASSERT(outside <= 1e-6);
  ro_model_hdiff_free(hd);
  ro_free(w);
  ro_model_free(M), ro_model_free(ref);
}

/* Trapezoidal mean of |column k| of the outputs (k < 0: the trajectory's jerk). */
static double traj_mean_abs(const ro_traj *t, ro_int k)
{
  double m = 0;
  for (ro_int i = 1; i < t->n; i++) {
    double a = k < 0 ? t->jerk[i - 1] : t->y[(i - 1) * t->ny + k];
    double b = k < 0 ? t->jerk[i] : t->y[i * t->ny + k];
    m += 0.5 * (fabs(a) + fabs(b)) * (t->s[i] - t->s[i - 1]);
  }
  return m / (t->s[t->n - 1] - t->s[0]);
}

/* Case 2 (standard 9th) simulated by CVODES with the wrapped model: P_CT from the
 * wrapper's filter outputs a_pf, roll_f (ro_pct_filtered) equals P_CT of the post-hoc
 * filters of comfort.c on a_p, roll_rate_b of the same run (1e-3 relative: the post-hoc
 * trapezoidal filter's error, docs/comfort.md section 2); mean |jerk_b| within 5 % of
 * the mean of the run's exact |d a_b/dt| (docs/comfort.md section 9). */
static void test_wrap_cvodes(void)
{
  double v = 24.26;
  ro_error err;
  ro_route r = case2_route(v);
  ro_model *in = NULL, *M = NULL;
  CU_ASSERT_EQUAL_FATAL(ro_model_create("wagon2", NULL, v, &in, &err), RO_OK);
  CU_ASSERT_EQUAL_FATAL(ro_model_comfort(in, NULL, &M, &err), RO_OK);
  ro_sim_settings s = ro_sim_settings_default();
  s.ds_out = 0.05;
  ro_sim_result a;
  CU_ASSERT_EQUAL_FATAL(ro_sim_run(M, &r, &s, &a, &err), RO_OK);
  CU_ASSERT_FATAL(a.ok);
  const ro_traj *t = &a.traj;
  ro_int n = t->n, ia = ro_model_output_index(M, "a_pf"), ir = ro_model_output_index(M, "roll_f");
  double *w = ro_malloc(sizeof(double) * 3 * (size_t)n), *tt = w, *fa = w + n, *fr = w + 2 * n;
  CU_ASSERT_PTR_NOT_NULL_FATAL(w);
  for (ro_int k = 0; k < n; k++)
    tt[k] = t->s[k] / v, fa[k] = t->y[k * t->ny + ia], fr[k] = t->y[k * t->ny + ir];
  double mj = traj_mean_abs(t, ro_model_output_index(M, "jerk_b")), mx = traj_mean_abs(t, -1);
  ro_pct_settings ps = ro_pct_settings_default();
  ro_pct q;
  CU_ASSERT_EQUAL_FATAL(ro_pct_filtered(tt, fa, fr, n, r.Ls / v, (r.Ls + r.l0) / v + ps.t_after,
                                        &ps, &q, &err), RO_OK);
  printf("\n    wrapper filters: y''_m %.6f, y'''_m %.6f, phidot_m %.6f, P_CT %.5f / %.5f %%; "
         "post-hoc: %.6f, %.6f, %.6f, %.5f / %.5f %%; mean |jerk_b| %.6f, mean |d a_b/dt| "
         "%.6f\n", q.acc_max, q.jerk_max, q.roll_max, q.standing, q.seated, a.pct.acc_max,
         a.pct.jerk_max, a.pct.roll_max, a.pct.standing, a.pct.seated, mj, mx);
  CU_ASSERT(fabs(q.acc_max - a.pct.acc_max) <= 1e-3 * a.pct.acc_max);
  CU_ASSERT(fabs(q.jerk_max - a.pct.jerk_max) <= 1e-3 * a.pct.jerk_max);
  CU_ASSERT(fabs(q.roll_max - a.pct.roll_max) <= 1e-3 * a.pct.roll_max);
  CU_ASSERT(fabs(q.standing - a.pct.standing) <= 1e-3 * a.pct.standing);
  CU_ASSERT(fabs(mj - mx) <= 0.05 * mx);
  ro_free(w);
  ro_sim_result_clear(&a);
  ro_model_free(M);
}

/* Case02-short on one coarse trapezoidal mesh (h 4 m, mesh_tol 0) with objective
 * kind(output) and the inactive bound |jerk_b| <= 100 m/s^3 (so every solve has the
 * comfort wrapper's outputs); CVODES figures of the optimum into *r.  0 on success. */
static int comfort_solve(ro_objective_kind kind, const char *output, ro_design_result *r)
{
  ro_problem p;
  ro_error err;
  if (ro_problem_load(tk_path("tests/data/case02-short.ini"), &p, &err) != RO_OK) return -1;
  p.objective.kind = kind;
  snprintf(p.objective.output, sizeof p.objective.output, "%s", output);
  p.mesh.scheme = RO_SCHEME_TRAPEZOIDAL, p.mesh.tol = 0, p.mesh.h_max = p.mesh.h_min = 4;
  ro_bound_spec *b = &p.bounds[p.nbounds++];
  snprintf(b->name, sizeof b->name, "jerk_b");
  b->lo = -100, b->hi = 100, b->line = 0;
  ro_status st = ro_design_solve(&p, NULL, NULL, NULL, r, &err);
  if (st != RO_OK) printf("\n    %s\n", err.msg);
  return st == RO_OK && r->info.status == RO_SOLVE_CONVERGED && r->sim_opt.ok ? 0 : -1;
}

/* P_CT standing (docs/comfort.md section 10) on comfort_solve's mesh: as the objective
 * (pct_bound 0) or as the bound P_CT <= hi over the QF1 objective; the problem as the
 * reader makes it (read_pct.c). */
static int pct_solve(double hi, ro_design_result *r)
{
  ro_problem p;
  ro_error err;
  if (ro_problem_load(tk_path("tests/data/case02-short.ini"), &p, &err) != RO_OK) return -1;
  ro_objective_spec *o = &p.objective;
  static const char *const out[3] = {"a_pf", "jerk_pf", "roll_f"};
  int t0 = hi > 0 ? 1 : 0;
  o->term[0] = (ro_objective_term){"a_b", 1.0, RO_OBJ_MEAN_ABS};
  for (int k = 0; k < 3; k++) {
    o->term[t0 + k] = (ro_objective_term){"", hi > 0 ? 0.0 : 1.0, RO_OBJ_MAX_ABS};
    snprintf(o->term[t0 + k].output, RO_NAME_LEN, "%s", out[k]);
  }
  o->nterm = t0 + 3, o->pct_term = t0, o->worst = hi <= 0;
  o->pct = hi <= 0, o->pct_bound = hi > 0, o->pct_hi = hi;
  snprintf(o->output, sizeof o->output, "%s", o->term[0].output);
  p.mesh.scheme = RO_SCHEME_TRAPEZOIDAL, p.mesh.tol = 0, p.mesh.h_max = p.mesh.h_min = 4;
  ro_status st = ro_design_solve(&p, NULL, NULL, NULL, r, &err);
  if (st != RO_OK) printf("\n    %s\n", err.msg);
  return st == RO_OK && r->info.status == RO_SOLVE_CONVERGED && r->sim_opt.ok ? 0 : -1;
}

/* P_CT as the objective lowers the post-hoc P_CT of the QF1 optimum, and its NLP value
 * (an upper bound: jerk_pf's max bounds the 1 s difference quotient) is >= the post-hoc
 * value; P_CT <= 0.3 over QF1 (the QF1 optimum's 0.38, the P_CT optimum's 0.27) holds
 * post hoc within 1e-3 (the h 4 m mesh's margin, section 10) and is active.  q: the QF1
 * optimum of comfort_solve (shared with test_comfort_solves). */
static void pct_checks(const ro_design_result *q)
{
  const ro_design_result q1 = *q;
  ro_design_result po, pb;
  memset(&po, 0, sizeof po), memset(&pb, 0, sizeof pb);
  CU_ASSERT_EQUAL_FATAL(pct_solve(0.0, &po), 0);
  CU_ASSERT_EQUAL_FATAL(pct_solve(0.3, &pb), 0);
  printf("\n    P_CT standing %%: QF1 optimum %.4f; P_CT optimum NLP %.4f, post hoc %.4f; "
         "P_CT <= 0.3: post hoc %.4f, QF1 %.6f against %.6f\n", q1.sim_opt.pct.standing,
         po.objective, po.sim_opt.pct.standing, pb.sim_opt.pct.standing, pb.objective_sim,
         q1.objective_sim);
  CU_ASSERT(po.sim_opt.pct.standing < q1.sim_opt.pct.standing);
  CU_ASSERT(po.objective >= po.sim_opt.pct.standing);
  CU_ASSERT(po.objective_sim == po.sim_opt.pct.standing); /* the report's CVODES figure */
  CU_ASSERT(pb.sim_opt.pct.standing <= 0.3 + 1e-3);
  CU_ASSERT(pb.sim_opt.pct.standing >= 0.3 - 1e-2); /* active */
  CU_ASSERT(pb.objective_sim > q1.objective_sim);
  ro_design_result_clear(&po), ro_design_result_clear(&pb);
}

/* QF2 = mean |jerk_b| and the roll term of P_CT (max |roll_f|, docs/comfort.md
 * section 9) as objectives against the QF1 optimum, all from CVODES re-simulations of
 * the optima: the QF2 optimum's QF2 is below the QF1 optimum's, and the max |roll_f|
 * optimum's post-hoc P_CT (comfort.c's filters on a_p, roll_rate_b) below the QF1
 * optimum's, standing and seated (at the balance speed P_CT is its roll term); then
 * P_CT itself as the objective and as a bound (pct_checks). */
static void test_comfort_solves(void)
{
  ro_design_result q1, q2, pr;
  memset(&q1, 0, sizeof q1), memset(&q2, 0, sizeof q2), memset(&pr, 0, sizeof pr);
  CU_ASSERT_EQUAL_FATAL(comfort_solve(RO_OBJ_MEAN_ABS, "a_b", &q1), 0);
  CU_ASSERT_EQUAL_FATAL(comfort_solve(RO_OBJ_MEAN_ABS, "jerk_b", &q2), 0);
  CU_ASSERT_EQUAL_FATAL(comfort_solve(RO_OBJ_MAX_ABS, "roll_f", &pr), 0);
  ro_model *in = NULL, *M = NULL;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_model_create("wagon2", NULL, 24.26, &in, &err), RO_OK);
  CU_ASSERT_EQUAL_FATAL(ro_model_comfort(in, NULL, &M, &err), RO_OK);
  ro_int ij = ro_model_output_index(M, "jerk_b");
  CU_ASSERT_FATAL(ij >= 0 && M->ny == q1.sim_opt.traj.ny);
  ro_model_free(M);
  double qf2_q1 = traj_mean_abs(&q1.sim_opt.traj, ij), qf2_q2 = traj_mean_abs(&q2.sim_opt.traj, ij);
  printf("\n    QF2 (mean |jerk_b|, m/s^3): QF1 optimum %.6f, QF2 optimum %.6f (its objective "
         "%.6f by collocation, %.6f by CVODES, %d iterations)\n    P_CT standing / seated %%: QF1 optimum %.4f / %.4f, QF2 "
         "optimum %.4f / %.4f, max |roll_f| optimum %.4f / %.4f (phidot_m %.4f deg/s against "
         "%.4f)\n", qf2_q1, qf2_q2, q2.objective, q2.objective_sim,
         (int)q2.info.iterations, q1.sim_opt.pct.standing,
         q1.sim_opt.pct.seated, q2.sim_opt.pct.standing, q2.sim_opt.pct.seated,
         pr.sim_opt.pct.standing, pr.sim_opt.pct.seated, pr.sim_opt.pct.roll_max,
         q1.sim_opt.pct.roll_max);
  CU_ASSERT(qf2_q2 < qf2_q1);
  CU_ASSERT(pr.sim_opt.pct.standing < q1.sim_opt.pct.standing);
  CU_ASSERT(pr.sim_opt.pct.seated < q1.sim_opt.pct.seated);
  pct_checks(&q1);
  ro_design_result_clear(&q1), ro_design_result_clear(&q2), ro_design_result_clear(&pr);
}

int main(int argc, char **argv)
{
  CU_TestInfo tests[] = {{"formula on hand-computed values", test_formula},
                         {"sinusoids with closed-form maxima", test_sinusoids},
                         {"bad input", test_bad_input},
                         {"case 2 re-simulation, two samplings", test_case2},
                         {"comfort wrapper: Jacobians and Hessian", test_wrap_derivatives},
                         {"comfort wrapper: filters in CVODES against post-hoc", test_wrap_cvodes},
                         {"QF2, the roll term of P_CT and P_CT (objective, bound)", test_comfort_solves},
                         CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"p_ct", NULL, NULL, NULL, NULL, tests}, CU_SUITE_INFO_NULL};
  return tk_main(argc, argv, suites, NULL);
}
