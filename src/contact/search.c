/* The rigid 2-D contact search (docs/contact.md section 2): for a lateral shift u, the
 * roll phi with which both wheels touch; each wheel's contact is the lowest vertical gap
 * between its profile and its rail's.  Each side is computed in its own frame (lateral
 * coordinate outward): the right side is the left one mirrored, with -u and -phi. */
#include "contact/contact_impl.h"

#include <math.h>

#define COARSE_STEP 0.25   /* wheel sampling for the global minimum, mm */
#define CAND_MARGIN 0.5    /* refine local minima within this of the lowest, mm */

/* Rail depth at track lateral Y (side frame): the rail coordinate y solving
 * Yc + y cd + z(y) sd = Y by Newton; returns the rail's height (up), HUGE_VAL outside. */
static double rail_height(const ro_side *sd, double Y, double *yr)
{
  double f[3], y = (Y - sd->Yc) / sd->cd;
  for (int it = 0; it < 30; it++) {
    if (ro_profile_eval(sd->r, y, f)) return -HUGE_VAL;
    double g = sd->Yc + y * sd->cd + f[0] * sd->sd - Y;
    if (fabs(g) < 1e-13) break;
    y -= g / (sd->cd + f[1] * sd->sd);
  }
  *yr = y;
  return y * sd->sd - f[0] * sd->cd;
}

/* Vertical gap at wheel coordinate s (axle at height 0, roll phi, shift u). */
static double gap_at(const ro_side *sd, double u, double c, double sn, double s)
{
  double f[3], yr;
  if (ro_profile_eval(sd->w, s, f)) return HUGE_VAL;
  double rho = sd->r0 + f[0];
  double Y = u + c * (sd->b + s) + sn * rho, Z = sn * (sd->b + s) - c * rho;
  double Zr = rail_height(sd, Y, &yr);
  return Zr == -HUGE_VAL ? HUGE_VAL : Z - Zr;
}

/* Brent's minimum (golden section with parabolic steps) of the gap on [lo, hi] to
 * 1e-10 mm in s; the minimiser in *s. */
static double brent(const ro_side *sd, double u, double c, double sn, double lo, double hi,
                    double *s)
{
  const double cg = 0.5 * (3 - sqrt(5.0)), tol = 1e-10;
  double x = lo + cg * (hi - lo), w = x, v = x, fx = gap_at(sd, u, c, sn, x), fw = fx, fv = fx;
  double d = 0, e = 0;
  for (int it = 0; it < 200; it++) {
    double m = 0.5 * (lo + hi);
    if (fabs(x - m) <= 2 * tol - 0.5 * (hi - lo)) break;
    double p = 0, q = 0, r = 0;
    if (fabs(e) > tol) {   /* parabola through x, w, v */
      r = (x - w) * (fx - fv), q = (x - v) * (fx - fw), p = (x - v) * q - (x - w) * r;
      q = 2 * (q - r);
      if (q > 0) p = -p;
      else q = -q;
      r = e, e = d;
    }
    if (fabs(p) < fabs(0.5 * q * r) && p > q * (lo - x) && p < q * (hi - x)) {
      d = p / q;
      if (x + d - lo < 2 * tol || hi - x - d < 2 * tol) d = x < m ? tol : -tol;
    } else {
      e = (x < m ? hi : lo) - x, d = cg * e;
    }
    double t = x + (fabs(d) >= tol ? d : d > 0 ? tol : -tol), ft = gap_at(sd, u, c, sn, t);
    if (ft <= fx) {
      if (t < x) hi = x;
      else lo = x;
      v = w, fv = fw, w = x, fw = fx, x = t, fx = ft;
    } else {
      if (t < x) lo = t;
      else hi = t;
      if (ft <= fw || w == x) v = w, fv = fw, w = t, fw = ft;
      else if (ft <= fv || v == x || v == w) v = t, fv = ft;
    }
  }
  *s = x;
  return fx;
}

/* Slope dg/ds of the gap at s (NaN where the wheel misses the rail): the wheel's
 * dZ/ds - the rail's dZ/dY times the wheel's dY/ds. */
static double gap_slope(const ro_side *sd, double u, double c, double sn, double s)
{
  double f[3], g[3], yr;
  if (ro_profile_eval(sd->w, s, f)) return NAN;
  double rho = sd->r0 + f[0], Y = u + c * (sd->b + s) + sn * rho;
  if (rail_height(sd, Y, &yr) == -HUGE_VAL || ro_profile_eval(sd->r, yr, g)) return NAN;
  double dZr = (sd->sd - g[1] * sd->cd) / (sd->cd + g[1] * sd->sd);
  return sn - c * f[1] - dZr * (c + sn * f[1]);
}

/* The minimum at x (from brent, known to about 1e-5 mm: the gap is flat there) sharpened
 * to a root of the slope by two secant steps; the new point is kept when it is within
 * 1e-3 mm and not higher than the gap at x by more than 1e-10 mm (the gap's rounding). */
static double polish(const ro_side *sd, double u, double c, double sn, double *x, double gx)
{
  double x0 = *x - 1e-4, x1 = *x + 1e-4;
  double d0 = gap_slope(sd, u, c, sn, x0), d1 = gap_slope(sd, u, c, sn, x1);
  for (int it = 0; it < 2 && d1 != d0 && isfinite(d0) && isfinite(d1); it++) {
    double x2 = x1 - d1 * (x1 - x0) / (d1 - d0);
    x0 = x1, d0 = d1, x1 = x2, d1 = gap_slope(sd, u, c, sn, x1);
  }
  double g1 = fabs(x1 - *x) < 1e-3 ? gap_at(sd, u, c, sn, x1) : HUGE_VAL;
  if (g1 <= gx + 1e-10) *x = x1, gx = g1;
  return gx;
}

/* Insert local minimum (x, g) into the sorted list of the RO_CAND_MAX lowest. */
static void keep(double *cand, double *cval, int *n, double x, double g)
{
  int k = *n;
  if (k == RO_CAND_MAX) {
    if (cval[k - 1] <= g) return;
    k--;
  } else {
    (*n)++;
  }
  while (k > 0 && cval[k - 1] > g) cand[k] = cand[k - 1], cval[k] = cval[k - 1], k--;
  cand[k] = x, cval[k] = g;
}

/* The lowest of the local minima near the wheel coordinates x[0..n-1] (each refined in
 * x +- COARSE_STEP, the refined coordinates back in x); its coordinate in *s. */
static double refine(const ro_side *sd, double u, double c, double sn, double *x, int n,
                     double *s)
{
  double best = HUGE_VAL;
  for (int k = 0; k < n; k++) {
    double gk = brent(sd, u, c, sn, fmax(x[k] - COARSE_STEP, sd->w->lo),
                      fmin(x[k] + COARSE_STEP, sd->w->hi), &x[k]);
    gk = polish(sd, u, c, sn, &x[k], gk);
    if (gk < best) best = gk, *s = x[k];
  }
  return best;
}

double ro_side_gap(const ro_side *sd, double u, double phi, double *s, ro_cands *cands)
{
  double c = cos(phi), sn = sin(phi);
  int nc = (int)floor((sd->w->hi - sd->w->lo) / COARSE_STEP), ncand = 0;
  double cand[RO_CAND_MAX], cval[RO_CAND_MAX], prev2 = HUGE_VAL, prev = HUGE_VAL;
  for (int i = 0; i <= nc + 1; i++) {
    double x = sd->w->lo + i * COARSE_STEP, g = i <= nc ? gap_at(sd, u, c, sn, x) : HUGE_VAL;
    if (prev < HUGE_VAL && prev <= prev2 && prev <= g)
      keep(cand, cval, &ncand, x - COARSE_STEP, prev);
    prev2 = prev, prev = g;
  }
  int n = 0;
  while (n < ncand && cval[n] <= cval[0] + CAND_MARGIN) n++;
  double best = refine(sd, u, c, sn, cand, n, s);
  if (cands) {
    cands->n = n;
    for (int k = 0; k < n; k++) cands->s[k] = cand[k];
  }
  return best;
}

double ro_side_gap_near(const ro_side *sd, double u, double phi, ro_cands *cands, double *s)
{
  return refine(sd, u, cos(phi), sin(phi), cands->s, cands->n, s);
}
