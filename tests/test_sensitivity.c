/* Post-optimal sensitivity (docs/sensitivity.md): the derivatives of QF1 and of the
 * coefficients from the KKT system against central differences of full re-solves, on
 * the short case 2 (tests/data/case02-short.ini, degree 7) with a 10 m straight and a
 * coarse mesh (issue 12 point 5: <= 1e-4 relative, l0 fixed and moving); dL/dp against
 * the NLP objective along the tangent; unknown parameter names.  Reference: the
 * re-solves, each converged to tol 1e-9 on the base mesh mapped onto the moved route
 * (mesh_tol 0). */
#include "testkit.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "railopt/pipeline.h"
#include "railopt/railopt.h"

static ro_problem base;

/* The short case 2 (degree 7, 30 m arc) on a 10 m straight and a 5 m uniform mesh. */
static int load_small(void)
{
  ro_error err;
  if (ro_problem_load(tk_path("tests/data/case02-short.ini"), &base, &err) != RO_OK) {
    printf("%s\n", err.msg);
    return -1;
  }
  base.route.Ls = 10.0, base.route.La = 30.0;
  base.mesh.h_max = base.mesh.h_min = 5.0;
  base.mesh.tol = 0.0;
  base.solver.progress = 0;
  return 0;
}

/* The breakpoints of q's design OCP with s0 = 0 and the route's end, as a warm start
 * has them (the junctions Ls, Ls + l0 seen from each body of the vehicle). */
static ro_int breakpoints(const ro_problem *q, double *bp)
{
  ro_model *m;
  ro_error err;
  if (ro_problem_model(q, &m, &err) != RO_OK) return -1;
  double s1 = ro_route_length(&q->route);
  ro_int n = ro_route_breakpoints(&q->route, m->offsets, m->npos, 0.0, s1, bp + 1,
                                  RO_OCP_MAX_BREAKS);
  ro_model_free(m);
  bp[0] = 0.0, bp[n + 1] = s1;
  return n + 2;
}

/* s between the breakpoints a[] mapped affinely onto the same interval of b[]. */
static double map_affine(const double *a, const double *b, ro_int nb, double s)
{
  ro_int k = 0;
  while (k + 2 < nb && s > a[k + 1]) k++;
  if (s == a[k + 1]) return b[k + 1]; /* breakpoints exactly */
  return b[k] + (s - a[k]) * (b[k + 1] - b[k]) / (a[k + 1] - a[k]);
}

/* The base solution w as a warm start for q: its mesh mapped affinely between the
 * breakpoints of q's route (what the sensitivity's rebuilt NLPs do), so that the library
 * sees the same route and re-solves the same NLP at the new parameter (the same mesh,
 * mapped, the same output scales and the final Huber band; docs/sensitivity.md 6). */
static ro_warm_start *on_route(const ro_problem *q, const ro_warm_start *w, ro_warm_start *c)
{
  *c = *w;
  static double nodes[4096];
  if (w->nnodes > 4096 || breakpoints(q, c->breaks) != w->nbreak) return NULL;
  for (ro_int k = 0; k < w->nnodes; k++) nodes[k] = map_affine(w->breaks, c->breaks, w->nbreak, w->nodes[k]);
  c->nodes = nodes;
  return c;
}

/* A re-solve of q warm-started from w: its QF1 and coefficients. */
static int resolve(const ro_problem *q, const ro_warm_start *w0, double *qf1, double *A)
{
  ro_warm_start wc, *w = on_route(q, w0, &wc);
  if (!w) return 0;
  ro_design_options o = {.warm = w, .warm_mesh = 1};
  ro_design_result r;
  ro_error err;
  ro_status st = ro_design_solve(q, &o, NULL, NULL, &r, &err);
  int ok = st == RO_OK && r.info.status == RO_SOLVE_CONVERGED;
  *qf1 = r.objective;
  memcpy(A, r.A, sizeof r.A);
  ro_design_result_clear(&r);
  return ok;
}

/* b with the speed changed by d (which 0), the length following the rule if b's does;
 * the radius (1), with k(l0) = 1/R; or the numeric length (2).  Set here directly, not
 * through ro_problem_param_set. */
static ro_problem moved(const ro_problem *b, int which, double d)
{
  ro_problem q = *b;
  if (which == 0) {
    q.v += d;
    if (q.length_from_rule) q.route.l0 = ro_problem_length_rule(&q);
  } else if (which == 2) {
    q.route.l0 += d;
  } else {
    q.route.R += d;
    q.bc[0].value = 1.0 / q.route.R;
  }
  return q;
}

/* |a - b| <= tol scale. */
static int close_to(double a, double b, double scale, double tol)
{
  return fabs(a - b) <= tol * scale;
}

/* Parameter s against re-solves at p +- 1e-4 p (at 1e-3 p dQF1/dR has a truncation
 * error of 2.4e-4; 1e-4 p is above the re-solves' noise): QF1 to 1e-4 relative, dL/dp
 * to the NLP objective's derivative (1e-6), and each dA_i to 1e-4 of the
 * largest |dA_i|. */
static void check_param(const ro_problem *b, const ro_sens_param *s, int which,
                        const ro_warm_start *w, ro_int ncoef)
{
  double d = 1e-4 * s->value, qp, qm, Ap[RO_MAX_COEF], Am[RO_MAX_COEF], Amax = 0.0;
  ro_problem qplus = moved(b, which, d), qminus = moved(b, which, -d);
  CU_ASSERT_FATAL(resolve(&qplus, w, &qp, Ap) && resolve(&qminus, w, &qm, Am));
  double fd = (qp - qm) / (2 * d);
  printf("\n  %s: dQF1/dp %.9e, re-solves %.9e (rel %.1e); dL/dp %.9e, NLP objective %.9e\n",
         s->name, s->qf1, fd, fabs(s->qf1 - fd) / fabs(fd), s->dl, s->objective_nlp);
  CU_ASSERT_TRUE(close_to(s->qf1, fd, fabs(fd), 1e-4));
  CU_ASSERT_TRUE(close_to(s->dl, s->objective_nlp, fabs(s->dl), 1e-6));
  for (ro_int i = 0; i < ncoef; i++) Amax = fmax(Amax, fabs(Ap[i] - Am[i]) / (2 * d));
  for (ro_int i = 0; i < ncoef; i++) {
    double fa = (Ap[i] - Am[i]) / (2 * d);
    printf("    dA%d %+.9e, re-solves %+.9e (%.1e of the largest)\n", (int)i + 3, s->coef[i], fa,
           fabs(s->coef[i] - fa) / Amax);
    CU_ASSERT_TRUE(close_to(s->coef[i], fa, Amax, 1e-4));
  }
}

/* Largest value of output name along a collocation solution. */
static double max_of(const ro_colloc_traj *t, const char *name)
{
  double m = -HUGE_VAL;
  for (ro_int k = 0; k < t->ny; k++)
    for (ro_int i = 0; strcmp(t->y_names[k], name) == 0 && i < t->n; i++) m = fmax(m, t->y[i * t->ny + k]);
  return m;
}

/* The peak of dh on base's optimum (test_rule's solve; 0: not yet known). */
static double base_dh_peak;

/* Solve b with the sensitivities of names[n] into r. */
static int solve_sens(const ro_problem *b, const char **names, int n, ro_design_result *r)
{
  ro_design_options o = {.nsens = n, .sens_names = names};
  ro_error err;
  if (ro_design_solve(b, &o, NULL, NULL, r, &err) != RO_OK) return printf("%s\n", err.msg), 0;
  const ro_nlp_sens_info *K = &r->sens.kkt;
  printf("\n  KKT order %d, %d entries, rcond %.1e, residual %.1e; step %.2f s wall\n",
         (int)K->dim, (int)K->nnz, K->rcond, K->resid, r->sens.wall_s);
  return r->converged && r->sens.computed && r->sens.np == n && K->resid < 1e-8;
}

/* length = rule: route.radius, and vehicle.speed with l0 following it (the speed's
 * coefficients were 3.3e-3 off against re-solves on another mesh map and output
 * scales, docs/sensitivity.md 7). */
static void test_rule(void)
{
  const char *names[] = {"vehicle.speed", "route.radius"};
  ro_design_result r;
  CU_ASSERT_FATAL(solve_sens(&base, names, 2, &r));
  CU_ASSERT_TRUE(r.sens.p[0].l0 > 0 && r.sens.p[1].l0 == 0.0); /* the rule follows v only */
  check_param(&base, &r.sens.p[0], 0, r.warm, r.ncoef);
  check_param(&base, &r.sens.p[1], 1, r.warm, r.ncoef);
  CU_ASSERT_EQUAL(r.sens.nshadow, 0); /* no bounds: no shadow price */
  base_dh_peak = max_of(&r.traj, "dh");
  ro_design_result_clear(&r);
}

/* A numeric length: vehicle.speed with the length fixed; route.length (l0 moves). */
static void test_numeric_length(void)
{
  ro_problem b = base;
  b.length_from_rule = 0;
  const char *names[] = {"vehicle.speed", "route.length"};
  ro_design_result r;
  CU_ASSERT_FATAL(solve_sens(&b, names, 2, &r));
  CU_ASSERT_EQUAL(r.sens.p[0].l0, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(r.sens.p[1].l0, 1.0, 1e-9); /* rounding of (l0 + h) - (l0 - h) */
  check_param(&b, &r.sens.p[0], 0, r.warm, r.ncoef);
  check_param(&b, &r.sens.p[1], 2, r.warm, r.ncoef);
  ro_design_result_clear(&r);
}

/* A bound on the ramp dh/ds halfway between its mean H / l0 and the free optimum's
 * peak, active: one shadow price, of its upper side, negative, equal to the central
 * difference of re-solves at hi +- 1e-4 hi to 1e-4 (the price is the NLP objective's,
 * with its Huber band, the re-solves report the exact |y|; measured 2.1e-7; at 1e-3 hi
 * the differences were 3.4e-3 off: the step is too long for the 4 active points). */
static void test_shadow_price(void)
{
  ro_problem b = base;
  ro_design_result r;
  ro_error err;
  if (base_dh_peak == 0.0) { /* test_rule has not run */
    CU_ASSERT_FATAL(ro_design_solve(&b, NULL, NULL, NULL, &r, &err) == RO_OK && r.converged);
    CU_ASSERT_EQUAL(r.sens.nshadow, 0);
    base_dh_peak = max_of(&r.traj, "dh");
    ro_design_result_clear(&r);
  }
  double peak = base_dh_peak;
  b.nbounds = 1;
  snprintf(b.bounds[0].name, sizeof b.bounds[0].name, "dh");
  b.bounds[0].lo = -HUGE_VAL, b.bounds[0].hi = 0.5 * (b.route.H / b.route.l0 + peak);
  b.bounds[0].line = 40;
  /* Without the feasibility phase (not this test's subject): on this problem its elastic
   * NLP took 62-70 iterations in some builds and hit its 300-iteration cap in another,
   * after an earlier solve in the same process (MUMPS's rounding moves with the heap,
   * docs/collocation.md 9 and 15): 32 s CPU against 5 s. */
  b.feasibility = 0;
  CU_ASSERT_FATAL(ro_design_solve(&b, NULL, NULL, NULL, &r, &err) == RO_OK && r.converged);
  CU_ASSERT_EQUAL_FATAL(r.sens.nshadow, 1);
  const ro_shadow_price *P = &r.sens.shadow[0];
  CU_ASSERT(P->upper && P->line == 40 && P->nactive > 0 && P->price < 0);
  double d = 1e-4 * b.bounds[0].hi, qp, qm, A[RO_MAX_COEF];
  ro_problem q = b;
  q.bounds[0].hi = b.bounds[0].hi + d;
  CU_ASSERT_FATAL(resolve(&q, r.warm, &qp, A));
  q.bounds[0].hi = b.bounds[0].hi - d;
  CU_ASSERT_FATAL(resolve(&q, r.warm, &qm, A));
  double fd = (qp - qm) / (2 * d);
  printf("\n  shadow price of dh <= %g: %.9e (%d points), re-solves %.9e (rel %.1e)\n",
         P->bound, P->price, (int)P->nactive, fd, fabs(P->price - fd) / fabs(fd));
  CU_ASSERT(close_to(P->price, fd, fabs(fd), 1e-4));
  ro_design_result_clear(&r);
}

/* Unknown names: RO_ERR_INPUT naming the allowed ones; route.length only with a
 * numeric length (the rule here: route.f_adm instead). */
static void test_names(void)
{
  ro_error err;
  double v;
  CU_ASSERT_EQUAL(ro_problem_param_get(&base, "route.bogus", &v, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "route.bogus: unknown parameter"));
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "allowed: vehicle.speed, route.radius"));
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "wagon2.m_b"));
  CU_ASSERT_EQUAL(ro_problem_param_get(&base, "route.length", &v, &err), RO_ERR_INPUT);
  CU_ASSERT_EQUAL(ro_problem_param_get(&base, "route.f_adm", &v, &err), RO_OK);
  CU_ASSERT_EQUAL(ro_problem_param_get(&base, "wagon2.m_b", &v, &err), RO_OK);
  CU_ASSERT_DOUBLE_EQUAL(v, 16000.0, 1e-9); /* problems/vehicles/wagon2.ini */
  ro_problem q = base;
  CU_ASSERT_EQUAL(ro_problem_param_set(&q, "vehicle.speed", 30.0, &err), RO_OK);
  CU_ASSERT_DOUBLE_EQUAL(q.route.l0, base.route.l0 * 30.0 / base.v, 1e-9);
}

int main(int argc, char **argv)
{
  (void)argc, (void)argv;
  if (load_small() != 0) return 1;
  CU_TestInfo tests[] = {{"unknown and conditional parameter names", test_names},
                         {"length = rule: radius and speed (l0 follows) against re-solves", test_rule},
                         {"numeric length: speed and route.length against re-solves", test_numeric_length},
                         {"shadow price of an active ramp bound against re-solves", test_shadow_price},
                         CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"sensitivity", NULL, NULL, NULL, NULL, tests}, CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
