/* Initial guess: states and controls interpolated from a trajectory, slacks (or the
 * eta of the interpolant objective) made consistent (docs/collocation.md, "Initial guess"). */
#include "colloc_impl.h"

#include <math.h>
#include <string.h>

/* First index k with s[k] > t (strict = 1) or s[k] >= t (strict = 0). */
static ro_int bound(const double *s, ro_int n, double t, int strict)
{
  ro_int lo = 0, hi = n;
  while (lo < hi) {
    ro_int mid = lo + (hi - lo) / 2;
    if (strict ? s[mid] <= t : s[mid] < t) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

/* Linear interpolation of rows of x (n samples of width w) at t, constant outside.
 * A repeated sample value is a jump: side +1 takes the right value, -1 the left. */
static void interp(const double *s, ro_int n, const double *x, ro_int w, double t,
                   int side, double *out)
{
  ro_int lo = bound(s, n, t, 0), up = bound(s, n, t, 1), k = -1;
  if (lo < up) k = side > 0 ? up - 1 : lo;
  else if (lo == 0) k = 0;
  else if (lo == n) k = n - 1;
  if (k >= 0) {
    memcpy(out, x + (size_t)w * k, sizeof(double) * (size_t)w);
    return;
  }
  double a = (t - s[lo - 1]) / (s[lo] - s[lo - 1]);
  for (ro_int i = 0; i < w; i++)
    out[i] = (1 - a) * x[(size_t)w * (lo - 1) + i] + a * x[(size_t)w * lo + i];
}

void ro_colloc_set_slacks(ro_colloc *c, double *v, double rel_margin)
{
  const ro_ocp *o = c->ocp;
  for (int t = 0; t < c->nterm; t++) {
    double mt = rel_margin * o->y_scale[c->tout[t]], ymax = 0.0;
    for (ro_int m = 0; m < c->nq; m++) {
      ro_int q = c->qpt[m];
      double y = c->buf[q].y[c->tout[t]];
      if (!ro_colloc_off_window(c, t, q)) ymax = fmax(ymax, fabs(y));
      if (c->tsv[t] >= 0) v[c->pt[q].sv + c->tsv[t]] = c->interp ? y : fabs(y) + mt;
    }
    if (c->ttau[t] >= 0) v[c->ttau[t]] = fmax(ymax + mt, t < o->obj_nterm ? o->obj_tau_lo[t] : 0.0);
  }
  double zmax = 0.0; /* the worst case's bound above every term (section 5.7) */
  for (int t = 0; c->zeta >= 0 && t < c->n_wc_rows; t++) /* or every composite row (5.8) */
    zmax = fmax(zmax, (c->ncomp ? ro_colloc_comp_at(c, v, t) : ro_colloc_oterm_at(c, v, t)) *
                          (1.0 + rel_margin));
  if (c->zeta >= 0) v[c->zeta] = zmax;
}

ro_status ro_colloc_guess(ro_colloc *c, const double *p, ro_int n, const double *s,
                          const double *x, const double *u, double *v, ro_error *err)
{
  const ro_ocp *o = c->ocp;
  if (n < 1) return ro_error_set(err, RO_ERR_INPUT, "initial guess: empty trajectory");
  for (ro_int k = 1; k < n; k++)
    if (s[k] < s[k - 1])
      return ro_error_set(err, RO_ERR_INPUT, "initial guess: s decreases at sample %d", k);
  memset(v, 0, sizeof(double) * (size_t)c->nvar);
  if (o->np) memcpy(v, p, sizeof(double) * (size_t)o->np);
  for (ro_int k = 0; k < c->nint; k++) {
    const cinterval *I = &c->iv[k];
    for (int j = 0; j < c->sch->npts; j++) {
      int side = j == c->sch->npts - 1 ? -1 : 1;
      interp(s, n, x, o->nx, I->s + c->sch->c[j] * I->h, side, v + I->xv[j]);
    }
  }
  for (ro_int q = 0; u && o->nu && q < c->npt; q++)
    interp(s, n, u, o->nu, c->pt[q].s, c->pt[q].side, v + c->pt[q].uv);
  if (ro_colloc_eval_points(c, v, 0))
    return ro_error_set(err, RO_ERR_NUMERIC, "initial guess: the problem cannot be evaluated there (code %d)", c->eval_error);
  ro_colloc_set_slacks(c, v, 1e-3);
  return RO_OK;
}
