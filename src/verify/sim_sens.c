/* The workspace of the simulation with forward sensitivities: validation, allocation
 * and the CVODES setup, done once (sim_sens.h; docs/shooting.md section 3). */
#include "sim_sens_impl.h"
#include "railopt/alloc.h"

#include <cvodes/cvodes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

ro_sim_sens_spec ro_sim_sens_spec_default(const ro_model *m)
{
  ro_sim_sens_spec s;
  memset(&s, 0, sizeof s);
  s.out = m ? ro_model_output_index(m, "a_b") : -1;  /* -1 (no a_b): to be set */
  s.square = 0;
  s.errcon = 1;
  s.method = RO_SENS_STAGGERED;
  return s;
}

static ro_status check_spec(const ro_model *m, const ro_route *r, const ro_sim_sens_spec *sp,
                            ro_error *err)
{
  if (!ro_curve_has_coeffs(&r->curve))
    return ro_error_set(err, RO_ERR_INPUT, "sensitivities: the route's curve must be a "
                        "polynomial or spline with free coefficients (family %s)",
                        ro_family_name(r->curve.family));
  if (sp->np < 1 || sp->np > RO_MAX_COEF || !sp->T)
    return ro_error_set(err, RO_ERR_INPUT, "sensitivities: %d parameters (allowed 1..%d, "
                        "with a matrix dA/dp)", (int)sp->np, RO_MAX_COEF);
  if (sp->out < 0 || sp->out >= m->ny)
    return ro_error_set(err, RO_ERR_INPUT, "sensitivities: output %d (allowed 0..%d)",
                        (int)sp->out, (int)m->ny - 1);
  return RO_OK;
}

static ro_status check_inputs(const ro_model *m, const ro_route *r, const ro_sim_settings *set,
                              const ro_sim_sens_spec *sp, ro_error *err)
{
  ro_status st = ro_sim_check_(m, r, set, 0, err);
  return st == RO_OK ? check_spec(m, r, sp, err) : st;
}

static ro_status alloc_arrays(ro_sim_sens *S)
{
  const ro_model *m = S->c.m;
  size_t nx = (size_t)m->nx, ng = (size_t)m->ng, np = (size_t)S->np;
  if (ro_sim_ctx_alloc_(&S->c) != RO_OK) return RO_ERR_NOMEM;
  const sim_kinds *K = &S->c.kinds;
  S->nroots = (S->spec.square ? 0 : 1) +
              (int)(K->first[RO_OUT_WHEEL_LOAD + 1] - K->first[RO_OUT_WHEEL_LOAD]);
  S->fg = ro_calloc(nx * ng + ng * (size_t)S->nA + ng * np + nx * np + np + nx * nx + 2 * nx,
                    sizeof(double));
  S->rfound = ro_calloc((size_t)S->nroots + 1, sizeof(int));
  if (!S->fg || !S->rfound) return RO_ERR_NOMEM;
  S->dgA = S->fg + nx * ng;
  S->G = S->dgA + ng * (size_t)S->nA;
  S->fp = S->G + ng * np;
  S->yp = S->fp + nx * np;
  S->fxs = S->yp + np;
  S->yxo = S->fxs + nx * nx;
  S->cache.x = S->yxo + nx;
  return RO_OK;
}

/* Tolerances: states and sensitivities atol_i = (atol or rtol) * state_scale_i (per unit
 * of the parameter); the quadrature and its sensitivities relative to Lc as in sim.c. */
static int cv_tolerances(ro_sim_sens *S)
{
  const ro_model *m = S->c.m;
  double fa = S->set.atol > 0 ? S->set.atol : S->set.rtol, rtol = S->set.rtol;
  double aq = fa * (S->spec.square ? 1e-5 : 1e-3) * S->s_end;
  double *a = N_VGetArrayPointer(S->atol);
  for (ro_int i = 0; i < m->nx; i++) a[i] = fa * m->state_scale[i];
  NV_Ith_S(S->qatol, 0) = aq;
  for (ro_int i = 0; i < S->np; i++) N_VScale(1.0, S->atol, S->satol[i]), S->qatolS[i] = aq;
  int rc = CVodeSVtolerances(S->cv, rtol, S->atol);
  rc = rc ? rc : CVodeQuadSVtolerances(S->cv, rtol, S->qatol);
  rc = rc ? rc : CVodeSensSVtolerances(S->cv, rtol, S->satol);
  rc = rc ? rc : CVodeSetSensErrCon(S->cv, S->spec.errcon ? SUNTRUE : SUNFALSE);
  rc = rc ? rc : CVodeQuadSensSStolerances(S->cv, rtol, S->qatolS);
  rc = rc ? rc : CVodeSetQuadSensErrCon(S->cv, S->spec.errcon ? SUNTRUE : SUNFALSE);
  return rc;
}

static int cv_vectors(ro_sim_sens *S)
{
  ro_int n = S->nx;
  if (SUNContext_Create(NULL, &S->sun)) return -1;
  S->x = N_VNew_Serial(n, S->sun);
  S->atol = N_VNew_Serial(n, S->sun);
  S->q = N_VNew_Serial(1, S->sun);
  S->qatol = N_VNew_Serial(1, S->sun);
  if (!S->x || !S->atol || !S->q || !S->qatol) return -1;
  S->yS = N_VCloneVectorArray(S->np, S->x);
  S->satol = N_VCloneVectorArray(S->np, S->x);
  S->qS = N_VCloneVectorArray(S->np, S->q);
  if (!S->yS || !S->satol || !S->qS) return -1;
  N_VConst(0.0, S->x), N_VConst(0.0, S->q);
  for (ro_int i = 0; i < S->np; i++) N_VConst(0.0, S->yS[i]), N_VConst(0.0, S->qS[i]);
  S->A = SUNDenseMatrix(n, n, S->sun);
  S->LS = S->A ? SUNLinSol_Dense(S->x, S->A, S->sun) : NULL;
  S->cv = CVodeCreate(CV_BDF, S->sun);
  return (S->LS && S->cv) ? 0 : -1;
}

static int cv_setup(ro_sim_sens *S)
{
  if (cv_vectors(S)) return -1;
  void *cv = S->cv;
  int ism = S->spec.method == RO_SENS_SIMULTANEOUS ? CV_SIMULTANEOUS : CV_STAGGERED;
  int rc = CVodeInit(cv, ro_sim_rhs, 0.0, S->x);
  rc = rc ? rc : CVodeSetUserData(cv, S);  /* S starts with its sim_ctx (sim_sens_impl.h) */
  rc = rc ? rc : CVodeSetErrHandlerFn(cv, ro_sim_cv_error_, &S->c);
  rc = rc ? rc : CVodeQuadInit(cv, ro_sens_quad, S->q);
  rc = rc ? rc : CVodeSetQuadErrCon(cv, SUNTRUE);
  rc = rc ? rc : CVodeSetLinearSolver(cv, S->LS, S->A);
  rc = rc ? rc : CVodeSetJacFn(cv, ro_sim_jac_dense);
  rc = rc ? rc : CVodeSetMaxNumSteps(cv, S->set.max_steps);
  rc = rc ? rc : CVodeSetMaxOrd(cv, S->set.max_order ? S->set.max_order : RO_SIM_MAX_ORDER_DEFAULT);
  rc = rc ? rc : CVodeRootInit(cv, S->nroots, ro_sens_root);
  rc = rc ? rc : CVodeSetNoInactiveRootWarn(cv);
  rc = rc ? rc : CVodeSensInit1(cv, S->np, ism, ro_sens_rhs1, S->yS);
  rc = rc ? rc : CVodeQuadSensInit(cv, ro_sens_quad_sens, S->qS);
  rc = rc ? rc : cv_tolerances(S);
  return rc;
}

void ro_sim_sens_free(ro_sim_sens *S)
{
  if (!S) return;
  if (S->cv) CVodeFree(&S->cv);
  if (S->LS) SUNLinSolFree(S->LS);
  if (S->A) SUNMatDestroy(S->A);
  if (S->yS) N_VDestroyVectorArray(S->yS, S->np);
  if (S->satol) N_VDestroyVectorArray(S->satol, S->np);
  if (S->qS) N_VDestroyVectorArray(S->qS, S->np);
  if (S->x) N_VDestroy(S->x);
  if (S->atol) N_VDestroy(S->atol);
  if (S->q) N_VDestroy(S->q);
  if (S->qatol) N_VDestroy(S->qatol);
  if (S->sun) SUNContext_Free(&S->sun);
  ro_sim_ctx_free_(&S->c);
  ro_free(S->fg), ro_free(S->rfound);
  ro_free(S);
}

/* Sizes, copies and breakpoints. */
static ro_status init_fields(ro_sim_sens *S, const ro_model *m, const ro_route *r,
                             const ro_sim_settings *set, const ro_sim_sens_spec *spec,
                             ro_error *err)
{
  S->route = *r, S->set = *set, S->spec = *spec;
  S->spec.T = NULL;  /* copied into S->T */
  S->c.m = m, S->c.r = &S->route;
  S->nA = r->curve.ncoef, S->np = spec->np, S->nx = m->nx, S->ng = m->ng;
  memcpy(S->T, spec->T, sizeof(double) * (size_t)(S->nA * S->np));
  S->root_lift0 = spec->square ? 0 : 1;
  S->s_end = set->s_end > 0 ? set->s_end : ro_route_length(r);
  S->nbp = ro_route_breakpoints(r, m->offsets, m->npos, 0.0, S->s_end, S->bp, RO_SIM_MAX_BP);
  if (S->nbp > RO_SIM_MAX_BP)
    return ro_error_set(err, RO_ERR_INTERNAL, "sensitivities: %d breakpoints", (int)S->nbp);
  return RO_OK;
}

ro_status ro_sim_sens_create(const ro_model *m, const ro_route *r, const ro_sim_settings *set,
                             const ro_sim_sens_spec *spec, ro_sim_sens **out, ro_error *err)
{
  *out = NULL;
  ro_sim_settings dflt = ro_sim_settings_default();
  if (!set) set = &dflt;
  ro_status st = check_inputs(m, r, set, spec, err);
  if (st != RO_OK) return st;
  ro_sim_sens *S = ro_calloc(1, sizeof *S);
  if (!S) return ro_error_set(err, RO_ERR_NOMEM, "sensitivities: out of memory");
  st = init_fields(S, m, r, set, spec, err);
  if (st == RO_OK && alloc_arrays(S) != RO_OK)
    st = ro_error_set(err, RO_ERR_NOMEM, "sensitivities: out of memory");
  if (st == RO_OK && cv_setup(S) != 0)
    st = ro_error_set(err, RO_ERR_NOMEM, "sensitivities: CVODES setup failed%s%s",
                      S->c.cv_msg[0] ? ": " : " (out of memory)", S->c.cv_msg);
  if (st != RO_OK) {
    ro_sim_sens_free(S);
    return st;
  }
  *out = S;
  return RO_OK;
}
