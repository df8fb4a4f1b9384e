/* One run of the simulation with forward sensitivities: the route segment by segment,
 * the objective's sign-constant pieces and their sensitivities (sim_sens.h;
 * docs/shooting.md section 2).  Nothing is allocated here. */
#include "sim_sens_impl.h"

#include <cvodes/cvodes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static int fail(ro_sim_sens *S, double s, const char *fmt, const char *what)
{
  return ro_sim_fail_(&S->out, s, fmt, what);
}

/* Close the piece of the objective that ends at the last returned point: for |y| its
 * signed integral P adds |P| to the value and sign(P) dP/dp to the gradient (the end
 * points move with p, but y = 0 there; docs/shooting.md section 2); for y^2 the piece
 * is added as it is. */
static void close_piece(ro_sim_sens *S)
{
  double t;
  CVodeGetQuad(S->cv, &t, S->q);
  double q = NV_Ith_S(S->q, 0), P = q - S->qstart;
  double sg = S->spec.square ? 1.0 : (double)((P > 0) - (P < 0));
  S->acc += sg * P;
  S->qstart = q;
  if (!S->want_grad) return;
  CVodeGetQuadSens(S->cv, &t, S->qS);
  for (ro_int i = 0; i < S->np; i++) {
    double qi = NV_Ith_S(S->qS[i], 0);
    S->gacc[i] += sg * (qi - S->gstart[i]);
    S->gstart[i] = qi;
  }
}

static int on_root(ro_sim_sens *S, double s)
{
  const sim_kinds *K = &S->c.kinds;
  CVodeGetRootInfo(S->cv, S->rfound);
  for (ro_int j = K->first[RO_OUT_WHEEL_LOAD]; j < K->first[RO_OUT_WHEEL_LOAD + 1]; j++)
    if (S->rfound[S->root_lift0 + j - K->first[RO_OUT_WHEEL_LOAD]] < 0)
      return fail(S, s, "wheel lift at s = %.4f m: normal load %s fell to 0 N",
                  S->c.m->output_names[K->idx[j]]);
  if (!S->spec.square && S->rfound[0]) {
    close_piece(S);
    S->res->n_zero++;
  }
  return 0;
}

/* Restart CVODES at lo with the current state and sensitivities; the quadratures and
 * their sensitivities restart from 0 (pieces never straddle a segment end). */
static int seg_init(ro_sim_sens *S, double lo, double hi, int first)
{
  int ism = S->spec.method == RO_SENS_SIMULTANEOUS ? CV_SIMULTANEOUS : CV_STAGGERED;
  N_VConst(0.0, S->q);
  S->qstart = 0.0;
  int rc = CVodeReInit(S->cv, lo, S->x);
  rc = rc ? rc : CVodeQuadReInit(S->cv, S->q);
  if (S->want_grad) {
    for (ro_int i = 0; i < S->np; i++) N_VConst(0.0, S->qS[i]), S->gstart[i] = 0.0;
    rc = rc ? rc : CVodeSensReInit(S->cv, ism, S->yS);
    rc = rc ? rc : CVodeQuadSensReInit(S->cv, S->qS);
  } else if (first) {
    rc = rc ? rc : CVodeSensToggleOff(S->cv);
  }
  rc = rc ? rc : CVodeSetStopTime(S->cv, hi);
  S->c.lo = lo, S->c.hi = hi;
  S->cache.valid = 0;
  return rc;
}

static void add_stats(ro_sim_sens *S)
{
  long v;
  if (!CVodeGetNumSteps(S->cv, &v)) S->res->steps += v;
  if (!CVodeGetNumRhsEvals(S->cv, &v)) S->res->nrhs += v;
  if (!CVodeGetNumJacEvals(S->cv, &v)) S->res->njac += v;
  if (S->want_grad && !CVodeGetSensNumRhsEvals(S->cv, &v)) S->res->nrhs_sens += v;
}

static int segment(ro_sim_sens *S, double lo, double hi, int first)
{
  if (seg_init(S, lo, hi, first)) return -1;
  double s = lo;
  sim_root_guard guard;  /* never loop on a root returned again and again at one s */
  ro_sim_guard_init_(&guard);
  while (s < hi) {
    int flag = CVode(S->cv, hi, S->x, &s, CV_NORMAL);
    if (flag < 0) return ro_sim_cv_failed_(&S->out, &S->c, s, flag);
    if (flag != CV_ROOT_RETURN) continue;
    if (ro_sim_guard_stalled_(&guard, &S->out, s) || on_root(S, s)) return 1;
  }
  close_piece(S);
  if (S->want_grad) CVodeGetSens(S->cv, &s, S->yS);
  return 0;
}

/* The whole route; returns -1 if CVODES could not be restarted. */
static int integrate(ro_sim_sens *S)
{
  ro_sim_sens_result *res = S->res;
  double lo = 0.0;
  for (ro_int k = 0; k <= S->nbp; k++) {
    double hi = k < S->nbp ? S->bp[k] : S->s_end;
    res->nsegments++;
    int rc = segment(S, lo, hi, k == 0);
    add_stats(S);  /* counters restart with every CVodeReInit */
    if (rc) return rc < 0 ? -1 : 0;
    if (res->steps > S->set.max_steps) return fail(S, hi, "step limit reached at s = %.4f m%s", ""), 0;
    lo = hi;
  }
  res->ok = 1;
  res->s_fail = S->s_end;
  res->value = S->acc / S->s_end;  /* J = (1/Lc) sum of pieces */
  res->has_grad = S->want_grad;
  for (ro_int i = 0; S->want_grad && i < S->np; i++) res->grad[i] = S->gacc[i] / S->s_end;
  return 0;
}

static void run_init(ro_sim_sens *S, const double *A, int want_grad, ro_sim_sens_result *res)
{
  memset(res, 0, sizeof *res);
  memcpy(S->route.curve.A, A, sizeof(double) * (size_t)S->nA);
  S->res = res;
  S->out = (sim_outcome){&res->ok, &res->s_fail, res->message};
  S->want_grad = want_grad;
  S->acc = 0.0;
  memset(S->gacc, 0, sizeof S->gacc);
  S->c.bad_eval = 0, S->c.nbad = 0, S->c.cv_msg[0] = '\0';
  N_VConst(0.0, S->x);  /* the rest state (model.h; docs/simulation.md section 1) */
  for (ro_int i = 0; i < S->np; i++) N_VConst(0.0, S->yS[i]);  /* x(0) does not depend on p */
}

ro_status ro_sim_sens_run(ro_sim_sens *S, const double *A, int want_grad,
                          ro_sim_sens_result *res, ro_error *err)
{
  double t0 = ro_sim_now_();
  run_init(S, A, want_grad, res);
  int rc = integrate(S);
  res->wall_s = ro_sim_now_() - t0;
  if (rc < 0) {
    res->ok = 0;
    return ro_error_set(err, RO_ERR_SOLVER, "sensitivities: CVODES could not be restarted: %s",
                        S->c.cv_msg[0] ? S->c.cv_msg : "(no message)");
  }
  return RO_OK;
}
