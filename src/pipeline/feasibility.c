/* The feasibility phase of a design solve (pipeline.h, ro_feasibility; docs/collocation.md
 * section 15): before the optimisation, the elastic form of the path bounds of
 * [constraints] on a coarse mesh from the starting curve; a clearly positive minimum
 * violation names the bounds that cannot hold together and the solve is not run. */
#include "solve_impl.h"
#include "railopt/alloc.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Interval width of the phase's uniform mesh, m (at least the problem's h_max). */
#define FEAS_H 10.0
/* A bound's violation, or its multiplier times its size, above this fraction of the
 * bound's size makes it part of the conflict (docs/collocation.md 15.2). */
#define FEAS_REL 1e-4
/* Tolerance and iteration limit of the phase's NLP. */
#define FEAS_TOL 1e-8
#define FEAS_MAX_ITER 300

/* Work of one phase. */
typedef struct feas {
  ro_colloc *col;
  ro_elastic *el;
  ro_int *group;   /* [m] bound of each row of the transcription, -1: none */
  double *v;       /* elastic point, then multipliers g, xl, xu */
  double size[RO_MAX_BOUNDS], w[RO_MAX_BOUNDS];
} feas;

static void feas_free(feas *f)
{
  ro_elastic_free(f->el);
  ro_colloc_free(f->col);
  ro_free(f->group), ro_free(f->v);
}

/* The size of bound b: its width, or for a one-sided bound the larger of its finite end
 * and the output's scale. */
static double bound_size(const ro_bound_spec *B, double scale)
{
  if (isfinite(B->lo) && isfinite(B->hi) && B->hi > B->lo) return B->hi - B->lo;
  double e = isfinite(B->lo) ? fabs(B->lo) : fabs(B->hi);
  return fmax(e, scale > 0 ? scale : 1.0);
}

/* Bound spec of OCP output k (the last one naming it, as ro_design_set_bounds), -1: none. */
static ro_int spec_of(const solve_ctx *c, ro_int k)
{
  ro_int b = -1;
  for (ro_int j = 0; j < c->p->nbounds; j++)
    if (ro_ocp_output_index(c->ocp, c->p->bounds[j].name) == k) b = j;
  return b;
}

/* 1 if some path bound of the problem is a row of the transcription. */
static int has_rows(const feas *f, ro_int m)
{
  for (ro_int r = 0; r < m; r++)
    if (f->group[r] >= 0) return 1;
  return 0;
}

/* The coarse transcription without objective, its rows grouped by bound. */
static ro_status feas_nlp(solve_ctx *c, const ro_design_result *res, feas *f, ro_error *err)
{
  ro_mesh_settings ms = c->p->mesh;
  ms.h_max = ms.h_min = fmax(ms.h_max, FEAS_H), ms.tol = 0.0;
  ms.scheme = ro_solve_first_scheme(c->p);
  ro_status st = ro_colloc_create(c->ocp, &ms, c->kind, -1, &f->col, err);
  if (st == RO_OK)
    st = ro_colloc_set_hessian(f->col, ro_colloc_hessian_for(c->solver->hessian), err);
  if (st != RO_OK) return st;
  const ro_nlp *nlp = ro_colloc_nlp(f->col);
  f->group = ro_malloc(sizeof(ro_int) * (size_t)(nlp->m + 1));
  if (!f->group) return ro_error_set(err, RO_ERR_NOMEM, "feasibility: out of memory");
  for (ro_int r = 0; r < nlp->m; r++) {
    ro_int k = ro_colloc_row_output(f->col, r);
    f->group[r] = k >= 0 ? spec_of(c, k) : -1;
  }
  for (ro_int b = 0; b < c->p->nbounds; b++) {
    ro_int k = ro_ocp_output_index(c->ocp, c->p->bounds[b].name);
    f->size[b] = bound_size(&c->p->bounds[b], k >= 0 ? c->ocp->y_scale[k] : 1.0);
    f->w[b] = 1.0 / f->size[b];
  }
  if (!has_rows(f, nlp->m)) return RO_OK;
  st = ro_elastic_create(nlp, c->p->nbounds, f->group, f->w, &f->el, err);
  if (st != RO_OK) return st;
  const ro_nlp *e = ro_elastic_nlp(f->el);
  f->v = ro_calloc((size_t)(3 * e->n + e->m + 1), sizeof(double));
  double *v0 = ro_malloc(sizeof(double) * (size_t)(nlp->n + 1));
  if (!f->v || !v0) st = ro_error_set(err, RO_ERR_NOMEM, "feasibility: out of memory");
  const ro_traj *t = &res->sim_init.traj;
  if (st == RO_OK) st = ro_colloc_guess(f->col, res->z, t->n, t->s, t->x, NULL, v0, err);
  if (st == RO_OK) ro_elastic_start(f->el, v0, f->v);
  ro_free(v0);
  return st;
}

/* The settings of the phase: railopt's own, quiet, within the problem's time limit. */
static ro_solver_settings feas_settings(const ro_solver_settings *s)
{
  ro_solver_settings q = ro_solver_settings_default();
  q.tol = FEAS_TOL, q.max_iter = FEAS_MAX_ITER, q.hessian = s->hessian;
  q.time_limit = s->time_limit, q.progress = 0;
  /* MUMPS's automatic ordering: AMD (the solve's choice) is 2x slower here, where each
   * bound's slacks are dense columns (docs/collocation.md 15.3, measured) */
  q.nopt = 1;
  snprintf(q.opt[0].key, sizeof q.opt[0].key, "mumps_pivot_order");
  snprintf(q.opt[0].value, sizeof q.opt[0].value, "7");
  return q;
}

/* Sum of |multiplier| times the bound's size over the rows of bound b: > 0 where the bound
 * is binding at the minimum (at most 1: the slack's stationarity). */
static double binding(const feas *f, ro_int b, const double *mg)
{
  const ro_nlp *B = ro_colloc_nlp(f->col);
  ro_int m = B->m, k = 0;
  double s = 0.0;
  for (ro_int r = 0; r < m; r++)
    if (f->group[r] >= 0) {
      if (f->group[r] == b) s += fabs(mg[r]) + fabs(mg[m + k]);
      k++;
    }
  return s * f->size[b];
}

/* One bound's part of the message. */
static int describe(const solve_ctx *c, const ro_feasibility *F, ro_int b, char *buf,
                    size_t len)
{
  const ro_bound_spec *B = &c->p->bounds[b];
  if (F->viol_lo[b] + F->viol_hi[b] > 0)
    return snprintf(buf, len, "; %s:%d: [constraints] %s = %g, %g needs %.4g more %s",
                    c->p->path, B->line, B->name, B->lo, B->hi,
                    fmax(F->viol_lo[b], F->viol_hi[b]),
                    F->viol_hi[b] >= F->viol_lo[b] ? "above hi" : "below lo");
  return snprintf(buf, len, "; %s:%d: [constraints] %s = %g, %g holds but is binding",
                  c->p->path, B->line, B->name, B->lo, B->hi);
}

/* The verdict from the minimum: each bound's violation (clearly positive ones only), the
 * conflict and its message. */
static void verdict(const solve_ctx *c, const feas *f, const double *mg, ro_feasibility *F)
{
  const ro_nlp *e = ro_elastic_nlp(f->el);
  ro_int n = e->n - 2 * c->p->nbounds, nb = c->p->nbounds;
  int part[RO_MAX_BOUNDS], any = 0;
  for (ro_int b = 0; b < nb; b++) {
    double lo = f->v[n + b], hi = f->v[n + nb + b];
    F->viol_lo[b] = lo > FEAS_REL * f->size[b] ? lo : 0.0;
    F->viol_hi[b] = hi > FEAS_REL * f->size[b] ? hi : 0.0;
    any |= F->viol_lo[b] + F->viol_hi[b] > 0;
  }
  for (ro_int b = 0; b < nb; b++)
    part[b] = F->viol_lo[b] + F->viol_hi[b] > 0 || binding(f, b, mg) > FEAS_REL;
  F->conflict = any;
  if (!any) return;
  size_t at = (size_t)snprintf(F->message, sizeof F->message,
                               "%s: the bounds of [constraints] cannot hold together "
                               "(feasibility phase, docs/collocation.md 15: least violation "
                               "over the curve on a %g m mesh)", c->p->path, F->h);
  for (ro_int b = 0; b < nb && at < sizeof F->message; b++)
    if (part[b]) at += (size_t)describe(c, F, b, F->message + at, sizeof F->message - at);
}

ro_status ro_solve_feasibility(solve_ctx *c, ro_design_result *res, ro_error *err)
{
  ro_feasibility *F = &res->feas;
  memset(F, 0, sizeof *F);
  F->status = RO_SOLVE_NOT_RUN;
  if (!c->p->feasibility || c->p->nbounds == 0 || c->warm) return RO_OK;
  feas f;
  memset(&f, 0, sizeof f);
  ro_status st = feas_nlp(c, res, &f, err);
  if (st != RO_OK || !f.el) {
    feas_free(&f);
    return st;
  }
  const ro_nlp *e = ro_elastic_nlp(f.el);
  ro_solver_settings s = feas_settings(c->solver);
  ro_solve_info info;
  double *mg = f.v + e->n;
  F->h = fmax(c->p->mesh.h_max, FEAS_H);
  st = ro_solver_solve(e, &s, f.v, mg, mg + e->m, mg + e->m + e->n, NULL, NULL, &info, err);
  F->ran = st == RO_OK;
  F->status = info.status, F->iterations = info.iterations, F->wall_s = info.t_total;
  if (st == RO_OK && (info.status == RO_SOLVE_CONVERGED || info.status == RO_SOLVE_ACCEPTABLE))
    verdict(c, &f, mg, F);
  ro_solve_info_clear(&info);
  feas_free(&f);
  return st;
}
