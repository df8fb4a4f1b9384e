/* Weighted sums of objective terms (docs/collocation.md section 5.6; docs/problem-file.md,
 * "[scenario NAME]"): the transcription's values and derivatives of several terms, the
 * weighted sum of two objective scenarios, a weight on one term, the reader's checks. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "testkit.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "pkit.h"
#include "railopt/benchmarks.h"
#include "railopt/design.h"
#include "railopt/pipeline.h"
#include "railopt/railopt.h"
#include "railopt/shoot.h"
#include "../src/transcription/colloc_impl.h"

/* Validation problem `name` with scheme sc on 8 intervals, objective kind as two terms
 * w0 = 0.7, w1 = 1.3 on its objective output (nterm 2) or as the plain one (nterm 0). */
static ro_colloc *terms_colloc(const char *name, ro_scheme sc, ro_objective_kind kind, int nterm,
                               ro_ocp **o)
{
  ro_benchmark b;
  ro_error err;
  ro_colloc *c = NULL;
  if (ro_benchmark_create(name, o, &b, &err) != RO_OK) return NULL;
  if (b.obj_output < 0 || (*o)->linear_p[b.obj_output]) return NULL;
  (*o)->obj_nterm = nterm;
  (*o)->obj_out[0] = (*o)->obj_out[1] = b.obj_output;
  (*o)->obj_weight[0] = 0.7, (*o)->obj_weight[1] = 1.3;
  ro_mesh_settings ms = ro_mesh_settings_default();
  ms.scheme = sc, ms.h_max = ms.h_min = ((*o)->s1 - (*o)->s0) / 8;
  if (ro_colloc_create(*o, &ms, kind, b.obj_output, &c, &err) != RO_OK) printf("%s\n", err.msg);
  else ro_colloc_set_abs_band(c, 0.05); /* the NLP's Huber band: smooth |y| */
  return c;
}

/* Objective at x of problem name, kind, scheme with nterm terms (x sized by the call). */
static double objective_at(const char *name, ro_scheme sc, ro_objective_kind kind, int nterm,
                           const double *x, ro_int nx_plain)
{
  ro_ocp *o = NULL;
  ro_colloc *c = terms_colloc(name, sc, kind, nterm, &o);
  double f = NAN;
  if (c) {
    const ro_nlp *nlp = ro_colloc_nlp(c);
    double *v = calloc((size_t)nlp->n, sizeof(double));
    memcpy(v, x, sizeof(double) * (size_t)nx_plain); /* parameters, states, controls */
    ro_colloc_eval_points(c, v, 0);
    ro_colloc_set_slacks(c, v, 0.0);
    nlp->eval_f(nlp->data, v, 1, &f);
    free(v);
  }
  ro_colloc_free(c);
  ro_ocp_free(o);
  return f;
}

/* The derivative checker on c's NLP at v (Jacobian and exact Hessian: worst <= 1e-6,
 * nothing outside the patterns) and its objective f = want to 1e-12 (not with a terminal
 * cost: phi(x(s1), p) is no term, added once); frees v, c and o. */
static void check_point(ro_colloc *c, ro_ocp *o, double *v, const char *label, double f,
                        double want)
{
  ro_deriv_check chk;
  ro_error err;
  CU_ASSERT_EQUAL(ro_nlp_check_derivatives_tol(ro_colloc_nlp(c), v, NULL, 0.0, 1e-9, &chk, &err), RO_OK);
  printf("\n    %s: J %.6g = %.6g; jac worst %.1e, hess worst %.1e (%d), %d+%d outside ", label,
         f, want, chk.jac_worst, chk.hess_worst, (int)chk.hess_checked, (int)chk.jac_missing,
         (int)chk.hess_missing);
  if (!o->terminal) CU_ASSERT(fabs(f - want) <= 1e-12 * fmax(1.0, fabs(f)));
  CU_ASSERT(chk.jac_worst <= 1e-6 && chk.hess_worst <= 1e-6);
  CU_ASSERT(chk.jac_missing == 0 && chk.hess_missing == 0);
  free(v);
  ro_colloc_free(c);
  ro_ocp_free(o);
}

/* Every validation problem with a state-dependent objective output, kinds integral and
 * mean_abs (slacks with the trapezoidal rule, the interpolant with Hermite-Simpson): two
 * terms of weights 0.7 and 1.3 on the same output give 2 x the plain objective at a
 * random point (slacks set from the outputs), and the derivative checker passes on the
 * Jacobian and the exact Hessian (worst <= 1e-6, nothing outside the patterns). */
static void test_terms_derivatives(void)
{
  const char *const *names = ro_benchmark_names();
  const ro_objective_kind kinds[3] = {RO_OBJ_INTEGRAL, RO_OBJ_MEAN_ABS, RO_OBJ_MEAN_ABS};
  const ro_scheme schemes[3] = {RO_SCHEME_HERMITE_SIMPSON, RO_SCHEME_TRAPEZOIDAL,
                                RO_SCHEME_HERMITE_SIMPSON};
  int checked = 0;
  tk_seed(0);
  for (int k = 0; names[k]; k++)
    for (int i = 0; i < 3; i++) {
      ro_ocp *o = NULL;
      ro_colloc *c = terms_colloc(names[k], schemes[i], kinds[i], 2, &o);
      if (!c) {
        ro_ocp_free(o);
        continue;
      }
      const ro_nlp *nlp = ro_colloc_nlp(c);
      double *v = calloc((size_t)nlp->n, sizeof(double)), f2;
      for (ro_int j = 0; j < nlp->n; j++) v[j] = tk_rand(-0.5, 0.5);
      ro_colloc_eval_points(c, v, 0); /* the outputs, then the slacks from them */
      ro_colloc_set_slacks(c, v, 0.0);
      nlp->eval_f(nlp->data, v, 1, &f2);
      /* parameters, states and controls come first, then one slack per point and term */
      double f1 = objective_at(names[k], schemes[i], kinds[i], 0, v, 
                              c->pt[c->qpt[0]].sv >= 0 ? c->pt[c->qpt[0]].sv : c->nvar);
      char label[96];
      snprintf(label, sizeof label, "%s %s %s", names[k], ro_objective_name(kinds[i]),
               ro_scheme_name(schemes[i]));
      check_point(c, o, v, label, f2, 2.0 * f1);
      checked++;
    }
  CU_ASSERT(checked >= 3);
}

/* The four kinds as four terms on the objective output of validation problem name. */
static const ro_objective_kind mix_kind[4] = {RO_OBJ_MEAN_ABS, RO_OBJ_MEAN_SQUARE, RO_OBJ_MAX_ABS,
                                              RO_OBJ_INTEGRAL};
static const double mix_w[4] = {0.7, 1.3, 0.4, 0.9};

static ro_colloc *mixed_colloc(const char *name, ro_scheme sc, int worst, ro_ocp **o)
{
  ro_benchmark b;
  ro_error err;
  ro_colloc *c = NULL;
  if (ro_benchmark_create(name, o, &b, &err) != RO_OK) return NULL;
  if (b.obj_output < 0 || (*o)->linear_p[b.obj_output]) return NULL;
  (*o)->obj_nterm = 4;
  for (int t = 0; t < 4; t++)
    (*o)->obj_out[t] = b.obj_output, (*o)->obj_weight[t] = mix_w[t],
    (*o)->obj_kind[t] = (int)mix_kind[t] + 1;
  (*o)->obj_worst = worst;
  ro_mesh_settings ms = ro_mesh_settings_default();
  ms.scheme = sc, ms.h_max = ms.h_min = ((*o)->s1 - (*o)->s0) / 8;
  if (ro_colloc_create(*o, &ms, RO_OBJ_MEAN_ABS, b.obj_output, &c, &err) != RO_OK) printf("%s\n", err.msg);
  else ro_colloc_set_abs_band(c, 0.05);
  return c;
}

/* Mixed kinds (section 5.6): on every validation problem with a state-dependent
 * objective output, 0.7 mean_abs + 1.3 mean_square + 0.4 max_abs + 0.9 integral of it
 * (slacks with the trapezoidal rule, the interpolant with Hermite-Simpson) equals the
 * same sum of the four plain objectives at a random point (1e-12), and the derivative
 * checker passes on its Jacobian and exact Hessian; their worst case (section 5.7, zeta
 * set from the terms) is the largest of the four, its derivatives checked the same way
 * (the multipliers of the worst-case rows random, as every row's). */
static void test_mixed_derivatives(void)
{
  const char *const *names = ro_benchmark_names();
  const ro_scheme schemes[2] = {RO_SCHEME_TRAPEZOIDAL, RO_SCHEME_HERMITE_SIMPSON};
  int checked = 0;
  tk_seed(1);
  for (int k = 0; names[k]; k++)
    for (int i = 0; i < 4; i++) {
      ro_ocp *o = NULL;
      int worst = i >= 2;
      ro_colloc *c = mixed_colloc(names[k], schemes[i % 2], worst, &o);
      if (!c) {
        ro_ocp_free(o);
        continue;
      }
      const ro_nlp *nlp = ro_colloc_nlp(c);
      double *v = calloc((size_t)nlp->n, sizeof(double)), f, sum = 0.0, wmax = -HUGE_VAL;
      for (ro_int j = 0; j < nlp->n; j++) v[j] = tk_rand(-0.5, 0.5);
      ro_colloc_eval_points(c, v, 0);
      ro_colloc_set_slacks(c, v, 0.0);
      nlp->eval_f(nlp->data, v, 1, &f);
      ro_int prefix = o->np + c->nslot * o->nx + c->npt * o->nu; /* p, states, controls */
      for (int t = 0; t < 4; t++) {
        double j = mix_w[t] * objective_at(names[k], schemes[i % 2], mix_kind[t], 0, v, prefix);
        sum += j, wmax = fmax(wmax, j);
      }
      if (worst) sum = wmax;
      char label[96];
      snprintf(label, sizeof label, "%s %s %s", names[k], ro_scheme_name(schemes[i % 2]),
               worst ? "worst" : "sum");
      if (worst) CU_ASSERT(c->zeta >= 0 && c->n_wc_rows == 4);
      check_point(c, o, v, label, f, sum);
      checked++;
    }
  CU_ASSERT(checked >= 3);
}

/* Composite rows (docs/collocation.md section 5.8) on validation problem name: three
 * max_abs terms on its objective output, the first two over the horizon's middle half
 * (a window), rows g1 = 0.3 + 1.2 tau_0 + 0.8 tau_1 + 0.5 tau_2^2.283 and
 * g2 = 0.7 tau_2^1.626 (tau_2 >= 1e-3); with worst the worst case over them, else
 * 0.7 mean_abs + the terms of weight 0 with g1 <= 2, g2 <= 1 as bound rows. */
static ro_colloc *comp_colloc(const char *name, ro_scheme sc, int worst, ro_ocp **o)
{
  ro_benchmark b;
  ro_error err;
  ro_colloc *c = NULL;
  if (ro_benchmark_create(name, o, &b, &err) != RO_OK) return NULL;
  if (b.obj_output < 0 || (*o)->linear_p[b.obj_output]) return NULL;
  ro_ocp *q = *o;
  int t0 = worst ? 0 : 1;
  q->obj_nterm = t0 + 3;
  q->obj_out[0] = b.obj_output, q->obj_weight[0] = 0.7, q->obj_kind[0] = RO_OBJ_MEAN_ABS + 1;
  for (int t = t0; t < t0 + 3; t++)
    q->obj_out[t] = b.obj_output, q->obj_weight[t] = worst, q->obj_kind[t] = RO_OBJ_MAX_ABS + 1;
  for (int t = t0; t < t0 + 2; t++)
    q->obj_window[t] = 1, q->obj_win_lo[t] = q->s0 + 0.25 * (q->s1 - q->s0),
    q->obj_win_hi[t] = q->s0 + 0.75 * (q->s1 - q->s0);
  q->obj_tau_lo[t0 + 2] = 1e-3;
  q->obj_worst = worst, q->obj_ncomp = 2;
  ro_ocp_comp g1 = {{0}, {0}, 0.3, -HUGE_VAL, 2.0}, g2 = {{0}, {0}, 0.0, -HUGE_VAL, 1.0};
  g1.c[t0] = 1.2, g1.c[t0 + 1] = 0.8, g1.c[t0 + 2] = 0.5;
  g1.e[t0] = g1.e[t0 + 1] = 1.0, g1.e[t0 + 2] = 2.283;
  g2.c[t0 + 2] = 0.7, g2.e[t0 + 2] = 1.626;
  q->obj_comp[0] = g1, q->obj_comp[1] = g2;
  ro_mesh_settings ms = ro_mesh_settings_default();
  ms.scheme = sc, ms.h_max = ms.h_min = (q->s1 - q->s0) / 8;
  if (ro_colloc_create(q, &ms, RO_OBJ_MEAN_ABS, b.obj_output, &c, &err) != RO_OK) printf("%s\n", err.msg);
  else ro_colloc_set_abs_band(c, 0.05);
  return c;
}

/* The maximum of |y| at c's objective points with s in [lo, hi] (floor f). */
static double window_max(const ro_colloc *c, ro_int k, double lo, double hi, double f)
{
  for (ro_int m = 0; m < c->nq; m++) {
    const cpoint *P = &c->pt[c->qpt[m]];
    if (P->s >= lo && P->s <= hi) f = fmax(f, fabs(c->buf[c->qpt[m]].y[k]));
  }
  return f;
}

/* Composite rows and windows (section 5.8), as the worst case and as bound rows, on
 * every validation problem with a state-dependent objective output: at a random point
 * with the taus set from the outputs, the windowed taus are the maxima over their
 * windows (the unwindowed one over the horizon, at least its floor), the rows' values
 * are g_r(tau) (- zeta), their bounds (-inf, 0) or (-inf, hi_r), the rows tau -+ y of
 * a point outside the window relaxed; the derivative checker passes on the Jacobian
 * and the exact Hessian (the tau^e diagonal among it; worst <= 1e-6, nothing outside). */
static void test_comp_derivatives(void)
{
  const char *const *names = ro_benchmark_names();
  int checked = 0;
  tk_seed(2);
  for (int k = 0; names[k]; k++)
    for (int worst = 0; worst < 2; worst++) {
      ro_ocp *o = NULL;
      ro_scheme sc = worst ? RO_SCHEME_HERMITE_SIMPSON : RO_SCHEME_TRAPEZOIDAL;
      ro_colloc *c = comp_colloc(names[k], sc, worst, &o);
      if (!c) {
        ro_ocp_free(o);
        continue;
      }
      const ro_nlp *nlp = ro_colloc_nlp(c);
      int t0 = !worst;
      double *v = calloc((size_t)(3 * nlp->n + 4 * nlp->m), sizeof(double)), f;
      double *xl = v + nlp->n, *xu = xl + nlp->n, *g = xu + nlp->n, *gl = g + nlp->m, *gu = gl + nlp->m;
      for (ro_int j = 0; j < nlp->n; j++) v[j] = tk_rand(-0.5, 0.5);
      ro_colloc_eval_points(c, v, 0);
      ro_colloc_set_slacks(c, v, 0.0);
      nlp->eval_f(nlp->data, v, 1, &f);
      nlp->eval_g(nlp->data, v, 0, g);
      nlp->bounds(nlp->data, xl, xu, gl, gu);
      ro_int ko = o->obj_out[0];
      double tau[3] = {window_max(c, ko, o->obj_win_lo[t0], o->obj_win_hi[t0], 0.0), 0.0,
                       window_max(c, ko, -HUGE_VAL, HUGE_VAL, 1e-3)};
      tau[1] = tau[0];
      CU_ASSERT(fabs(v[c->ttau[t0]] - tau[0]) <= 1e-15 && fabs(v[c->ttau[t0 + 2]] - tau[2]) <= 1e-15);
      CU_ASSERT(xl[c->ttau[t0 + 2]] == 1e-3 && xl[c->ttau[t0]] == -HUGE_VAL);
      double gw[2] = {0.3 + 1.2 * tau[0] + 0.8 * tau[1] + 0.5 * pow(tau[2], 2.283),
                      0.7 * pow(tau[2], 1.626)};
      double zeta = worst ? fmax(gw[0], gw[1]) : 0.0;
      for (int r = 0; r < 2; r++) {
        CU_ASSERT(fabs(g[c->row_wc + r] - (gw[r] - zeta)) <= 1e-12);
        CU_ASSERT(gl[c->row_wc + r] == -HUGE_VAL && gu[c->row_wc + r] == (worst ? 0.0 : 2.0 - r));
      }
      if (worst && !o->terminal) CU_ASSERT(fabs(f - zeta) <= 1e-12); /* phi added once */
      int relaxed = 0, kept = 0;
      for (ro_int m = 0; m < c->nq; m++) {
        double s = c->pt[c->qpt[m]].s, lo = gl[ro_colloc_obj_row(c, m, t0, 0)];
        int in = s >= o->obj_win_lo[t0] && s <= o->obj_win_hi[t0];
        relaxed += !in && lo == -HUGE_VAL, kept += in && lo == 0.0;
        CU_ASSERT(in ? lo == 0.0 : lo == -HUGE_VAL);
        CU_ASSERT(gl[ro_colloc_obj_row(c, m, t0 + 2, 1)] == 0.0);
      }
      CU_ASSERT(relaxed > 0 && kept > 0);
      char label[96];
      snprintf(label, sizeof label, "%s %s composite %s", names[k], ro_scheme_name(sc),
               worst ? "worst" : "bound");
      CU_ASSERT(c->n_wc_rows == 2 && (c->zeta >= 0) == worst && c->hp.n >= 0);
      check_point(c, o, v, label, f, f);
      checked++;
    }
  CU_ASSERT(checked >= 3);
}

/* case02-short coarse: h 4 m, no refinement, scheme sc. */
static void coarse(ro_problem *p, ro_scheme sc)
{
  p->mesh.h_max = p->mesh.h_min = 4.0;
  p->mesh.tol = 0.0;
  p->mesh.scheme = sc;
  p->solver.progress = 0;
}

static double max_dA(const ro_design_result *a, const ro_design_result *b)
{
  double d = 0.0;
  for (ro_int i = 0; i < a->ncoef; i++) d = fmax(d, fabs(a->A[i] - b->A[i]));
  return d;
}

/* One term of weight 2 (a_b) on case02-short, slacks (trapezoidal) and the interpolant
 * (Radau IIA): the same curve (coefficients 1e-6) and twice the objective, in the NLP
 * (1e-8 relative: Ipopt's stopping) and in the CVODES re-simulation (1e-6). */
static void test_weight_two(void)
{
  const ro_scheme sc[2] = {RO_SCHEME_TRAPEZOIDAL, RO_SCHEME_RADAU3};
  for (int k = 0; k < 2; k++) {
    ro_problem one, two;
    ro_error err;
    ro_design_result r1, r2;
    memset(&r1, 0, sizeof r1), memset(&r2, 0, sizeof r2);
    CU_ASSERT_EQUAL_FATAL(ro_problem_load(tk_path("tests/data/case02-short.ini"), &one, &err), RO_OK);
    two = one;
    two.objective.nterm = 1;
    snprintf(two.objective.term[0].output, RO_NAME_LEN, "a_b");
    two.objective.term[0].weight = 2.0, two.objective.term[0].kind = RO_OBJ_MEAN_ABS;
    coarse(&one, sc[k]), coarse(&two, sc[k]);
    TK_ASSERT_OR(ro_design_solve(&one, NULL, NULL, NULL, &r1, &err) == RO_OK, done);
    TK_ASSERT_OR(ro_design_solve(&two, NULL, NULL, NULL, &r2, &err) == RO_OK, done);
    printf("\n    %s: J %.10g (%d it), 2 x J: %.10g (%d it), simulated %.10g, %.10g; max |dA| %.1e ",
           ro_scheme_name(sc[k]), r1.objective, r1.info.iterations, r2.objective,
           r2.info.iterations, r1.objective_sim, r2.objective_sim, max_dA(&r1, &r2));
    CU_ASSERT(r1.converged && r2.converged);
    CU_ASSERT(max_dA(&r1, &r2) <= 1e-6);
    CU_ASSERT(fabs(r2.objective - 2.0 * r1.objective) <= 1e-8 * r2.objective);
    CU_ASSERT(fabs(r2.objective_sim - 2.0 * r1.objective_sim) <= 1e-6 * r2.objective_sim);
  done:
    ro_design_result_clear(&r1);
    ro_design_result_clear(&r2);
  }
}

/* terms = a*mean_abs(a_b) + b*mean_square(a_b) into p's objective. */
static void abs_square(ro_problem *p, double a, double b)
{
  p->objective.nterm = 2;
  for (int t = 0; t < 2; t++) snprintf(p->objective.term[t].output, RO_NAME_LEN, "a_b");
  p->objective.term[0].kind = RO_OBJ_MEAN_ABS, p->objective.term[0].weight = a;
  p->objective.term[1].kind = RO_OBJ_MEAN_SQUARE, p->objective.term[1].weight = b;
}

/* case02-short, mean_abs(a_b) + 10 mean_square(a_b) (the second about a fifth of the
 * first) against twice it, slacks (trapezoidal) and the interpolant (Radau IIA), h 4 m:
 * the same curve (1e-6) and twice the objective (NLP 1e-8, CVODES 1e-6); the collocation
 * objective agrees with the CVODES sum of the same terms as QF1 alone does (its
 * relative difference at most 2 x QF1's + 1e-6). */
static void test_mixed_case(void)
{
  const ro_scheme sc[2] = {RO_SCHEME_TRAPEZOIDAL, RO_SCHEME_RADAU3};
  for (int k = 0; k < 2; k++) {
    ro_problem qf1, one, two;
    ro_error err;
    ro_design_result r0, r1, r2;
    memset(&r0, 0, sizeof r0), memset(&r1, 0, sizeof r1), memset(&r2, 0, sizeof r2);
    CU_ASSERT_EQUAL_FATAL(ro_problem_load(tk_path("tests/data/case02-short.ini"), &qf1, &err), RO_OK);
    one = two = qf1;
    abs_square(&one, 1.0, 10.0), abs_square(&two, 2.0, 20.0);
    coarse(&qf1, sc[k]), coarse(&one, sc[k]), coarse(&two, sc[k]);
    TK_ASSERT_OR(ro_design_solve(&qf1, NULL, NULL, NULL, &r0, &err) == RO_OK, done);
    TK_ASSERT_OR(ro_design_solve(&one, NULL, NULL, NULL, &r1, &err) == RO_OK, done);
    TK_ASSERT_OR(ro_design_solve(&two, NULL, NULL, NULL, &r2, &err) == RO_OK, done);
    double d0 = fabs(r0.objective - r0.objective_sim) / r0.objective_sim;
    double d1 = fabs(r1.objective - r1.objective_sim) / r1.objective_sim;
    printf("\n    %s: QF1 %.10g (CVODES %.10g, %.1e); sum %.10g (%d it, CVODES %.10g, %.1e), "
           "2 x: %.10g (%d it, CVODES %.10g); max |dA| %.1e ", ro_scheme_name(sc[k]),
           r0.objective, r0.objective_sim, d0, r1.objective, r1.info.iterations,
           r1.objective_sim, d1, r2.objective, r2.info.iterations, r2.objective_sim, max_dA(&r1, &r2));
    CU_ASSERT(r0.converged && r1.converged && r2.converged);
    CU_ASSERT(max_dA(&r1, &r2) <= 1e-6);
    CU_ASSERT(fabs(r2.objective - 2.0 * r1.objective) <= 1e-8 * r2.objective);
    CU_ASSERT(fabs(r2.objective_sim - 2.0 * r1.objective_sim) <= 1e-6 * r2.objective_sim);
    CU_ASSERT(r1.objective > 1.1 * r0.objective); /* the square term counts */
    CU_ASSERT(d1 <= 2.0 * d0 + 1e-6);
  done:
    ro_design_result_clear(&r0);
    ro_design_result_clear(&r1);
    ro_design_result_clear(&r2);
  }
}

/* Two identical objective scenarios of weight 0.5 (tests/data/scenarios-half.ini): the
 * weighted sum is the single QF1, so the single optimum (coefficients 1e-6, objective
 * 1e-8), the CVODES objective (sum of the stacked run's terms) the single one's, and
 * each scenario's own re-simulation the single QF1. */
static void test_scenarios_half(void)
{
  ro_problem one, two;
  ro_error err;
  ro_design_result r1, r2;
  memset(&r1, 0, sizeof r1), memset(&r2, 0, sizeof r2);
  CU_ASSERT_EQUAL_FATAL(ro_problem_load(tk_path("tests/data/case02-short.ini"), &one, &err), RO_OK);
  CU_ASSERT_EQUAL_FATAL(ro_problem_load(tk_path("tests/data/scenarios-half.ini"), &two, &err), RO_OK);
  CU_ASSERT_EQUAL(two.objective.nterm, 2);
  CU_ASSERT_STRING_EQUAL(two.objective.term[1].output, "twin.a_b");
  CU_ASSERT_EQUAL(two.objective.term[1].weight, 0.5);
  coarse(&one, RO_SCHEME_RADAU3), coarse(&two, RO_SCHEME_RADAU3);
  TK_ASSERT_OR(ro_design_solve(&one, NULL, NULL, NULL, &r1, &err) == RO_OK, done);
  TK_ASSERT_OR(ro_design_solve(&two, NULL, NULL, NULL, &r2, &err) == RO_OK, done);
  printf("\n    single J %.10g (%d it), 0.5/0.5 %.10g (%d it), max |dA| %.1e; simulated %.10g "
         "vs %.10g ", r1.objective, r1.info.iterations, r2.objective, r2.info.iterations,
         max_dA(&r1, &r2), r2.objective_sim, r1.objective_sim);
  CU_ASSERT(r1.converged && r2.converged);
  CU_ASSERT(max_dA(&r1, &r2) <= 1e-6);
  CU_ASSERT(fabs(r1.objective - r2.objective) <= 1e-8 * r1.objective);
  CU_ASSERT(fabs(r1.objective_sim - r2.objective_sim) <= 1e-6 * r1.objective_sim);
  for (int i = 0; i < 2 && r2.nscen == 2; i++)
    CU_ASSERT(fabs(r2.scen[i].qf1_sim - r1.sim_opt.qf1) <= 1e-6 * r1.sim_opt.qf1);
done:
  ro_design_result_clear(&r1);
  ro_design_result_clear(&r2);
}

/* Data file base without its [objective] kind and output, its parameters path made
 * absolute, with text appended, into a temporary file path[32]; 0 on success. */
static int write_text(const char *base, const char *objective, char *path)
{
  snprintf(path, 32, "/tmp/ro_obj_terms_XXXXXX");
  int fd = mkstemp(path);
  if (fd < 0) return -1;
  FILE *in = fopen(tk_path(base), "r"), *out = fdopen(fd, "w");
  char line[512], abs[PATH_MAX];
  while (in && out && fgets(line, sizeof line, in))
    if (strncmp(line, "parameters", 10) == 0)
      fprintf(out, "parameters = %s\n", realpath(tk_path("problems/vehicles/wagon2.ini"), abs) ? abs : "?");
    else if (strncmp(line, "kind", 4) && strncmp(line, "output", 6)) fputs(line, out);
  if (out) fputs(objective, out), fclose(out);
  if (in) fclose(in);
  return in && out ? 0 : -1;
}

/* write_text loaded into *p; returns the status, the message in err. */
static ro_status load_text(const char *base, const char *objective, ro_problem *p, ro_error *err)
{
  char path[32];
  if (write_text(base, objective, path)) return RO_ERR_IO;
  ro_status st = ro_problem_load(path, p, err);
  unlink(path);
  return st;
}

/* `railopt solve --json` of the two objective scenarios of weight 0.5 (trapezoidal, h 4 m,
 * mesh_tol 0): "qf1" is the combined objective (= "objective"), "qf1_simulated" the
 * weighted sum of the scenarios' own CVODES QF1, both scenarios listed with role
 * objective and weight 0.5. */
static void test_json(void)
{
  char path[32], out[64], *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL_FATAL(write_text("tests/data/scenarios-half.ini", "[objective]\nkind = mean_abs\n"
                                   "output = a_b\n[collocation]\nscheme = trapezoidal\n"
                                   "mesh_tol = 0\nh_max = 4\nh_min = 4\n", path), 0);
  snprintf(out, sizeof out, "%s_out", path);
  const char *args[] = {"solve", path, "--json", "--quiet", "-o", out, NULL};
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 0);
  cJSON *j = so ? cJSON_Parse(so) : NULL, *a = j ? cJSON_GetObjectItem(j, "scenarios") : NULL;
  TK_ASSERT_OR(a && cJSON_GetArraySize(a) == 2, done);
  const cJSON *c = cJSON_GetArrayItem(a, 0), *t = cJSON_GetArrayItem(a, 1);
  double q = cJSON_GetObjectItem(j, "qf1")->valuedouble;
  double qs = cJSON_GetObjectItem(j, "qf1_simulated")->valuedouble;
  double cs = cJSON_GetObjectItem(c, "qf1_simulated")->valuedouble;
  double ts = cJSON_GetObjectItem(t, "qf1_simulated")->valuedouble;
  printf("\n    qf1 %.10g, qf1_simulated %.10g = 0.5 x %.10g + 0.5 x %.10g ", q, qs, cs, ts);
  CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(t, "role")->valuestring, "objective");
  CU_ASSERT_EQUAL(cJSON_GetObjectItem(t, "weight")->valuedouble, 0.5);
  CU_ASSERT_EQUAL(q, cJSON_GetObjectItem(j, "objective")->valuedouble);
  CU_ASSERT(fabs(qs - (0.5 * cs + 0.5 * ts)) <= 1e-14 * qs);
  CU_ASSERT(fabs(qs - q) <= 0.05 * qs); /* a 4 m trapezoidal mesh */
done:
  cJSON_Delete(j);
  free(so), free(se);
  unlink(path);
  pk_rmtree(out);
}

/* tests/data/scenarios-worst.ini into a temporary file path[32], its parameters path
 * made absolute; scenario `single` (0 slow, 1 fast; -1 none) given role = constraint and
 * the combine line dropped (the other's single optimum); 0 on success. */
static int speeds_text(int single, const char *extra, char *path)
{
  snprintf(path, 32, "/tmp/ro_obj_terms_XXXXXX");
  int fd = mkstemp(path), role = 0;
  if (fd < 0) return -1;
  FILE *in = fopen(tk_path("tests/data/scenarios-worst.ini"), "r"), *out = fdopen(fd, "w");
  char line[512], abs[PATH_MAX];
  while (in && out && fgets(line, sizeof line, in))
    if (strncmp(line, "parameters", 10) == 0)
      fprintf(out, "parameters = %s\n", realpath(tk_path("problems/vehicles/wagon2.ini"), abs) ? abs : "?");
    else if (strncmp(line, "role", 4) == 0)
      fprintf(out, "role = %s\n", role++ == single ? "constraint" : "objective");
    else if (single < 0 || strncmp(line, "combine", 7)) fputs(line, out);
  if (out) fputs(extra, out), fclose(out);
  if (in) fclose(in);
  return in && out ? 0 : -1;
}

/* Solve variant `single` of scenarios-worst (speeds_text) on the coarse trapezoidal
 * mesh into r. */
static ro_status speeds_solve(int single, ro_design_result *r, ro_error *err)
{
  char path[32];
  ro_problem p;
  memset(r, 0, sizeof *r);
  if (speeds_text(single, "", path)) return RO_ERR_IO;
  ro_status st = ro_problem_load(path, &p, err);
  unlink(path);
  if (st != RO_OK) return st;
  coarse(&p, RO_SCHEME_TRAPEZOIDAL);
  return ro_design_solve(&p, NULL, NULL, NULL, r, err);
}

/* The worst case of two speeds (issue 12's test; docs/collocation.md section 5.7),
 * max(1.36 QF1(slow), QF1(fast)) at 20 and 24.26 m/s (the weight makes them cross): the
 * single optima of slow and fast; at the worst-case optimum each scenario's QF1 lies
 * between its value at its own single optimum and at the other's, checked on the
 * collocation QF1 (the NLP's, to 1e-6); the CVODES QF1 are printed only: on this 4 m
 * trapezoidal mesh the collocation QF1 is 1-2 % off CVODES', more than the differences
 * between the curves (slow's CVODES QF1 at the worst case came out 3.8e-3 below its
 * CVODES value at its own collocation optimum); both terms are active (equal to 1e-3),
 * the objective is the larger, and it is below both single optima's worse weighted
 * QF1. */
static void test_worst_speeds(void)
{
  ro_design_result own[2], w; /* own[i]: scenario i's single optimum */
  ro_error err;
  TK_ASSERT_OR(speeds_solve(1, &own[0], &err) == RO_OK, done0);
  TK_ASSERT_OR(speeds_solve(0, &own[1], &err) == RO_OK, done1);
  TK_ASSERT_OR(speeds_solve(-1, &w, &err) == RO_OK, done);
  TK_ASSERT_OR(w.nscen == 2 && own[0].nscen == 2 && own[1].nscen == 2, done);
  CU_ASSERT(own[0].converged && own[1].converged && w.converged);
  for (int i = 0; i < 2; i++) {
    double a = own[i].scen[i].qf1_sim, b = own[1 - i].scen[i].qf1_sim, x = w.scen[i].qf1_sim;
    printf("\n    %s: QF1 %.10g at its optimum, %.10g at the other's, %.10g at the worst "
           "case's (collocation %.10g, %.10g, %.10g) ", i ? "fast" : "slow", a, b, x,
           own[i].scen[i].qf1, own[1 - i].scen[i].qf1, w.scen[i].qf1);
    double ac = own[i].scen[i].qf1, bc = own[1 - i].scen[i].qf1, xc = w.scen[i].qf1;
    CU_ASSERT(fmin(ac, bc) * (1 - 1e-6) <= xc && xc <= fmax(ac, bc) * (1 + 1e-6));
  }
  double ws = 1.36, worse = fmax(ws * w.scen[0].qf1, w.scen[1].qf1);
  printf("\n    worst case %.10g (%d it), max of the two %.10g; single optima's worse QF1 "
         "%.10g, %.10g ", w.objective, w.info.iterations, worse,
         fmax(ws * own[0].scen[0].qf1, own[0].scen[1].qf1), fmax(ws * own[1].scen[0].qf1, own[1].scen[1].qf1));
  CU_ASSERT(fabs(w.objective - worse) <= 1e-3 * worse);
  CU_ASSERT(w.objective <= fmax(ws * own[0].scen[0].qf1, own[0].scen[1].qf1) * (1 + 1e-3));
  CU_ASSERT(w.objective <= fmax(ws * own[1].scen[0].qf1, own[1].scen[1].qf1) * (1 + 1e-3));
  CU_ASSERT(fabs(ws * w.scen[0].qf1 - w.scen[1].qf1) <= 1e-3 * worse); /* both active */
done:
  ro_design_result_clear(&w);
done1:
  ro_design_result_clear(&own[1]);
done0:
  ro_design_result_clear(&own[0]);
}

/* `railopt solve` of scenarios-worst (trapezoidal, h 4 m, mesh_tol 0): the text report
 * marks one scenario active, the one of largest w_i QF1_i; --json "qf1" is the worst
 * case's objective = max_i w_i qf1_i (1e-3: both active) and "qf1_simulated" max_i w_i
 * qf1_simulated_i. */
static void test_worst_report(void)
{
  char path[32], out[64], *so = NULL, *se = NULL, *to = NULL, *te = NULL;
  CU_ASSERT_EQUAL_FATAL(speeds_text(-1, "[collocation]\nscheme = trapezoidal\nmesh_tol = 0\n"
                                    "h_max = 4\nh_min = 4\n", path), 0);
  snprintf(out, sizeof out, "%s_out", path);
  const char *args[] = {"solve", path, "--json", "--quiet", "-o", out, NULL};
  const char *text[] = {"solve", path, "--quiet", "-o", out, NULL};
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 0);
  CU_ASSERT_EQUAL(pk_run(text, &to, &te), 0);
  cJSON *j = so ? cJSON_Parse(so) : NULL, *a = j ? cJSON_GetObjectItem(j, "scenarios") : NULL;
  TK_ASSERT_OR(a && cJSON_GetArraySize(a) == 2 && to, done);
  double q = cJSON_GetObjectItem(j, "qf1")->valuedouble, w[2] = {1.36, 1.0}, m = 0.0, ms = 0.0;
  for (int i = 0; i < 2; i++) {
    const cJSON *c = cJSON_GetArrayItem(a, i);
    m = fmax(m, w[i] * cJSON_GetObjectItem(c, "qf1")->valuedouble);
    ms = fmax(ms, w[i] * cJSON_GetObjectItem(c, "qf1_simulated")->valuedouble);
  }
  const char *act = strstr(to, "active (worst case)");
  printf("\n    qf1 %.10g, max_i w_i qf1_i %.10g; qf1_simulated %.10g = %.10g; %.19s ", q, m,
         cJSON_GetObjectItem(j, "qf1_simulated")->valuedouble, ms, act ? act : "no active");
  CU_ASSERT(act && !strstr(act + 1, "active (worst case)")); /* exactly one */
  CU_ASSERT(strstr(to, "objective   worst case of 2 terms 1.36*mean_abs(slow.a_b) + 1*mean_abs(fast.a_b)") != NULL);
  CU_ASSERT(fabs(q - m) <= 1e-3 * m);
  CU_ASSERT_EQUAL(cJSON_GetObjectItem(j, "qf1_simulated")->valuedouble, ms);
done:
  cJSON_Delete(j);
  free(so), free(se), free(to), free(te);
  unlink(path);
  pk_rmtree(out);
}

/* Two identical objective scenarios of weight 0.5 under combine = worst
 * (scenarios-half.ini): max(0.5 J, 0.5 J), so the single optimum's curve (1e-6) and half
 * its objective (1e-6 relative). */
static void test_worst_identical(void)
{
  ro_problem one, two;
  ro_error err;
  ro_design_result r1, r2;
  memset(&r1, 0, sizeof r1), memset(&r2, 0, sizeof r2);
  CU_ASSERT_EQUAL_FATAL(ro_problem_load(tk_path("tests/data/case02-short.ini"), &one, &err), RO_OK);
  CU_ASSERT_EQUAL_FATAL(load_text("tests/data/scenarios-half.ini", "[objective]\nkind = mean_abs\n"
                                  "output = a_b\ncombine = worst\n", &two, &err), RO_OK);
  CU_ASSERT(two.objective.worst == 1 && two.objective.nterm == 2);
  coarse(&one, RO_SCHEME_TRAPEZOIDAL), coarse(&two, RO_SCHEME_TRAPEZOIDAL);
  TK_ASSERT_OR(ro_design_solve(&one, NULL, NULL, NULL, &r1, &err) == RO_OK, done);
  TK_ASSERT_OR(ro_design_solve(&two, NULL, NULL, NULL, &r2, &err) == RO_OK, done);
  printf("\n    single J %.10g (%d it), worst of two halves %.10g (%d it), max |dA| %.1e ",
         r1.objective, r1.info.iterations, r2.objective, r2.info.iterations, max_dA(&r1, &r2));
  CU_ASSERT(r1.converged && r2.converged);
  CU_ASSERT(max_dA(&r1, &r2) <= 1e-6);
  CU_ASSERT(fabs(r2.objective - 0.5 * r1.objective) <= 1e-6 * r1.objective);
done:
  ro_design_result_clear(&r1);
  ro_design_result_clear(&r2);
}

/* The reader: a weighted sum of objective scenarios takes any kind (max_abs here, each
 * term of the section's kind); one objective scenario of weight 1 keeps the plain
 * objective; [objective] terms of one vehicle, and their errors; shooting refuses a
 * weighted sum. */
static void test_reader(void)
{
  ro_error err;
  ro_problem q;
  const char *half = "tests/data/scenarios-half.ini", *one = "tests/data/case02-short.ini";
  CU_ASSERT_EQUAL_FATAL(load_text(half, "[objective]\nkind = max_abs\n", &q, &err), RO_OK);
  CU_ASSERT(q.objective.nterm == 2 && q.objective.term[0].kind == RO_OBJ_MAX_ABS &&
            q.objective.term[1].kind == RO_OBJ_MAX_ABS); /* any kind across scenarios */
  ro_problem p; /* one objective scenario of weight 1: the plain objective, as before */
  CU_ASSERT_EQUAL(ro_problem_load(tk_path("tests/data/scenarios-twin.ini"), &p, &err), RO_OK);
  CU_ASSERT_EQUAL(p.objective.nterm, 0);
  CU_ASSERT_EQUAL_FATAL(load_text(one, "terms = 2*a_b + 0.5 * a_t+a_b\n", &q, &err), RO_OK);
  CU_ASSERT_EQUAL(q.objective.nterm, 3);
  CU_ASSERT_EQUAL(ro_shoot_check(&q, &err), RO_ERR_UNSUPPORTED); /* shooting refuses a sum */
  CU_ASSERT(strstr(err.msg, ":33: [objective] terms: a weighted sum of 3 objective terms") != NULL);
  CU_ASSERT_STRING_EQUAL(q.objective.output, "a_b");
  CU_ASSERT_STRING_EQUAL(q.objective.term[1].output, "a_t");
  CU_ASSERT(q.objective.term[0].weight == 2.0 && q.objective.term[1].weight == 0.5 &&
            q.objective.term[2].weight == 1.0);
  CU_ASSERT_EQUAL_FATAL(load_text(one, "kind = integral\nterms = mean_abs(a_b) + 0.1*mean_square"
                                  "( a_b ) + 0.01 * max_abs(a_t) + 3*a_t\n", &q, &err), RO_OK);
  CU_ASSERT_EQUAL(q.objective.nterm, 4); /* kinds of their own; W*NAME: the section's */
  const ro_objective_kind want[4] = {RO_OBJ_MEAN_ABS, RO_OBJ_MEAN_SQUARE, RO_OBJ_MAX_ABS, RO_OBJ_INTEGRAL};
  const double ww[4] = {1.0, 0.1, 0.01, 3.0};
  for (int t = 0; t < 4; t++)
    CU_ASSERT(q.objective.term[t].kind == want[t] && q.objective.term[t].weight == ww[t]);
  CU_ASSERT_STRING_EQUAL(q.objective.term[1].output, "a_b");
  CU_ASSERT_STRING_EQUAL(q.objective.term[2].output, "a_t");
  const char *bad[5][2] = {{"terms = 2*a_b + -1*a_t\n", ":33: terms: '-1*a_t' is not a term"},
                           {"terms = 2*a_b +\n", ":33: terms: '' is not a term"},
                           {"terms = mean_abs(a_b\n", ":33: terms: 'mean_abs(a_b' is not a term"},
                           {"terms = median(a_b)\n", ":33: terms: 'median(a_b)' is not a term"},
                           {"terms = max_abs(a_b)x\n", ":33: terms: 'max_abs(a_b)x' is not a term"}};
  for (int i = 0; i < 5; i++) {
    CU_ASSERT_EQUAL(load_text(one, bad[i][0], &q, &err), RO_ERR_INPUT);
    printf("\n    %s", err.msg);
    CU_ASSERT(strstr(err.msg, bad[i][1]) != NULL);
  }
}

/* The reader's P_CT (read_pct.c; docs/problem-file.md "[objective]"): `pct = seated`
 * as the worst case of the three max_abs terms, `[constraints] pct_standing` as three
 * terms of weight 0 after the section's objective, and what it refuses (file:line: key). */
static void test_pct_reader(void)
{
  ro_error err;
  ro_problem q;
  const char *one = "tests/data/case02-short.ini";
  CU_ASSERT_EQUAL_FATAL(load_text(one, "pct = seated\n", &q, &err), RO_OK);
  const ro_objective_spec *o = &q.objective;
  CU_ASSERT(o->pct == 2 && o->worst && o->nterm == 3 && o->pct_term == 0 && !o->pct_bound);
  CU_ASSERT(o->term[2].kind == RO_OBJ_MAX_ABS && strcmp(o->term[2].output, "roll_f") == 0);
  CU_ASSERT_EQUAL_FATAL(load_text(one, "[constraints]\npct_standing = -inf, 0.4\n", &q, &err), RO_OK);
  CU_ASSERT(o->pct_bound == 1 && o->pct_hi == 0.4 && !o->worst && o->nterm == 4 && o->pct_term == 1);
  CU_ASSERT(o->term[0].kind == RO_OBJ_MEAN_ABS && o->term[0].weight == 1.0 && o->term[1].weight == 0.0);
  const char *bad[4][2] = {{"pct = sitting\n", ":33: pct:"},
                           {"pct = standing\nterms = a_b + a_t\n", ":33: pct: not with"},
                           {"[constraints]\npct_seated = 0, 0.4\n", ":34: pct_seated: '0, 0.4' is not a P_CT bound"},
                           {"pct = standing\n[constraints]\npct_seated = -inf, 0.4\n", ":35: pct_seated: a second P_CT"}};
  for (int i = 0; i < 4; i++) {
    CU_ASSERT_EQUAL(load_text(one, bad[i][0], &q, &err), RO_ERR_INPUT);
    printf("\n    %s", err.msg);
    CU_ASSERT(strstr(err.msg, bad[i][1]) != NULL);
  }
}

int main(int argc, char **argv)
{
  CU_TestInfo tests[] = {
      {"two terms: 2 x the plain objective, derivatives checked", test_terms_derivatives},
      {"one term of weight 2: the same curve, twice the objective", test_weight_two},
      {"mixed kinds: values and derivatives", test_mixed_derivatives},
      {"composite rows and windows: values and derivatives", test_comp_derivatives},
      {"mixed kinds on case02-short: twice the sum, CVODES agreement", test_mixed_case},
      {"two objective scenarios of weight 0.5: the single optimum", test_scenarios_half},
      {"reader: weighted sums it refuses", test_reader},
      {"reader: P_CT as the objective and as a bound", test_pct_reader},
      {"--json of two objective scenarios: the combined qf1", test_json},
      {"worst case of two speeds: between the single optima", test_worst_speeds},
      {"worst case of two identical scenarios: the single optimum", test_worst_identical},
      {"worst case: text report and --json", test_worst_report},
      CU_TEST_INFO_NULL};
  CU_SuiteInfo fast_suites[] = {{"obj_terms", NULL, NULL, NULL, NULL, tests}, CU_SUITE_INFO_NULL};
  return tk_main(argc, argv, fast_suites, NULL);
}
