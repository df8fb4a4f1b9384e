/* The spline family (docs/geometry.md, "Spline family"): the normalised curvature is a
 * cubic spline on the knots 0 = x_0 < ... < x_{N-1} = 1 in the B-spline basis of the
 * clamped knot vector t = (0,0,0,0, x_1, ..., x_{N-2}, 1,1,1,1):
 *   f(x) = sum_{b=1..N+1} A_b B_b(x),
 * B_0 (the only B-spline nonzero at x = 0) left out, so that f(0) = 0 by construction.
 * Values and derivatives by de Boor's recurrences (de Boor, A Practical Guide to
 * Splines, BSPLVB and the derivative formula, ch. X); the integrals F1 = int_0^x B_b,
 * F2 = int_0^x (x - s) B_b(s) ds by 3-point Gauss-Legendre per knot interval (exact for
 * their integrands of degree 3 and 4). */
#include "geometry/geometry_impl.h"

#include <math.h>
#include <string.h>

/** Smallest knot spacing accepted (fraction of l0). */
#define MIN_SPACING 1e-6

/* The clamped knot vector t[nknot + 6] of the curve. */
static void knot_vector(const ro_curve *c, double *t)
{
  ro_int n = c->nknot;
  for (int j = 0; j < 4; j++) t[j] = 0.0, t[n + 2 + j] = 1.0;
  for (ro_int j = 1; j + 1 < n; j++) t[3 + j] = c->knot[j];
}

/* Knot interval m (0..N-2) holding x: x_m <= x < x_{m+1}, the left one at an interior
 * knot for side < 0, the last one at x = 1, the end ones outside [0, 1]. */
static int interval(const ro_curve *c, double x, int side)
{
  int m = 0, last = (int)c->nknot - 2;
  while (m < last && (x > c->knot[m + 1] || (x == c->knot[m + 1] && side >= 0))) m++;
  return m;
}

/* tab[d][r] = B_{mu-d+r} of degree d at x, d = 0..3 (BSPLVB), t[mu] the interval's
 * left knot. */
static void bsplvb(const double *t, int mu, double x, double tab[4][4])
{
  double dr[4], dl[4];
  tab[0][0] = 1.0;
  for (int j = 1; j <= 3; j++) {
    dr[j] = t[mu + j] - x;
    dl[j] = x - t[mu + 1 - j];
    double saved = 0.0;
    for (int r = 0; r < j; r++) {
      double term = tab[j - 1][r] / (dr[r + 1] + dl[j - r]);
      tab[j][r] = saved + dr[r + 1] * term;
      saved = dl[j - r] * term;
    }
    tab[j][j] = saved;
  }
}

/* Derivative of order nd of B_b of degree d from the table:
 *   B_{b,d}' = d (B_{b,d-1}/(t_{b+d} - t_b) - B_{b+1,d-1}/(t_{b+d+1} - t_{b+1})). */
static double deriv(const double *t, int mu, double tab[4][4], int b, int d, int nd)
{
  if (nd == 0) {
    int r = b - (mu - d);
    return r >= 0 && r <= d ? tab[d][r] : 0.0;
  }
  double w0 = t[b + d] - t[b], w1 = t[b + d + 1] - t[b + 1], s = 0.0;
  if (w0 > 0.0) s += deriv(t, mu, tab, b, d - 1, nd - 1) / w0;
  if (w1 > 0.0) s -= deriv(t, mu, tab, b + 1, d - 1, nd - 1) / w1;
  return (double)d * s;
}

/* Add the integrals of every B-spline over [a, b] (a piece of [0, x] inside the knot
 * interval with left knot t[mu]) into sh[].F1 and sh[].F2. */
static void integrate(const double *t, int mu, double a, double b, double x, ro_int nb,
                      ro_shape *sh)
{
  static const double node[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
  static const double wt[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double h = 0.5 * (b - a), c = 0.5 * (a + b), tab[4][4];
  for (int g = 0; g < 3; g++) {
    double s = c + h * node[g], w = h * wt[g];
    bsplvb(t, mu, s, tab);
    for (int r = 0; r < 4; r++) {
      int i = mu - 3 + r - 1; /* coefficient index of B_{mu-3+r} */
      if (i < 0 || i >= nb) continue;
      sh[i].F1 += w * tab[3][r];
      sh[i].F2 += w * (x - s) * tab[3][r];
    }
  }
}

void ro_spline_basis_(const ro_curve *c, double x, int side, ro_shape *sh)
{
  double t[RO_MAX_KNOTS + 6], tab[4][4];
  ro_int nb = c->ncoef;
  knot_vector(c, t);
  memset(sh, 0, sizeof(ro_shape) * (size_t)nb);
  int m = interval(c, x, side), mu = m + 3;
  bsplvb(t, mu, x, tab);
  for (int b = mu - 3; b <= mu; b++) {
    if (b < 1) continue;
    ro_shape *s = sh + (b - 1);
    s->f = tab[3][b - mu + 3];
    s->df = deriv(t, mu, tab, b, 3, 1);
    s->ddf = deriv(t, mu, tab, b, 3, 2);
    s->dddf = deriv(t, mu, tab, b, 3, 3);
  }
  if (x == 1.0) /* exactly: only the last B-spline is nonzero at the end */
    for (ro_int i = 0; i < nb; i++) sh[i].f = i == nb - 1 ? 1.0 : 0.0;
  for (int j = 0; j < m; j++) integrate(t, j + 3, c->knot[j], c->knot[j + 1], x, nb, sh);
  integrate(t, mu, c->knot[m], x, x, nb, sh);
}

void ro_spline_shape_(const ro_curve *c, double x, int side, ro_shape *sh)
{
  ro_shape b[RO_MAX_COEF];
  ro_spline_basis_(c, x, side, b);
  memset(sh, 0, sizeof *sh);
  for (ro_int i = 0; i < c->ncoef; i++) {
    double a = c->A[i];
    sh->f += a * b[i].f, sh->df += a * b[i].df, sh->ddf += a * b[i].ddf;
    sh->dddf += a * b[i].dddf, sh->F1 += a * b[i].F1, sh->F2 += a * b[i].F2;
  }
}

ro_status ro_spline_check_knots_(ro_int n, const double *knots, ro_error *err)
{
  if (n < 2 || n > RO_MAX_KNOTS)
    return ro_error_set(err, RO_ERR_INPUT, "curve.knots: %d knots (allowed 2..%d)", (int)n,
                        RO_MAX_KNOTS);
  if (knots[0] != 0.0 || knots[n - 1] != 1.0)
    return ro_error_set(err, RO_ERR_INPUT, "curve.knots: the first knot is %g and the last "
                        "%g (allowed exactly 0 and 1, fractions of l0)", knots[0], knots[n - 1]);
  for (ro_int j = 1; j < n; j++)
    if (!(knots[j] - knots[j - 1] >= MIN_SPACING))
      return ro_error_set(err, RO_ERR_INPUT, "curve.knots: knot %d (%g) does not follow knot "
                          "%d (%g) by at least %g (allowed strictly increasing)", (int)j + 1,
                          knots[j], (int)j, knots[j - 1], MIN_SPACING);
  return RO_OK;
}

ro_status ro_curve_spline(ro_int nknot, const double *knots, ro_curve *c, ro_error *err)
{
  memset(c, 0, sizeof *c);
  c->family = RO_FAM_SPLINE;
  if (nknot < 2 || nknot > RO_MAX_KNOTS)
    return ro_error_set(err, RO_ERR_INPUT, "curve.knots: %d knots (allowed 2..%d)",
                        (int)nknot, RO_MAX_KNOTS);
  for (ro_int j = 0; j < nknot; j++)
    c->knot[j] = knots ? knots[j] : (j + 1 == nknot ? 1.0 : (double)j / (double)(nknot - 1));
  ro_status st = ro_spline_check_knots_(nknot, c->knot, err);
  if (st != RO_OK) return st;
  c->nknot = nknot;
  c->ncoef = nknot + 1;
  double t[RO_MAX_KNOTS + 6];
  knot_vector(c, t);
  for (ro_int i = 0; i < c->ncoef; i++) /* f = x: the Greville abscissae */
    c->A[i] = (t[i + 2] + t[i + 3] + t[i + 4]) / 3.0;
  c->A[c->ncoef - 1] = 1.0;
  return RO_OK;
}
