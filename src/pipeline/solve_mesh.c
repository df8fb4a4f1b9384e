/* The NLPs of one design solve (docs/collocation.md sections 5.3, 13, 14):
 *   1. the first mesh from the starting curve, |y| by slacks (their barrier copes with a
 *      start far from the optimum);
 *   2. the interpolant of |y| with a Huber band of RO_SOLVE_ABS_BAND_FIRST on the same
 *      mesh, warm-started;
 *   3. while the error estimates exceed mesh_tol: a refined mesh, warm-started, its band
 *      a tenth of the last one's (a continuation to the exact |y|);
 *   4. the band down to the final one (ro_solve_band_final) on the last mesh.
 * Every NLP after the first starts from the last one's primal and dual solution. */
#include "solve_impl.h"
#include "railopt/alloc.h"

#include <math.h>
#include <string.h>
#include <time.h>

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

ro_abs_quad ro_solve_first_abs(const ro_problem *p)
{
  (void)p;
  return RO_ABS_SLACKS;
}

ro_status ro_solve_set_hessian(solve_ctx *c, ro_error *err)
{
  return ro_colloc_set_hessian(c->col, ro_colloc_hessian_for(c->solver->hessian), err);
}

ro_mesh_settings ro_solve_first_mesh(const ro_mesh_settings *ms)
{
  ro_mesh_settings m = *ms;
  double h = ms->h_first > 0 ? ms->h_first : ms->h_max;
  if (ms->tol > 0 && h != ms->h_max) {
    m.h_min = ms->h_min * h / ms->h_max;
    m.h_max = h;
  }
  return m;
}

ro_scheme ro_solve_first_scheme(const ro_problem *p)
{
  return p->mesh.scheme;
}

/* Add the figures of one solve to the running total; status, objective and KKT figures
 * are the last solve's. */
static void accumulate(ro_solve_info *acc, ro_solve_info *one)
{
  ro_solve_info a = *acc;
  ro_iter *h1 = one->hist;
  *acc = *one;
  acc->hist = a.hist, acc->nhist = a.nhist;
  for (int k = 0; a.hist && k < one->nhist && acc->nhist < RO_SOLVER_HISTORY; k++) {
    acc->hist[acc->nhist] = h1[k];
    acc->hist[acc->nhist++].wall_s += a.t_total;
  }
  acc->iterations += a.iterations;
  acc->n_f += a.n_f, acc->n_grad += a.n_grad, acc->n_g += a.n_g;
  acc->n_jac += a.n_jac, acc->n_hess += a.n_hess;
  acc->t_total += a.t_total, acc->t_callbacks += a.t_callbacks, acc->t_hess += a.t_hess;
  acc->t_solver = acc->t_total - acc->t_callbacks;
  ro_solve_info_clear(one);
}

/* The record of the NLP just solved (the estimate filled in later). */
static void record(const solve_ctx *c, ro_design_result *res, ro_mesh_form form, int warm,
                   const ro_solve_info *one, double t0)
{
  if (res->nmesh >= RO_MAX_MESH_RECORDS) return;
  ro_mesh_record *m = &res->mesh[res->nmesh++];
  ro_colloc_sizes sz;
  ro_colloc_check chk;
  ro_error e;
  ro_colloc_get_sizes(c->col, &sz);
  m->nintervals = sz.nintervals, m->nvar = sz.nvar, m->form = form, m->warm = warm;
  m->status = one->status, m->iterations = one->iterations;
  m->objective = ro_colloc_verify(c->col, c->v, &chk, &e) == RO_OK ? chk.objective : NAN;
  m->err_objective = m->err_state = NAN;
  m->wall_s = now() - t0;
}

/* One Ipopt solve of the current transcription, cold or warm, recorded. */
static ro_status solve_once(solve_ctx *c, ro_mesh_form form, int warm, ro_design_result *res,
                            ro_error *err)
{
  ro_solver_settings s = *c->solver;
  ro_solve_info one;
  double t0 = now();
  s.warm_start = warm;
  ro_status st = ro_solver_solve(ro_colloc_nlp(c->col), &s, c->v, c->mg, c->ml, c->mu,
                                 c->progress, c->progress_ctx, &one, err);
  if (st != RO_OK) {
    ro_solve_info_clear(&one);
    return st;
  }
  record(c, res, form, warm, &one, t0);
  accumulate(&res->info, &one);
  c->estimated = 0;
  return RO_OK;
}

/* Replace the transcription by one on nodes[n] (NULL: the mesh of ms itself) with settings
 * ms and the Huber band, warm-started from the current solution. */
static ro_status remesh(solve_ctx *c, const ro_mesh_settings *ms, const double *nodes, ro_int n,
                        double band, ro_error *err)
{
  ro_colloc *old = c->col;
  double *v = c->v, *mg = c->mg;
  ro_status st = nodes ? ro_colloc_create_on_nodes(c->ocp, ms, nodes, n, c->kind, c->obj,
                                                   &c->col, err)
                       : ro_colloc_create(c->ocp, ms, c->kind, c->obj, &c->col, err);
  if (st != RO_OK) {
    c->col = old;
    return st;
  }
  ro_colloc_set_abs_band(c->col, band);
  c->v = NULL;
  st = ro_solve_set_hessian(c, err);
  if (st == RO_OK) st = ro_solve_alloc_point(c, err);
  if (st == RO_OK)
    st = ro_colloc_warm_start(old, v, mg, c->col, c->solver->warm_mu, c->v, c->mg, c->ml,
                              c->mu, err);
  ro_free(v);
  ro_colloc_free(old);
  c->ms = *ms;
  return st;
}

/* The last NLP ended at a point to estimate from and to warm-start another: converged,
 * or Ipopt's "acceptable" level (the status reported stays the truthful one). */
static int converged(const ro_design_result *res)
{
  return res->info.status == RO_SOLVE_CONVERGED || res->info.status == RO_SOLVE_ACCEPTABLE;
}

/* Estimates of the current solution into res (and the last record); per-interval
 * indicators into eo, es (may be NULL). */
static ro_status estimate(solve_ctx *c, ro_design_result *res, double *eo, double *es,
                          ro_error *err)
{
  double t0 = now();
  ro_status st = ro_colloc_estimate(c->col, c->v, c->mg, eo, es, &res->estimate, err);
  if (st != RO_OK) return st;
  res->err_objective = res->estimate.rel;
  res->err_state = res->estimate.state;
  ro_mesh_record *m = &res->mesh[res->nmesh - 1];
  m->err_objective = res->estimate.rel, m->err_state = res->estimate.state;
  m->wall_s += now() - t0;
  c->estimated = 1;
  res->nestimates++;
  return RO_OK;
}

/* The estimates are within mesh_tol. */
static int within(const ro_design_result *res, double tol)
{
  return res->estimate.nfail == 0 && res->estimate.rel <= tol && res->estimate.state <= tol;
}

double ro_solve_band_final(const solve_ctx *c)
{
  int tight = c->mesh->tol > 0 && c->mesh->tol <= RO_SOLVE_TIGHT_TOL;
  return tight ? RO_SOLVE_ABS_BAND_TIGHT : RO_SOLVE_ABS_BAND_LAST;
}

/* The next NLP's Huber band: a tenth of the last, down to the final one. */
static double next_band(const solve_ctx *c)
{
  return c->band > 0 ? fmax(ro_solve_band_final(c), 0.1 * c->band) : 0.0;
}

static ro_mesh_form form_of(const solve_ctx *c)
{
  if (ro_solve_has_abs(c) &&
      ro_abs_quad_resolve(c->ms.abs_quad, c->ms.scheme) == RO_ABS_SLACKS)
    return RO_FORM_SLACKS;
  return c->band > 0 ? RO_FORM_BAND : RO_FORM_EXACT;
}

/* One refinement: estimates, the refined mesh, its NLP warm-started.  *done when the
 * estimates are within mesh_tol or the refinements are used up. */
static ro_status refine_once(solve_ctx *c, ro_design_result *res, int lev, int *done,
                             ro_error *err)
{
  const ro_mesh_settings *ms0 = c->mesh;
  ro_colloc_sizes sz;
  ro_colloc_get_sizes(c->col, &sz);
  double *eo = ro_malloc(sizeof(double) * (size_t)(2 * sz.nintervals + 1)), *x = NULL;
  if (!eo) return ro_error_set(err, RO_ERR_NOMEM, "mesh refinement: out of memory");
  ro_int n = 0;
  ro_status st = estimate(c, res, eo, eo + sz.nintervals, err);
  *done = st != RO_OK || !(ms0->tol > 0) || within(res, ms0->tol) || lev >= ms0->max_refine;
  double tol_obj = RO_REFINE_SAFETY * ms0->tol * fabs(res->estimate.objective);
  if (!*done) st = ro_colloc_refine(c->col, eo, eo + sz.nintervals, tol_obj,
                                    RO_REFINE_SAFETY * ms0->tol, ms0->h_max, &x, &n, err);
  ro_free(eo);
  if (*done || st != RO_OK) return st;
  c->band = next_band(c);
  st = remesh(c, &c->ms, x, n, c->band, err);
  ro_free(x);
  return st == RO_OK ? solve_once(c, form_of(c), 1, res, err) : st;
}

/* Step 3: refine until the estimates are within mesh_tol; then step 4: the band down to
 * the final one on the last mesh. */
static ro_status refine_loop(solve_ctx *c, ro_design_result *res, ro_error *err)
{
  ro_status st = RO_OK;
  int done = 0;
  for (int lev = 0; st == RO_OK && converged(res) && !done; lev++)
    st = refine_once(c, res, lev, &done, err);
  while (st == RO_OK && converged(res) && c->band > ro_solve_band_final(c)) {
    c->band = next_band(c);
    ro_colloc_set_abs_band(c->col, c->band);
    st = solve_once(c, form_of(c), 1, res, err);
  }
  return st;
}

/* Keep the final mesh in res. */
static ro_status keep_nodes(const solve_ctx *c, ro_design_result *res, ro_error *err)
{
  ro_colloc_get_sizes(c->col, &res->sizes);
  res->final_nodes = ro_malloc(sizeof(double) * (size_t)res->sizes.nnodes);
  if (!res->final_nodes) return ro_error_set(err, RO_ERR_NOMEM, "solve: out of memory");
  memcpy(res->final_nodes, ro_colloc_nodes(c->col), sizeof(double) * (size_t)res->sizes.nnodes);
  return RO_OK;
}

/* Step 2: the interpolant of |y| on the problem's own first mesh (h_max's; the slacks'
 * mesh when it is that one), from the slacks' solution. */
static ro_status to_interpolant(solve_ctx *c, ro_design_result *res, ro_error *err)
{
  ro_mesh_settings ms = c->ms;
  ro_colloc_sizes sz;
  int coarse = c->ms.h_max != c->mesh->h_max; /* h_first: docs/collocation.md 13.3 */
  if (coarse) ms.h_max = c->mesh->h_max, ms.h_min = c->mesh->h_min;
  ms.abs_quad = RO_ABS_INTERPOLANT;
  ro_colloc_get_sizes(c->col, &sz);
  c->band = RO_SOLVE_ABS_BAND_FIRST;
  ro_status st = remesh(c, &ms, coarse ? NULL : ro_colloc_nodes(c->col), sz.nnodes, c->band,
                        err);
  return st == RO_OK ? solve_once(c, form_of(c), 1, res, err) : st;
}

ro_status ro_solve_mesh(solve_ctx *c, int warm, ro_design_result *res, ro_error *err)
{
  ro_solve_info *acc = &res->info;
  memset(acc, 0, sizeof *acc);
  res->err_objective = res->err_state = NAN;
  res->mesh_tol = c->mesh->tol;
  res->nestimates = 0;
  c->estimated = 0;
  acc->hist = ro_malloc(sizeof(ro_iter) * RO_SOLVER_HISTORY);
  if (!acc->hist) return ro_error_set(err, RO_ERR_NOMEM, "solve: out of memory");
  int slacks_first = c->ms.abs_quad == RO_ABS_SLACKS && ro_solve_has_abs(c) &&
                     ro_abs_quad_resolve(c->mesh->abs_quad, c->mesh->scheme) == RO_ABS_INTERPOLANT;
  ro_status st = solve_once(c, form_of(c), warm, res, err);
  if (st == RO_OK && slacks_first && converged(res)) st = to_interpolant(c, res, err);
  if (st == RO_OK) st = refine_loop(c, res, err);
  if (st == RO_OK && converged(res) && !c->estimated) /* not when refine_loop's last is */
    st = estimate(c, res, NULL, NULL, err);
  if (st == RO_OK) {
    res->mesh_reached = converged(res) && within(res, res->mesh_tol);
    st = keep_nodes(c, res, err);
  }
  if (st == RO_OK && c->p) st = ro_solve_keep_warm(c, res, err); /* design problems */
  return st;
}
