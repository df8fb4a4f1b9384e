/* Simulation of a vehicle model along a route by CVODES: BDF + Newton with the model's
 * Jacobian, restarts at every breakpoint, QF1 by root finding and quadratures
 * (sim.h; docs/simulation.md). */
#include "sim_impl.h"
#include "railopt/alloc.h"

#include <cvodes/cvodes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <time.h>

#define MAX_BP 64   /* breakpoints of one route (junctions x positions) */
#define SIM_MAX_SAME_ROOT 10 /* root returns at one s before the run is stopped */

ro_sim_settings ro_sim_settings_default(void)
{
  ro_sim_settings s;
  s.rtol = RO_SIM_RTOL_DEFAULT;
  s.atol = 0.0;
  s.linsol = RO_LINSOL_DENSE;
  s.ds_out = RO_SIM_DS_OUT_DEFAULT;
  s.max_steps = 1000000;
  s.s_end = 0.0;
  s.max_order = RO_SIM_MAX_ORDER_DEFAULT;
  return s;
}

void ro_traj_clear(ro_traj *t)
{
  if (!t) return;
  ro_free(t->s), ro_free(t->x), ro_free(t->y), ro_free(t->jerk), ro_free(t->geom);
  memset(t, 0, sizeof *t);
}

void ro_sim_result_clear(ro_sim_result *r)
{
  if (!r) return;
  ro_traj_clear(&r->traj);
}

/* State of one run. */
typedef struct sim_run {
  sim_ctx c;
  const ro_sim_settings *set;
  ro_sim_result *res;
  SUNContext sun;
  N_Vector x, q, atol;
  SUNMatrix A;
  SUNLinearSolver LS;
  void *cv;
  int *rfound;
  double s_end, qstart[SQ_N], abs_ab, abs_at, ms;
  ro_int cap;              /* trajectory capacity */
  double next_out;         /* next output point */
} sim_run;

static double now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void cv_error(int code, const char *module, const char *fn, char *msg, void *data)
{
  sim_ctx *c = data;
  (void)module;
  snprintf(c->cv_msg, sizeof c->cv_msg, "%s (flag %d): %s", fn, code, msg);
}

static int fail(sim_run *R, double s, const char *fmt, const char *what)
{
  R->res->ok = 0;
  R->res->s_fail = s;
  snprintf(R->res->message, sizeof R->res->message, fmt, s, what);
  return 1;
}

/* ---- setup ---------------------------------------------------------------------- */

static ro_status check_inputs(const ro_model *m, const ro_route *r, const ro_sim_settings *set,
                              ro_error *err)
{
  ro_status st = ro_route_check(r, err);
  if (st != RO_OK) return st;
  if (!(set->rtol >= 1e-14 && set->rtol <= 1e-2))
    return ro_error_set(err, RO_ERR_INPUT, "simulation: rtol = %g (allowed [1e-14, 1e-2])",
                        set->rtol);
  if (!(set->atol >= 0) || !(set->ds_out >= 0) || set->max_steps < 1 || !(set->s_end >= 0))
    return ro_error_set(err, RO_ERR_INPUT,
                        "simulation: atol, ds_out, s_end must be >= 0 and max_steps >= 1");
  if (set->max_order < 0 || set->max_order > 5)
    return ro_error_set(err, RO_ERR_INPUT, "simulation: max_order = %d (allowed 0..5, "
                        "0: the default %d)", set->max_order, RO_SIM_MAX_ORDER_DEFAULT);
  double amax = 0;
  for (ro_int j = 0; j < m->npos; j++) amax = fmax(amax, m->offsets[j]);
  if (r->Ls < amax)
    return ro_error_set(err, RO_ERR_INPUT,
                        "simulation: straight Ls = %g m is shorter than the vehicle's front "
                        "offset %g m: x = 0 is not an equilibrium at s = 0 (allowed Ls >= %g)",
                        r->Ls, amax, amax);
  return RO_OK;
}

/* True if output r depends on a sample whose s-derivative is not available. */
static int needs_third(const ro_model *m, ro_int r)
{
  for (ro_int j = 0; j < m->npos; j++)
    if (ro_csc_has(m->pat_yg, r, j * RO_GS_N + RO_GS_DDK) ||
        ro_csc_has(m->pat_yg, r, j * RO_GS_N + RO_GS_DDPHI))
      return 1;
  return 0;
}

static void setup_roots(sim_ctx *c)
{
  const ro_model *m = c->m;
  sim_roots *R = &c->roots;
  R->lift0 = 2;
  R->n = 2 + m->nwheel;
  R->dab = needs_third(m, m->out_ab) ? -1 : R->n++;
  R->dout0 = R->n, R->ndout = 0;
  for (ro_int j = 0; j < m->naxle; j++)
    if (!needs_third(m, m->out_u[j])) R->outs[R->ndout++] = m->out_u[j];
  for (ro_int w = 0; w < m->nwheel; w++) {
    if (!needs_third(m, m->out_wheel_load[w])) R->outs[R->ndout++] = m->out_wheel_load[w];
    if (!needs_third(m, m->out_yq[w])) R->outs[R->ndout++] = m->out_yq[w];
  }
  R->n += R->ndout;
}

/* KLU pattern: df/dx plus every diagonal entry (CVODES forms I - gamma J in place). */
static ro_status klu_pattern(sim_ctx *c)
{
  const ro_csc *P = c->m->pat_fx;
  ro_int n = c->m->nx, nz = 0;
  c->csc_p = ro_calloc((size_t)n + 1, sizeof *c->csc_p);
  c->csc_i = ro_calloc((size_t)(P->p[n] + n), sizeof *c->csc_i);
  if (!c->csc_p || !c->csc_i) return RO_ERR_NOMEM;
  for (ro_int col = 0; col < n; col++) {
    int diag = 0;
    c->csc_p[col] = nz;
    for (ro_int k = P->p[col]; k < P->p[col + 1]; k++) {
      if (!diag && P->i[k] > col) c->csc_i[nz++] = col, diag = 1;
      if (P->i[k] == col) diag = 1;
      c->csc_i[nz++] = P->i[k];
    }
    if (!diag) c->csc_i[nz++] = col;
  }
  c->csc_p[n] = nz;
  c->nnz = nz;
  return RO_OK;
}

static ro_status ctx_alloc(sim_ctx *c)
{
  const ro_model *m = c->m;
  c->g = ro_calloc((size_t)m->ng, sizeof(double));
  c->dg = ro_calloc((size_t)m->ng, sizeof(double));
  c->f = ro_calloc((size_t)m->nx, sizeof(double));
  c->y = ro_calloc((size_t)m->ny, sizeof(double));
  c->fx = ro_calloc((size_t)m->nx * m->nx, sizeof(double));
  c->yx = ro_calloc((size_t)m->ny * m->nx, sizeof(double));
  c->yg = ro_calloc((size_t)m->ny * m->ng, sizeof(double));
  if (!c->g || !c->dg || !c->f || !c->y || !c->fx || !c->yx || !c->yg) return RO_ERR_NOMEM;
  setup_roots(c);
  return klu_pattern(c);
}

static void ctx_free(sim_ctx *c)
{
  ro_free(c->g), ro_free(c->dg), ro_free(c->f), ro_free(c->y), ro_free(c->fx);
  ro_free(c->yx), ro_free(c->yg), ro_free(c->csc_p), ro_free(c->csc_i);
}

static ro_status traj_alloc(sim_run *R, ro_int nbp)
{
  ro_traj *t = &R->res->traj;
  const ro_model *m = R->c.m;
  if (R->set->ds_out <= 0) return RO_OK;
  R->cap = (ro_int)floor(R->s_end / R->set->ds_out) + 2 * nbp + 4;
  t->nx = m->nx, t->ny = m->ny;
  t->s = ro_calloc((size_t)R->cap, sizeof(double));
  t->x = ro_calloc((size_t)R->cap * m->nx, sizeof(double));
  t->y = ro_calloc((size_t)R->cap * m->ny, sizeof(double));
  t->jerk = ro_calloc((size_t)R->cap, sizeof(double));
  t->geom = ro_calloc((size_t)R->cap, sizeof(ro_geom));
  return (t->s && t->x && t->y && t->jerk && t->geom) ? RO_OK : RO_ERR_NOMEM;
}

/* Tolerances: atol_i = (atol or rtol) * state_scale_i; quadratures relative to Lc. */
static int cv_tolerances(sim_run *R)
{
  const ro_model *m = R->c.m;
  double fa = R->set->atol > 0 ? R->set->atol : R->set->rtol, *a = N_VGetArrayPointer(R->atol);
  for (ro_int i = 0; i < m->nx; i++) a[i] = fa * m->state_scale[i];
  double aq[SQ_N] = {1e-3, 1e-3, 1e-5};  /* m/s^2 x m, (m/s^2)^2 x m per metre of route */
  N_Vector qa = N_VNew_Serial(SQ_N, R->sun);
  if (!qa) return -1;
  for (int k = 0; k < SQ_N; k++) NV_Ith_S(qa, k) = fa * aq[k] * R->s_end;
  int rc = CVodeSVtolerances(R->cv, R->set->rtol, R->atol);
  rc = rc ? rc : CVodeQuadSVtolerances(R->cv, R->set->rtol, qa);
  N_VDestroy(qa);
  return rc;
}

static int cv_linsol(sim_run *R)
{
  ro_int n = R->c.m->nx;
  if (R->set->linsol == RO_LINSOL_KLU) {
    R->A = SUNSparseMatrix(n, n, R->c.nnz, CSC_MAT, R->sun);
    R->LS = R->A ? SUNLinSol_KLU(R->x, R->A, R->sun) : NULL;
  } else {
    R->A = SUNDenseMatrix(n, n, R->sun);
    R->LS = R->A ? SUNLinSol_Dense(R->x, R->A, R->sun) : NULL;
  }
  if (!R->LS) return -1;
  int rc = CVodeSetLinearSolver(R->cv, R->LS, R->A);
  return rc ? rc
            : CVodeSetJacFn(R->cv, R->set->linsol == RO_LINSOL_KLU ? ro_sim_jac_klu
                                                                    : ro_sim_jac_dense);
}

static int cv_setup(sim_run *R)
{
  ro_int n = R->c.m->nx;
  if (SUNContext_Create(NULL, &R->sun)) return -1;
  R->x = N_VNew_Serial(n, R->sun);
  R->atol = N_VNew_Serial(n, R->sun);
  R->q = N_VNew_Serial(SQ_N, R->sun);
  R->cv = CVodeCreate(CV_BDF, R->sun);
  R->rfound = ro_calloc((size_t)R->c.roots.n, sizeof(int));
  if (!R->x || !R->atol || !R->q || !R->cv || !R->rfound) return -1;
  N_VConst(0.0, R->x);
  N_VConst(0.0, R->q);
  int rc = CVodeInit(R->cv, ro_sim_rhs, 0.0, R->x);
  rc = rc ? rc : CVodeSetUserData(R->cv, &R->c);
  rc = rc ? rc : CVodeSetErrHandlerFn(R->cv, cv_error, &R->c);
  rc = rc ? rc : CVodeQuadInit(R->cv, ro_sim_quad, R->q);
  rc = rc ? rc : CVodeSetQuadErrCon(R->cv, SUNTRUE);
  rc = rc ? rc : cv_tolerances(R);
  rc = rc ? rc : cv_linsol(R);
  rc = rc ? rc : CVodeSetMaxNumSteps(R->cv, R->set->max_steps);
  rc = rc ? rc : CVodeRootInit(R->cv, R->c.roots.n, ro_sim_root);
  rc = rc ? rc : CVodeSetNoInactiveRootWarn(R->cv);
  rc = rc ? rc : CVodeSetMaxOrd(R->cv, R->set->max_order ? R->set->max_order
                                                          : RO_SIM_MAX_ORDER_DEFAULT);
  return rc;
}

static void cv_free(sim_run *R)
{
  if (R->cv) CVodeFree(&R->cv);
  if (R->LS) SUNLinSolFree(R->LS);
  if (R->A) SUNMatDestroy(R->A);
  if (R->x) N_VDestroy(R->x);
  if (R->atol) N_VDestroy(R->atol);
  if (R->q) N_VDestroy(R->q);
  if (R->sun) SUNContext_Free(&R->sun);
  ro_free(R->rfound);
}

/* ---- bookkeeping at returned points ------------------------------------------------ */

static void record(sim_run *R, double s, double jerk)
{
  ro_traj *t = &R->res->traj;
  const ro_model *m = R->c.m;
  if (R->set->ds_out <= 0 || t->n >= R->cap) return;
  t->s[t->n] = s;
  memcpy(t->x + (size_t)t->n * m->nx, N_VGetArrayPointer(R->x), sizeof(double) * m->nx);
  memcpy(t->y + (size_t)t->n * m->ny, R->c.y, sizeof(double) * m->ny);
  t->jerk[t->n] = jerk;
  t->geom[t->n] = R->c.geo[0];
  t->n++;
}

/* Outputs at (s, x) with the given side: extrema, lift check, optional record. */
static int visit(sim_run *R, double s, int side, int rec)
{
  sim_ctx *c = &R->c;
  const ro_model *m = c->m;
  ro_sim_result *res = R->res;
  if (ro_sim_outputs(c, s, N_VGetArrayPointer(R->x), side))
    return fail(R, s, "non-finite model value at s = %.4f m%s", ": integration stopped");
  double jerk = c->roots.dab >= 0 ? m->speed * ro_sim_dyds(c, m->out_ab) : NAN;
  res->max_abs_ab = fmax(res->max_abs_ab, fabs(c->y[m->out_ab]));
  res->max_abs_at = fmax(res->max_abs_at, fabs(c->y[m->out_at]));
  if (isfinite(jerk)) res->max_abs_jerk = fmax(res->max_abs_jerk, fabs(jerk));
  for (ro_int j = 0; j < m->naxle; j++)
    res->max_abs_u = fmax(res->max_abs_u, fabs(c->y[m->out_u[j]]));
  for (ro_int w = 0; w < m->nwheel; w++) {
    double N = c->y[m->out_wheel_load[w]];
    res->min_wheel_load = fmin(res->min_wheel_load, N);
    res->max_yq = fmax(res->max_yq, c->y[m->out_yq[w]]);
    if (N <= 0)
      return fail(R, s, "wheel lift at s = %.4f m: normal load %s fell to 0 N",
                  m->output_names[m->out_wheel_load[w]]);
  }
  if (rec) record(R, s, jerk);
  return 0;
}

/* Close the sign-constant pieces of a_b and a_t that end at the returned point. */
static void close_pieces(sim_run *R, int ab, int at)
{
  double t;
  CVodeGetQuad(R->cv, &t, R->q);
  const double *q = N_VGetArrayPointer(R->q);
  if (ab) R->abs_ab += fabs(q[SQ_AB] - R->qstart[SQ_AB]), R->qstart[SQ_AB] = q[SQ_AB];
  if (at) R->abs_at += fabs(q[SQ_AT] - R->qstart[SQ_AT]), R->qstart[SQ_AT] = q[SQ_AT];
}

static int on_root(sim_run *R, double s)
{
  CVodeGetRootInfo(R->cv, R->rfound);
  close_pieces(R, R->rfound[0] != 0, R->rfound[1] != 0);
  if (R->rfound[0]) R->res->n_zero_ab++;
  return visit(R, s, ro_sim_side(&R->c, s), 0);
}

static void add_stats(sim_run *R)
{
  long v;
  if (!CVodeGetNumSteps(R->cv, &v)) R->res->steps += v;
  if (!CVodeGetNumRhsEvals(R->cv, &v)) R->res->nrhs += v;
  if (!CVodeGetNumJacEvals(R->cv, &v)) R->res->njac += v;
}

/* ---- integration ------------------------------------------------------------------ */

static int cv_failed(sim_run *R, double s, int flag)
{
  if (R->c.bad_eval)
    return fail(R, R->c.bad_s, "non-finite model value at s = %.4f m%s",
                ": state or output not finite, integration stopped");
  char *name = CVodeGetReturnFlagName(flag);  /* malloc'ed by SUNDIALS */
  fail(R, s, "CVODES failed at s = %.4f m: %.200s",
       R->c.cv_msg[0] ? R->c.cv_msg : (name ? name : "unknown flag"));
  free(name);
  return 1;
}

static int segment(sim_run *R, double lo, double hi, int first)
{
  sim_ctx *c = &R->c;
  c->lo = lo, c->hi = hi;
  if (!first && (CVodeReInit(R->cv, lo, R->x) || CVodeQuadReInit(R->cv, R->q)))
    return cv_failed(R, lo, 0);
  if (CVodeSetStopTime(R->cv, hi)) return cv_failed(R, lo, 0);
  if (visit(R, lo, 1, 1)) return 1;
  double s = lo, s_root = -HUGE_VAL;
  int stalled = 0;
  while (s < hi) {
    double tout = (R->set->ds_out > 0 && R->next_out < hi) ? R->next_out : hi;
    int flag = CVode(R->cv, tout, R->x, &s, CV_NORMAL);
    if (flag < 0) return cv_failed(R, s, flag);
    if (flag == CV_ROOT_RETURN) {
      /* never loop on a root that CVODES keeps returning at the same point */
      stalled = s == s_root ? stalled + 1 : 0;
      s_root = s;
      if (stalled > SIM_MAX_SAME_ROOT)
        return fail(R, s, "root finding stalled at s = %.6f m%s",
                    ": the same root was returned repeatedly");
      if (on_root(R, s)) return 1;
      continue;
    }
    if (tout < hi && s >= tout) {
      if (visit(R, s, ro_sim_side(c, s), 1)) return 1;
      R->next_out += R->set->ds_out;
    }
  }
  close_pieces(R, 1, 1);
  R->ms += N_VGetArrayPointer(R->q)[SQ_MS];
  if (visit(R, hi, -1, 1)) return 1;
  N_VConst(0.0, R->q);
  R->qstart[SQ_AB] = R->qstart[SQ_AT] = 0.0;
  return 0;
}

static void integrate(sim_run *R, const double *bp, ro_int nbp)
{
  double lo = 0.0;
  R->next_out = R->set->ds_out > 0 ? R->set->ds_out : HUGE_VAL;
  for (ro_int k = 0; k <= nbp; k++) {
    double hi = k < nbp ? bp[k] : R->s_end;
    while (R->next_out <= lo + 1e-9) R->next_out += R->set->ds_out;
    R->res->nsegments++;
    int failed = segment(R, lo, hi, k == 0);
    add_stats(R);  /* counters restart with every CVodeReInit */
    if (failed) return;
    if (R->res->steps > R->set->max_steps) {
      fail(R, hi, "step limit reached at s = %.4f m%s", "");
      return;
    }
    lo = hi;
  }
  R->res->ok = 1;
  R->res->s_fail = R->s_end;
  R->res->qf1 = R->abs_ab / R->s_end;
  R->res->qf1_at = R->abs_at / R->s_end;
  R->res->ms_ab = R->ms / R->s_end;
}

static void result_init(ro_sim_result *res)
{
  memset(res, 0, sizeof *res);
  res->min_wheel_load = HUGE_VAL;
  res->max_yq = -HUGE_VAL;
}

ro_status ro_sim_run(const ro_model *m, const ro_route *r, const ro_sim_settings *set,
                     ro_sim_result *res, ro_error *err)
{
  double t0 = now(), bp[MAX_BP];
  ro_sim_settings dflt = ro_sim_settings_default();
  if (!set) set = &dflt;
  result_init(res);
  ro_status st = check_inputs(m, r, set, err);
  if (st != RO_OK) return st;
  sim_run R;
  memset(&R, 0, sizeof R);
  R.c.m = m, R.c.r = r, R.set = set, R.res = res;
  R.s_end = set->s_end > 0 ? set->s_end : ro_route_length(r);
  ro_int nbp = ro_route_breakpoints(r, m->offsets, m->npos, 0.0, R.s_end, bp, MAX_BP);
  if (nbp > MAX_BP) return ro_error_set(err, RO_ERR_INTERNAL, "simulation: %d breakpoints", nbp);
  st = ctx_alloc(&R.c);
  if (st == RO_OK) st = traj_alloc(&R, nbp);
  if (st == RO_OK && cv_setup(&R) != 0) st = RO_ERR_NOMEM;
  if (st == RO_OK) integrate(&R, bp, nbp);
  else ro_error_set(err, st, "simulation: setup failed (%s)", ro_status_str(st));
  cv_free(&R);
  ctx_free(&R.c);
  if (st != RO_OK) ro_sim_result_clear(res);
  res->wall_s = now() - t0;
  return st;
}
