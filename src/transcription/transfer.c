/* Warm start of one transcription from the solution of another of the same OCP: a
 * refined mesh, a neighbouring mesh, or the other form of |y| (docs/collocation.md
 * section 14).
 *
 *   primal: the states of the old collocation polynomial (interp.c) at the new scheme
 *           points, its controls, the parameters; slacks and eta from the new outputs;
 *   duals:  defect rows interpolated linearly between interval midpoints, row by row
 *           for the same scheme (the rows that are O(h) scaled by the widths), else
 *           through the costate Lambda_k = -sum_r alpha_r0 lambda_{k,r} (the multipliers'
 *           sum that the node sees) spread over the new rows by the scheme's weights omega
 *           (the rows' multipliers to leading order in h); path rows from the nearest old
 *           point, scaled by the ratio of interval widths; eta rows exactly,
 *           -d objective / d eta; slack rows -W on the side y is on; the rest (bound
 *           multipliers, inequality rows without a transfer) on the central path mu / gap.
 */
#include "colloc_impl.h"
#include "railopt/alloc.h"

#include <math.h>
#include <string.h>

/* omega: sum_r alpha_rj omega_r = 0 at the interior points j, sum_r -alpha_r0 omega_r = 1
 * (trapezoidal 1; Hermite-Simpson 0, 1; Radau IIA 0, 0, 1).  Gaussian elimination. */
static void row_weights(const scheme_table *t, double *om)
{
  const int n = t->ndef;
  double A[RO_SCHEME_MAXDEF][RO_SCHEME_MAXDEF + 1];
  for (int e = 0; e < n; e++)
    for (int r = 0; r < n; r++) {
      int j = e + 1; /* interior points 1..npts-2, then the normalisation */
      A[e][r] = e < t->npts - 2 && j < t->npts - 1 ? t->alpha[r][j] : -t->alpha[r][0];
      A[e][n] = e == n - 1 ? 1.0 : 0.0;
    }
  for (int p = 0; p < n; p++) {
    int b = p;
    for (int e = p + 1; e < n; e++) if (fabs(A[e][p]) > fabs(A[b][p])) b = e;
    for (int r = 0; r <= n; r++) { double s = A[p][r]; A[p][r] = A[b][r]; A[b][r] = s; }
    for (int e = 0; e < n; e++) {
      if (e == p || A[p][p] == 0.0) continue;
      double f = A[e][p] / A[p][p];
      for (int r = 0; r <= n; r++) A[e][r] -= f * A[p][r];
    }
  }
  for (int r = 0; r < n; r++) om[r] = A[r][r] != 0.0 ? A[r][n] / A[r][r] : 0.0;
}

/* Multipliers of defect row r of interval k at s, linear between the interval midpoints of
 * c, into L[nx]; their interval width into *h. */
static void row_at(const ro_colloc *c, const double *mg, int r, double s, double *L, double *h)
{
  const ro_int nx = c->ocp->nx;
  ro_int k = ro_colloc_find_interval(c, s, 1);
  double mid = c->iv[k].s + 0.5 * c->iv[k].h;
  ro_int k2 = s < mid ? k - 1 : k + 1;
  const double *a = mg + c->iv[k].row + r * nx;
  memcpy(L, a, sizeof(double) * (size_t)nx);
  *h = c->iv[k].h;
  if (k2 < 0 || k2 >= c->nint) return;
  const double *b = mg + c->iv[k2].row + r * nx;
  double mid2 = c->iv[k2].s + 0.5 * c->iv[k2].h, t = (s - mid) / (mid2 - mid);
  for (ro_int i = 0; i < nx; i++) L[i] += t * (b[i] - a[i]);
  *h += t * (c->iv[k2].h - *h);
}

/* Lambda_k = -sum_r alpha_r0 lambda_r of the rows L[ndef * nx] of one interval. */
static void costate(const scheme_table *t, ro_int nx, const double *L, double *out)
{
  memset(out, 0, sizeof(double) * (size_t)nx);
  for (int r = 0; r < t->ndef; r++)
    for (ro_int i = 0; i < nx; i++) out[i] -= t->alpha[r][0] * L[r * nx + i];
}

/* Position t in [0, 1] of s in interval k. */
static double local_t(const ro_colloc *c, ro_int k, double s)
{
  double t = (s - c->iv[k].s) / c->iv[k].h;
  return fmin(1.0, fmax(0.0, t));
}

static void primal(const ro_colloc *c0, const double *v0, ro_colloc *c1, double *v1)
{
  const scheme_table *t = c1->sch;
  memset(v1, 0, sizeof(double) * (size_t)c1->nvar);
  memcpy(v1, v0, sizeof(double) * (size_t)c1->ocp->np);
  for (ro_int k = 0; k < c1->nint; k++) {
    const cinterval *I = &c1->iv[k];
    for (int j = 0; j < t->npts; j++) {
      double s = I->s + t->c[j] * I->h;
      ro_int k0 = ro_colloc_find_interval(c0, s, j == t->npts - 1 ? -1 : 1);
      ro_colloc_interp_x(c0, v0, k0, local_t(c0, k0, s), v1 + I->xv[j]);
    }
  }
  for (ro_int q = 0; c1->ocp->nu && q < c1->npt; q++) {
    ro_int k0 = ro_colloc_find_interval(c0, c1->pt[q].s, c1->pt[q].side);
    ro_colloc_interp_u(c0, v0, k0, local_t(c0, k0, c1->pt[q].s), v1 + c1->pt[q].uv);
  }
}

/* Same scheme: each row's multipliers interpolated, those of the rows that are O(h) to
 * leading order (omega_r = 0) scaled by the ratio of widths.  Another scheme: the old
 * costate spread by the new omega. */
static void defect_mults(const ro_colloc *c0, const double *mg0, ro_colloc *c1, double *mg1,
                         double *w)
{
  const ro_int nx = c1->ocp->nx;
  const int nd0 = c0->sch->ndef, same = c0->sch == c1->sch;
  double om[RO_SCHEME_MAXDEF], h0 = 1.0;
  row_weights(c1->sch, om);
  for (ro_int k = 0; k < c1->nint; k++) {
    const cinterval *I = &c1->iv[k];
    double s = I->s + 0.5 * I->h, *L = w, *lam = w + nd0 * nx;
    for (int r = 0; r < nd0; r++) row_at(c0, mg0, r, s, L + r * nx, &h0);
    costate(c0->sch, nx, L, lam);
    for (int r = 0; r < c1->sch->ndef; r++) {
      double f = same ? (om[r] != 0.0 ? 1.0 : I->h / h0) : om[r];
      const double *src = same ? L + r * nx : lam;
      for (ro_int i = 0; i < nx; i++) mg1[I->row + r * nx + i] = f * src[i];
    }
  }
}

/* Row of the old path bound on output k at point q, -1 if none (rows are in point order). */
static ro_int path_row(const ro_colloc *c, ro_int q, ro_int k)
{
  ro_int lo = 0, hi = c->n_path_rows;
  while (lo < hi) {
    ro_int mid = lo + (hi - lo) / 2;
    if (c->path_pt[mid] < q) lo = mid + 1;
    else hi = mid;
  }
  for (; lo < c->n_path_rows && c->path_pt[lo] == q; lo++)
    if (c->path_out[lo] == k) return lo;
  return -1;
}

static void path_mults(const ro_colloc *c0, const double *mg0, ro_colloc *c1, double *mg1)
{
  for (ro_int r = 0; r < c1->n_path_rows; r++) {
    const cpoint *P = &c1->pt[c1->path_pt[r]];
    ro_int k0 = ro_colloc_find_interval(c0, P->s, P->side), best = -1;
    ro_int k1 = ro_colloc_find_interval(c1, P->s, P->side);
    const cinterval *I = &c0->iv[k0];
    for (int j = 0; j < c0->sch->npts; j++)
      if (I->pt[j] >= 0 && (best < 0 || fabs(c0->pt[I->pt[j]].s - P->s) < fabs(c0->pt[best].s - P->s)))
        best = I->pt[j];
    ro_int r0 = best >= 0 ? path_row(c0, best, c1->path_out[r]) : -1;
    mg1[c1->row_path + r] = r0 >= 0 ? mg0[c0->row_path + r0] * c1->iv[k1].h / I->h : 0.0;
  }
}

/* Objective rows: eta rows exactly, slack rows on the active side, each term's scaled
 * by its worst-case row's multiplier (from's, or an equal share; section 5.7). */
static void obj_mults(const ro_colloc *c0, const double *mg0, ro_colloc *c1, const double *v1,
                      double *mg1, double *g)
{
  for (int r = 0; r < c1->ncomp; r++) /* composite rows (section 5.8): from's, or a share */
    mg1[c1->row_wc + r] = c0->ncomp == c1->ncomp ? mg0[c0->row_wc + r] : c1->worst ? 1.0 / c1->ncomp : 0.0;
  for (int t = 0; t < c1->nterm; t++) {
    double lam = 1.0;
    if (c1->worst && !c1->ncomp) {
      lam = c0->worst && c0->nterm == c1->nterm ? mg0[c0->row_wc + t] : 1.0 / c1->nterm;
      mg1[c1->row_wc + t] = lam;
    }
    int interp = ro_colloc_term_interp(c1, t);
    if (interp) memset(g, 0, sizeof(double) * (size_t)c1->nvar), ro_colloc_oterm_grad(c1, v1, t, g);
    for (ro_int m = 0; c1->trows[t] && m < c1->nq; m++) {
      ro_int q = c1->qpt[m], row = ro_colloc_obj_row(c1, m, t, 0);
      double y = c1->buf[q].y[c1->tout[t]];
      if (interp) mg1[row] = -lam * g[c1->pt[q].sv + c1->tsv[t]];
      else if (c1->tsv[t] >= 0) mg1[row + (y < 0)] = -lam * c1->tl[t] * c1->pt[q].w;
    }
  }
}

/* Multiplier on the central path mu / gap for a quantity x in [lo, hi] (Ipopt's sign:
 * < 0 at a lower bound). */
static double central(double x, double lo, double hi, double mu)
{
  double gl = x - lo, gu = hi - x;
  if (lo == hi || (!isfinite(lo) && !isfinite(hi))) return 0.0;
  if (isfinite(lo) && (!isfinite(hi) || gl <= gu)) return -mu / fmax(gl, 1e-12);
  return mu / fmax(gu, 1e-12);
}

/* Variable-bound multipliers and the inequality rows left without a transfer. */
static void central_path(ro_colloc *c1, const double *v1, double mu, double *mg1, double *ml,
                         double *mu1, double *w)
{
  ro_int n = c1->nvar, m = c1->ncon;
  double *xl = w, *xu = w + n, *gl = w + 2 * n, *gu = gl + m, *g = gu + m;
  ro_colloc_bounds_cb(c1, xl, xu, gl, gu);
  ro_colloc_g_cb(c1, v1, 1, g);
  for (ro_int j = 0; j < n; j++) {
    double z = central(v1[j], xl[j], xu[j], mu);
    ml[j] = z < 0 ? -z : 0.0;
    mu1[j] = z > 0 ? z : 0.0;
  }
  for (ro_int i = 0; i < m; i++)
    if (gl[i] < gu[i] && mg1[i] == 0.0) mg1[i] = central(g[i], gl[i], gu[i], mu);
}

ro_status ro_colloc_warm_start(ro_colloc *from, const double *v0, const double *mg0,
                               ro_colloc *to, double mu, double *v, double *mg, double *ml,
                               double *mu1, ro_error *err)
{
  const ro_ocp *a = from->ocp, *b = to->ocp;
  if (a->nx != b->nx || a->nu != b->nu || a->np != b->np)
    return ro_error_set(err, RO_ERR_INPUT, "warm start: the transcriptions are of different problems");
  if (ro_colloc_eval_points(from, v0, 0))
    return ro_error_set(err, RO_ERR_NUMERIC, "warm start: the old solution cannot be evaluated (code %d)", from->eval_error);
  size_t nw = (size_t)(2 * to->nvar + 3 * to->ncon + (RO_SCHEME_MAXDEF + 1) * b->nx + 1);
  double *w = ro_malloc(sizeof(double) * (nw > (size_t)to->nvar ? nw : (size_t)to->nvar + 1));
  if (!w) return ro_error_set(err, RO_ERR_NOMEM, "warm start: out of memory");
  primal(from, v0, to, v);
  int bad = ro_colloc_eval_points(to, v, 0);
  memset(mg, 0, sizeof(double) * (size_t)to->ncon);
  if (!bad) {
    ro_colloc_set_slacks(to, v, 1e-6);
    defect_mults(from, mg0, to, mg, w);
    path_mults(from, mg0, to, mg);
    for (ro_int r = 0; r < to->n_end_rows && r < from->n_end_rows; r++)
      mg[to->row_end + r] = mg0[from->row_end + r];
    obj_mults(from, mg0, to, v, mg, w);
  }
  if (!bad) central_path(to, v, mu, mg, ml, mu1, w);
  ro_free(w);
  if (bad)
    return ro_error_set(err, RO_ERR_NUMERIC, "warm start: the new mesh cannot be evaluated at the interpolated solution (code %d)", to->eval_error);
  return RO_OK;
}

void ro_scheme_sizes(ro_scheme s, int *npts, int *ndef)
{
  const scheme_table *t = ro_scheme_table(s);
  *npts = t ? t->npts : 0;
  *ndef = t ? t->ndef : 0;
}

void ro_colloc_export(const ro_colloc *c, const double *v, const double *mg, double *X,
                      double *L)
{
  const ro_int nx = c->ocp->nx;
  const int np = c->sch->npts;
  for (ro_int k = 0; X && k < c->nint; k++)
    for (int j = 0; j < np; j++)
      memcpy(X + (k * np + j) * nx, v + c->iv[k].xv[j], sizeof(double) * (size_t)nx);
  if (L && mg) memcpy(L, mg, sizeof(double) * (size_t)c->n_def_rows);
}

ro_status ro_colloc_import(ro_colloc *c, const double *p, const double *X, const double *L,
                           double *v, double *mg, ro_error *err)
{
  const ro_int nx = c->ocp->nx;
  const int np = c->sch->npts;
  memset(v, 0, sizeof(double) * (size_t)c->nvar);
  memcpy(v, p, sizeof(double) * (size_t)c->ocp->np);
  for (ro_int k = 0; k < c->nint; k++)
    for (int j = 0; j < np; j++)
      memcpy(v + c->iv[k].xv[j], X + (k * np + j) * nx, sizeof(double) * (size_t)nx);
  if (ro_colloc_eval_points(c, v, 0))
    return ro_error_set(err, RO_ERR_NUMERIC, "warm start: the stored solution cannot be evaluated (code %d)", c->eval_error);
  ro_colloc_set_slacks(c, v, 1e-6);
  memset(mg, 0, sizeof(double) * (size_t)c->ncon);
  if (L) memcpy(mg, L, sizeof(double) * (size_t)c->n_def_rows);
  return RO_OK;
}
