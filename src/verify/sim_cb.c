/* CVODES callbacks of the simulation: right-hand side, Jacobian (dense or KLU),
 * quadratures and root functions (docs/simulation.md sections 2-4). */
#include "sim_impl.h"

#include <math.h>
#include <string.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

int ro_sim_side(const sim_ctx *c, double s)
{
  return s < 0.5 * (c->lo + c->hi) ? 1 : -1;
}

/* Samples relative to the body's frame F(s): Psi(s + o) - Psi(s) and
 * Y(s + o) - Y(s) - o Psi(s) replace Psi and Y (model.h: models are invariant under
 * this change of reference direction).  This keeps the samples small, so that neither
 * the model's frame offsets nor dy/ds = dy/dx f + dy/dg dg/ds suffer cancellation
 * (docs/simulation.md section 3). */
static void rebase(const ro_model *m, double *g, double *dg)
{
  double P0 = g[RO_GS_PSI], Y0 = g[RO_GS_Y], k0 = g[RO_GS_K];
  for (ro_int j = 0; j < m->npos; j++) {
    double o = m->offsets[j], *q = g + j * RO_GS_N, *d = dg + j * RO_GS_N;
    d[RO_GS_Y] = q[RO_GS_PSI] - P0 - o * k0;   /* d/ds of Y(s+o) - Y(s) - o Psi(s) */
    d[RO_GS_PSI] = q[RO_GS_K] - k0;            /* d/ds of Psi(s+o) - Psi(s) */
  }
  ro_samples_rebase(m->offsets, m->npos, P0, Y0, g, 1);
}

void ro_sim_samples(sim_ctx *c, double s, int side)
{
  const ro_model *m = c->m;
  for (ro_int j = 0; j < m->npos; j++) {
    ro_geom *q = &c->geo[j];
    double *d = c->dg + j * RO_GS_N;
    ro_route_eval(c->r, s + m->offsets[j], side, q);
    ro_geom_samples(q, c->g + j * RO_GS_N);
    /* d/ds of the samples; k''' and phi_t''' are not available: 0, and the outputs
     * differentiated are checked not to depend on k'' and phi_t'' (sim.c) */
    d[RO_GS_K] = q->dk, d[RO_GS_DK] = q->ddk, d[RO_GS_DDK] = 0.0;
    d[RO_GS_PHI] = q->dphi, d[RO_GS_DPHI] = q->ddphi, d[RO_GS_DDPHI] = 0.0;
  }
  rebase(m, c->g, c->dg);
}

int ro_sim_checked_(sim_ctx *c, double s, int rc)
{
  if (rc == 0) return 0;
  if (!c->bad_eval) c->bad_eval = 1, c->bad_s = s;
  return (rc < 0 || ++c->nbad > RO_SIM_MAX_BAD) ? -1 : rc;
}

int ro_sim_finite_(const double *v, ro_int n)
{
  for (ro_int i = 0; i < n; i++)
    if (!isfinite(v[i])) return 0;
  return 1;
}

int ro_sim_rhs(double s, N_Vector x, N_Vector xdot, void *data)
{
  sim_ctx *c = data;
  const double *xs = N_VGetArrayPointer(x);
  if (!ro_sim_finite_(xs, c->m->nx)) return ro_sim_checked_(c, s, 1);
  ro_sim_samples(c, s, ro_sim_side(c, s));
  int rc = c->m->eval(c->m->data, s, xs, c->g, N_VGetArrayPointer(xdot), NULL, NULL, NULL,
                      NULL, NULL);
  return ro_sim_checked_(c, s, rc);
}

static int eval_fx(sim_ctx *c, double s, N_Vector x)
{
  const double *xs = N_VGetArrayPointer(x);
  if (!ro_sim_finite_(xs, c->m->nx)) return ro_sim_checked_(c, s, 1);
  ro_sim_samples(c, s, ro_sim_side(c, s));
  return ro_sim_checked_(c, s, c->m->eval(c->m->data, s, xs, c->g, NULL, NULL, c->fx, NULL, NULL,
                                  NULL));
}

int ro_sim_jac_dense(double s, N_Vector x, N_Vector fx, SUNMatrix J, void *data,
                     N_Vector t1, N_Vector t2, N_Vector t3)
{
  sim_ctx *c = data;
  (void)fx, (void)t1, (void)t2, (void)t3;
  int rc = eval_fx(c, s, x);
  if (rc) return rc;
  ro_int n = c->m->nx;  /* SUNDenseMatrix data are column-major with leading dim n */
  memcpy(SUNDenseMatrix_Data(J), c->fx, sizeof(double) * (size_t)n * (size_t)n);
  return 0;
}

int ro_sim_jac_klu(double s, N_Vector x, N_Vector fx, SUNMatrix J, void *data,
                   N_Vector t1, N_Vector t2, N_Vector t3)
{
  sim_ctx *c = data;
  (void)fx, (void)t1, (void)t2, (void)t3;
  int rc = eval_fx(c, s, x);
  if (rc) return rc;
  ro_int n = c->m->nx;
  const ro_csc *P = c->klu;  /* df/dx plus the diagonal (ro_csc_add_diag) */
  sunindextype *p = SUNSparseMatrix_IndexPointers(J), *ii = SUNSparseMatrix_IndexValues(J);
  double *v = SUNSparseMatrix_Data(J);
  for (ro_int col = 0; col <= n; col++) p[col] = P->p[col];
  for (ro_int k = 0; k < P->p[n]; k++) ii[k] = P->i[k];
  for (ro_int col = 0; col < n; col++)
    for (ro_int k = P->p[col]; k < P->p[col + 1]; k++) v[k] = c->fx[P->i[k] + n * col];
  return 0;
}

/* 1 if the cache holds at least what for (s, side, x). */
static int cached(const sim_ctx *c, double s, int side, const double *x, int what)
{
  const sim_cache *k = &c->cache;
  return k->what >= what && k->s == s && k->side == side &&
         memcmp(k->x, x, sizeof(double) * (size_t)c->m->nx) == 0;
}

static void cache_set(sim_ctx *c, double s, int side, const double *x, int what)
{
  sim_cache *k = &c->cache;
  k->what = what, k->s = s, k->side = side;
  memcpy(k->x, x, sizeof(double) * (size_t)c->m->nx);
}

/* yd = (dy/dx) f + (dy/dg) dg/ds (chain rule through the state and the geometry; the
 * fallback for a model without the dyds callback). */
static void chain_dyds(sim_ctx *c)
{
  const ro_model *m = c->m;
  for (ro_int r = 0; r < m->ny; r++) {
    double d = 0.0;
    for (ro_int k = 0; k < m->nx; k++) d += c->yx[r + m->ny * k] * c->f[k];
    for (ro_int k = 0; k < m->ng; k++) d += c->yg[r + m->ny * k] * c->dg[k];
    c->yd[r] = d;
  }
}

/* f, y and yd at (s, x) with the samples set: one tangent pass along f, f reused from
 * the cache's value pass at the same point. */
static int eval_dyds(sim_ctx *c, double s, const double *x, int have_f)
{
  const ro_model *m = c->m;
  if (m->dyds)
    return m->dyds(m->data, s, x, c->g, c->dg, have_f ? c->f : NULL, have_f ? NULL : c->f,
                   c->y, c->yd);
  int rc = m->eval(m->data, s, x, c->g, c->f, c->y, NULL, NULL, c->yx, c->yg);
  if (rc == 0) chain_dyds(c);
  return rc;
}

int ro_sim_outputs(sim_ctx *c, double s, const double *x, int side)
{
  if (cached(c, s, side, x, SIM_CACHE_FYD)) return 0;
  if (!ro_sim_finite_(x, c->m->nx)) return ro_sim_checked_(c, s, 1);
  int have_f = cached(c, s, side, x, SIM_CACHE_FY);
  c->cache.what = SIM_CACHE_NONE;
  ro_sim_samples(c, s, side);
  int rc = eval_dyds(c, s, x, have_f);
  if (rc == 0) cache_set(c, s, side, x, SIM_CACHE_FYD);
  return ro_sim_checked_(c, s, rc);
}

double ro_sim_dyds(const sim_ctx *c, ro_int r)
{
  return c->yd[r];
}

int ro_sim_quad(double s, N_Vector x, N_Vector q, void *data)
{
  sim_ctx *c = data;
  const double *xs = N_VGetArrayPointer(x);
  double *qd = N_VGetArrayPointer(q);
  int side = ro_sim_side(c, s);
  if (!cached(c, s, side, xs, SIM_CACHE_FY)) {
    if (!ro_sim_finite_(xs, c->m->nx)) return ro_sim_checked_(c, s, 1);
    c->cache.what = SIM_CACHE_NONE;
    ro_sim_samples(c, s, side);
    /* f too (no extra cost): the root functions at this point reuse it */
    int rc = c->m->eval(c->m->data, s, xs, c->g, c->f, c->y, NULL, NULL, NULL, NULL);
    if (rc) return ro_sim_checked_(c, s, rc);
    cache_set(c, s, side, xs, SIM_CACHE_FY);
  }
  for (ro_int k = 0; k < c->roots.nmean; k++) {
    double y = c->y[c->roots.mean[k]];
    qd[2 * k] = y, qd[2 * k + 1] = y * y;  /* int y ds, int y^2 ds */
  }
  return 0;
}

int ro_sim_root(double s, N_Vector x, double *gout, void *data)
{
  sim_ctx *c = data;
  const sim_roots *R = &c->roots;
  const sim_kinds *K = &c->kinds;
  int rc = ro_sim_outputs(c, s, N_VGetArrayPointer(x), ro_sim_side(c, s));
  if (rc) return rc < 0 ? rc : -1;  /* root functions cannot ask for a retry */
  for (ro_int k = 0; k < R->nmean; k++) gout[k] = c->y[R->mean[k]];
  for (ro_int j = K->first[RO_OUT_WHEEL_LOAD]; j < K->first[RO_OUT_WHEEL_LOAD + 1]; j++)
    gout[R->lift0 + j - K->first[RO_OUT_WHEEL_LOAD]] = c->y[K->idx[j]];
  for (int k = 0; k < R->next; k++) gout[R->ext0 + k] = ro_sim_dyds(c, R->ext[k]);
  /* an exact zero would stop CVODES ("root found at and very near t", RO_SIM_ROOT_ZERO) */
  for (int k = 0; k < R->n; k++)
    if (gout[k] == 0.0) gout[k] = RO_SIM_ROOT_ZERO;
  return 0;
}
