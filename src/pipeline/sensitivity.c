/* Post-optimal sensitivity of a design solve (docs/sensitivity.md): the final NLP rebuilt
 * at p +- h on the same mesh (mapped onto the perturbed route), its callbacks differenced
 * at the fixed solution, one KKT solve for every parameter; QF1 and the coefficients
 * along the tangent x +- h dx/dp. */
#include "solve_impl.h"
#include "railopt/alloc.h"
#include "railopt/design.h"
#include "railopt/sensitivity.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

/* The final NLP of a solve rebuilt with one parameter changed. */
typedef struct pert {
  ro_problem q;
  ro_model *model;
  ro_bc *bc;
  ro_ocp *ocp;
  ro_colloc *col;
} pert;

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void pert_free(pert *P)
{
  ro_colloc_free(P->col);
  ro_ocp_free(P->ocp);
  ro_bc_free(P->bc);
  ro_model_free(P->model);
  P->col = NULL, P->ocp = NULL, P->bc = NULL, P->model = NULL;
}

/* Breakpoint k of an OCP, s0 and s1 included (k = 0 ... nbreak + 1). */
static double brk(const ro_ocp *o, ro_int k)
{
  return k == 0 ? o->s0 : k == o->nbreak + 1 ? o->s1 : o->breaks[k - 1];
}

/* Node s of OCP a mapped onto OCP b: affine between corresponding breakpoints. */
static double map_s(const ro_ocp *a, const ro_ocp *b, double s)
{
  ro_int k = 0;
  while (k < a->nbreak && s > brk(a, k + 1)) k++;
  double t = (s - brk(a, k)) / (brk(a, k + 1) - brk(a, k));
  if (s == brk(a, k + 1)) return brk(b, k + 1); /* breakpoints exactly */
  return brk(b, k) + t * (brk(b, k + 1) - brk(b, k));
}

/* The transcription of P's OCP on c's final mesh, mapped, with c's band and scales. */
static ro_status pert_colloc(const solve_ctx *c, pert *P, ro_error *err)
{
  ro_colloc_sizes sz;
  ro_colloc_get_sizes(c->col, &sz);
  if (P->ocp->nbreak != c->ocp->nbreak || P->ocp->ny != c->ocp->ny)
    return ro_error_set(err, RO_ERR_UNSUPPORTED, "sensitivity: the perturbed route has another "
                        "topology");
  memcpy(P->ocp->y_scale, c->ocp->y_scale, sizeof(double) * (size_t)c->ocp->ny);
  double *nodes = ro_malloc(sizeof(double) * (size_t)sz.nnodes);
  if (!nodes) return ro_error_set(err, RO_ERR_NOMEM, "sensitivity: out of memory");
  const double *n0 = ro_colloc_nodes(c->col);
  for (ro_int k = 0; k < sz.nnodes; k++) nodes[k] = map_s(c->ocp, P->ocp, n0[k]);
  ro_status st = ro_colloc_create_on_nodes(P->ocp, &c->ms, nodes, sz.nnodes, c->kind, c->obj,
                                           &P->col, err);
  ro_free(nodes);
  if (st == RO_OK) ro_colloc_set_abs_band(P->col, c->band);
  return st;
}

/* Build the final NLP with parameter name at value v. */
static ro_status pert_build(const solve_ctx *c, const char *name, double v, pert *P,
                            ro_error *err)
{
  memset(P, 0, sizeof *P);
  P->q = *c->p;
  ro_status st = ro_problem_param_set(&P->q, name, v, err);
  if (st == RO_OK) st = ro_problem_model(&P->q, &P->model, err);
  ro_route r = c->route;
  r.R = P->q.route.R, r.H = P->q.route.H, r.l0 = P->q.route.l0;
  if (st == RO_OK && c->bc)
    st = ro_bc_setup(P->q.bc, P->q.nbc, r.curve.degree, r.R, r.l0, &P->bc, err);
  if (st == RO_OK) st = ro_design_ocp_create(&r, P->model, P->bc, &P->ocp, err);
  if (st == RO_OK) st = ro_design_set_bounds(P->ocp, P->q.bounds, P->q.nbounds, P->q.path, err);
  if (st == RO_OK) st = pert_colloc(c, P, err);
  return st;
}

/* One side of the tangent: QF1, the NLP objective and the coefficients of the NLP of P
 * at v + t dx. */
static ro_status tangent_side(pert *P, const double *v, const double *dx, double t, ro_int n,
                              double *w, double *qf1, double *f, double *A,
                              ro_error *err)
{
  for (ro_int j = 0; j < n; j++) w[j] = v[j] + t * dx[j];
  ro_colloc_check chk;
  ro_status st = ro_colloc_verify(P->col, w, &chk, err);
  const ro_nlp *nlp = ro_colloc_nlp(P->col);
  if (st == RO_OK && nlp->eval_f(nlp->data, w, 1, f))
    st = ro_error_set(err, RO_ERR_NUMERIC, "sensitivity: the objective cannot be evaluated");
  *qf1 = chk.objective;
  ro_design_coeffs(P->ocp, w, A);
  return st;
}

/* The derivatives of parameter k along its tangent dx from its two NLPs. */
static ro_status along_tangent(const solve_ctx *c, pert *P, const double *dx, ro_sens_param *s,
                               ro_int ncoef, ro_error *err)
{
  const ro_nlp *nlp = ro_colloc_nlp(c->col);
  double *w = ro_malloc(sizeof(double) * (size_t)(nlp->n + 1));
  if (!w) return ro_error_set(err, RO_ERR_NOMEM, "sensitivity: out of memory");
  double q[2], f[2], A[2][RO_MAX_COEF];
  ro_status st = RO_OK;
  for (int k = 0; k < 2 && st == RO_OK; k++)
    st = tangent_side(&P[k], c->v, dx, k ? -s->h : s->h, nlp->n, w, &q[k], &f[k], A[k], err);
  ro_free(w);
  s->qf1 = (q[0] - q[1]) / (2 * s->h);
  s->objective_nlp = (f[0] - f[1]) / (2 * s->h);
  for (ro_int i = 0; i < ncoef; i++) s->coef[i] = (A[0][i] - A[1][i]) / (2 * s->h);
  s->l0 = (P[0].q.route.l0 - P[1].q.route.l0) / (2 * s->h);
  return st;
}

/* Parameter k: its value, step, and the derivatives of the NLP's functions. */
static ro_status param_diff(const solve_ctx *c, const char *name, ro_sens_param *s, pert *P,
                            ro_nlp_dp *dp, ro_error *err)
{
  snprintf(s->name, sizeof s->name, "%s", name);
  ro_status st = ro_problem_param_get(c->p, name, &s->value, err);
  if (st != RO_OK) return st;
  s->h = RO_SENS_STEP * (s->value != 0 ? fabs(s->value) : 1.0);
  st = pert_build(c, name, s->value + s->h, &P[0], err);
  if (st == RO_OK) st = pert_build(c, name, s->value - s->h, &P[1], err);
  const ro_nlp *nlp = ro_colloc_nlp(c->col);
  if (st == RO_OK) st = ro_nlp_dp_alloc(dp, nlp->n, nlp->m, err);
  if (st == RO_OK)
    st = ro_nlp_param_diff(ro_colloc_nlp(P[0].col), ro_colloc_nlp(P[1].col), c->v, c->mg, c->ml,
                           c->mu, s->h, dp, err);
  s->dl = dp->dl;
  return st;
}

/* Work of the parameter derivatives: two NLPs and the differences per parameter. */
typedef struct sens_ws {
  pert P[2 * RO_SENS_MAX_PARAMS];
  ro_nlp_dp dp[RO_SENS_MAX_PARAMS];
  double *dx;
} sens_ws;

static ro_status params(solve_ctx *c, const ro_design_options *opt, ro_design_result *res,
                        sens_ws *w, ro_error *err)
{
  ro_sens_result *S = &res->sens;
  const ro_nlp *nlp = ro_colloc_nlp(c->col);
  S->np = opt->nsens;
  ro_status st = RO_OK;
  for (ro_int k = 0; k < S->np && st == RO_OK; k++)
    st = param_diff(c, opt->sens_names[k], &S->p[k], &w->P[2 * k], &w->dp[k], err);
  if (st == RO_OK && !(w->dx = ro_malloc(sizeof(double) * (size_t)(S->np * nlp->n + 1))))
    st = ro_error_set(err, RO_ERR_NOMEM, "sensitivity: out of memory");
  if (st == RO_OK)
    st = ro_nlp_sensitivity(nlp, c->v, c->mg, c->ml, c->mu, S->np, w->dp, w->dx, &S->kkt, err);
  for (ro_int k = 0; k < S->np && st == RO_OK; k++)
    st = along_tangent(c, &w->P[2 * k], w->dx + k * nlp->n, &S->p[k], res->ncoef, err);
  return st;
}

static ro_status derivatives(solve_ctx *c, const ro_design_options *opt, ro_design_result *res,
                             ro_error *err)
{
  sens_ws *w = ro_calloc(1, sizeof *w);
  if (!w) return ro_error_set(err, RO_ERR_NOMEM, "sensitivity: out of memory");
  ro_status st = params(c, opt, res, w, err);
  for (ro_int k = 0; k < 2 * RO_SENS_MAX_PARAMS; k++) pert_free(&w->P[k]);
  for (ro_int k = 0; k < RO_SENS_MAX_PARAMS; k++) ro_nlp_dp_free(&w->dp[k]);
  ro_free(w->dx);
  ro_free(w);
  res->sens.computed = st == RO_OK;
  return st;
}

ro_status ro_solve_sensitivity(solve_ctx *c, const ro_design_options *opt,
                               ro_design_result *res, ro_error *err)
{
  double t0 = now();
  ro_sens_result *S = &res->sens;
  ro_status st = RO_OK;
  if (res->info.status == RO_SOLVE_CONVERGED) ro_solve_shadow_prices(c, res);
  if (opt && opt->nsens > 0 && res->info.status != RO_SOLVE_CONVERGED)
    snprintf(S->message, sizeof S->message, "not computed: the solve did not converge");
  else if (opt && opt->nsens > 0)
    st = derivatives(c, opt, res, err);
  S->wall_s = now() - t0;
  return st;
}
