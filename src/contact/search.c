/* The rigid 2-D contact search (docs/contact.md section 2): for a lateral shift u, the
 * roll phi with which both wheels touch; each wheel's contact is the lowest vertical gap
 * between its profile and its rail's.  Each side is computed in its own frame (lateral
 * coordinate outward): the right side is the left one mirrored, with -u and -phi. */
#include "contact/contact_impl.h"

#include <math.h>

#define COARSE_STEP 0.25   /* wheel sampling for the global minimum, mm */
#define CAND_MAX 4         /* local minima refined */
#define CAND_MARGIN 0.5    /* refine local minima within this of the lowest, mm */

/* Rail depth at track lateral Y (side frame): the rail coordinate y solving
 * Yc + y cd + z(y) sd = Y by Newton; returns the rail's height (up), HUGE_VAL outside. */
static double rail_height(const ro_side *sd, double Y, double *yr)
{
  double f[3], y = (Y - sd->Yc) / sd->cd;
  for (int it = 0; it < 30; it++) {
    if (ro_profile_eval(sd->r, y, f)) return -HUGE_VAL;
    double g = sd->Yc + y * sd->cd + f[0] * sd->sd - Y, dy = g / (sd->cd + f[1] * sd->sd);
    y -= dy;
    if (fabs(dy) < 1e-13) break;
  }
  if (ro_profile_eval(sd->r, y, f)) return -HUGE_VAL;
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

/* Golden-section minimum of the gap on [lo, hi]; the minimiser in *s. */
static double golden(const ro_side *sd, double u, double c, double sn, double lo,
                     double hi, double *s)
{
  const double g = 0.5 * (sqrt(5.0) - 1);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = gap_at(sd, u, c, sn, x1), f2 = gap_at(sd, u, c, sn, x2);
  while (hi - lo > 1e-10) {
    if (f1 <= f2) hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = gap_at(sd, u, c, sn, x1);
    else lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = gap_at(sd, u, c, sn, x2);
  }
  *s = f1 <= f2 ? x1 : x2;
  return fmin(f1, f2);
}

/* Insert local minimum (x, g) into the sorted list of the CAND_MAX lowest. */
static void keep(double *cand, double *cval, int *n, double x, double g)
{
  int k = *n;
  if (k == CAND_MAX) {
    if (cval[k - 1] <= g) return;
    k--;
  } else {
    (*n)++;
  }
  while (k > 0 && cval[k - 1] > g) cand[k] = cand[k - 1], cval[k] = cval[k - 1], k--;
  cand[k] = x, cval[k] = g;
}

double ro_side_gap(const ro_side *sd, double u, double phi, double *s)
{
  double c = cos(phi), sn = sin(phi), best = HUGE_VAL;
  int nc = (int)floor((sd->w->hi - sd->w->lo) / COARSE_STEP), ncand = 0;
  double cand[CAND_MAX], cval[CAND_MAX], prev2 = HUGE_VAL, prev = HUGE_VAL;
  for (int i = 0; i <= nc + 1; i++) {
    double x = sd->w->lo + i * COARSE_STEP, g = i <= nc ? gap_at(sd, u, c, sn, x) : HUGE_VAL;
    if (prev < HUGE_VAL && prev <= prev2 && prev <= g)
      keep(cand, cval, &ncand, x - COARSE_STEP, prev);
    prev2 = prev, prev = g;
  }
  for (int k = 0; k < ncand && cval[k] <= cval[0] + CAND_MARGIN; k++) {
    double sk, gk = golden(sd, u, c, sn, fmax(cand[k] - COARSE_STEP, sd->w->lo),
                           fmin(cand[k] + COARSE_STEP, sd->w->hi), &sk);
    if (gk < best) best = gk, *s = sk;
  }
  return best;
}
