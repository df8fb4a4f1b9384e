/* The objective's part of the Hessian of the Lagrangian (docs/collocation.md sections 5.2
 * and 7), kept apart from hess.c, which calls it through three hooks:
 *   - weights on each term's output: the multipliers of its objective rows, and the
 *     first-order weights of mean_square (2 w_t W y) and integral (w_t W);
 *   - for the interpolant of |y|, the objective's own block in the variables eta: per
 *     interval sum over the sign changes r of p of (h/L) 2 l(r) l(r)^T / |p'(r)|.
 * Triplets (lower triangle): the diagonal (eta_q, eta_q) of every objective point in
 * order, then per interval its pairs of distinct points (j > i): no duplicates, since two
 * intervals share at most one point. */
#include "colloc_impl.h"
#include "polyabs.h"

#include <string.h>

void ro_colloc_obj_weights(ro_colloc *c, double obj_factor, const double *lam)
{
  const ro_int ny = c->ocp->ny;
  for (int t = 0; t < c->nterm; t++) /* the worst case: its rows' multipliers (5.7) */
    c->tfac[t] = c->worst ? (c->ncomp ? 0.0 : lam[c->row_wc + t]) : obj_factor; /* 5.8: max_abs */
  for (ro_int m = 0; m < c->nq; m++)
    for (int t = 0; t < c->nterm; t++) {
      ro_int q = c->qpt[m];
      double *w = &c->wy[q * ny + c->tout[t]], y = c->buf[q].y[c->tout[t]];
      for (int r = 0; r < c->trows[t]; r++)
        *w += ro_colloc_obj_row_sign(c, t, r) * lam[ro_colloc_obj_row(c, m, t, r)];
      if (c->tkind[t] == RO_OBJ_MEAN_SQUARE) *w += c->tfac[t] * 2.0 * c->tl[t] * c->pt[q].w * y;
      if (c->tkind[t] == RO_OBJ_INTEGRAL) *w += c->tfac[t] * c->tl[t] * c->pt[q].w;
    }
}

static void put(ro_colloc *c, ro_int n, ro_int a, ro_int b)
{
  if (!c->hrow) return;
  c->hrow[n] = a > b ? a : b;
  c->hcol[n] = a > b ? b : a;
}

ro_int ro_colloc_obj_hess_walk(ro_colloc *c, ro_int n)
{
  const int np = c->sch->npts;
  c->hess_obj = n;
  if (!c->interp) return n;
  for (ro_int m = 0; m < c->nq; m++) /* with the interpolant every slack is an eta */
    for (int t = 0; t < c->nsv; t++, n++) put(c, n, c->pt[c->qpt[m]].sv + t, c->pt[c->qpt[m]].sv + t);
  for (int t = 0; t < c->nterm; t++)
    for (ro_int k = 0; ro_colloc_term_interp(c, t) && k < c->nint; k++)
      for (int j = 1; j < np; j++)
        for (int i = 0; i < j; i++, n++)
          put(c, n, c->pt[c->iv[k].pt[j]].sv + c->tsv[t], c->pt[c->iv[k].pt[i]].sv + c->tsv[t]);
  return n;
}

void ro_colloc_obj_hess(ro_colloc *c, const double *v, double obj_factor, double *val)
{
  const int np = c->sch->npts;
  (void)obj_factor; /* in the terms' factors c->tfac (ro_colloc_obj_weights) */
  if (!c->interp) return;
  ro_int nd = c->nq * c->nsv;
  double *diag = val + c->hess_obj, *off = diag + nd;
  double y[RO_SCHEME_MAXPTS], H[RO_SCHEME_MAXPTS * RO_SCHEME_MAXPTS];
  ro_int sv0 = c->pt[c->qpt[0]].sv; /* the eta variables are consecutive: by point, term */
  memset(diag, 0, sizeof(double) * (size_t)nd);
  for (int t = 0; t < c->nterm; t++)
    for (ro_int k = 0; ro_colloc_term_interp(c, t) && k < c->nint; k++) {
      const cinterval *I = &c->iv[k];
      double w = k == c->rest_iv ? 0.0 : c->tfac[t] * c->tl[t] * I->h; /* constant */
      ro_colloc_interval_y(c, I, t, v, y);
      ro_poly_huber_integral(c->lagM, np, y, c->tband[t], NULL, H);
      for (int j = 0; j < np; j++) diag[c->pt[I->pt[j]].sv + c->tsv[t] - sv0] += w * H[j * np + j];
      for (int j = 1; j < np; j++)
        for (int i = 0; i < j; i++) *off++ = w * H[j * np + i];
    }
}
