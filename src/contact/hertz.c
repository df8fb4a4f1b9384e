/* Hertz's elliptic contact (docs/contact.md section 3; Johnson, Contact Mechanics, 1985,
 * eqs. 4.37-4.39): from the curvature sums A (rolling direction) and B (lateral), the
 * eccentricity e of the ellipse solves B'/A' = ((a/b)^2 E(e) - K(e)) / (K(e) - E(e))
 * with A' = min(A, B), B' = max(A, B) and (a/b)^2 = 1 / (1 - e^2); then
 * a^3 = 3 N (K - E) / (2 pi A' E* e^2), E* = E / (2 (1 - nu^2)), b = a sqrt(1 - e^2);
 * the major semi-axis a lies along the direction of the smaller curvature sum. */
#include "contact/contact_impl.h"

#include <math.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_sf_ellint.h>

/* (K - E) / e^2 and ((1/(1-e^2)) E - K) / e^2, with the series near e = 0. */
static void ke(double e, double *km, double *bm)
{
  double e2 = e * e;
  if (e < 1e-4) {
    *km = 0.25 * RO_PI * (1 + 0.375 * e2);
    *bm = 0.25 * RO_PI * (1 + 1.125 * e2);
    return;
  }
  gsl_sf_result K, E;
  gsl_sf_ellint_Kcomp_e(e, GSL_PREC_DOUBLE, &K);
  gsl_sf_ellint_Ecomp_e(e, GSL_PREC_DOUBLE, &E);
  *km = (K.val - E.val) / e2;
  *bm = (E.val / (1 - e2) - K.val) / e2;
}

/* bm / km - ratio at e: it grows from 1 - ratio (e = 0) to infinity (e -> 1). */
static double excess(double e, double ratio)
{
  double km, bm;
  ke(e, &km, &bm);
  return bm / km - ratio;
}

/* The eccentricity of the curvature ratio (>= 1) by Illinois regula falsi in e. */
static double eccentricity(double ratio)
{
  double lo = 0, hi = 1 - 1e-15, flo = excess(lo, ratio), fhi = excess(hi, ratio), e = lo;
  if (flo >= 0) return 0;
  for (int it = 0, side = 0; it < 200 && hi - lo > 1e-15; it++) {
    e = (lo * fhi - hi * flo) / (fhi - flo);
    double fe = excess(e, ratio);
    if (fabs(fe) <= 1e-14 * ratio) break;
    if (fe < 0) {
      lo = e, flo = fe;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else {
      hi = e, fhi = fe;
      if (side == 1) flo *= 0.5;
      side = 1;
    }
  }
  return e;
}

ro_status ro_hertz(double A, double B, double N, double E, double nu, double *a,
                   double *b)
{
  if (!(A > 0 && B > 0 && N > 0 && E > 0)) return RO_ERR_INPUT;
  double km, bm;
  double e = eccentricity(fmax(A, B) / fmin(A, B)), Es = E / (2 * (1 - nu * nu));
  ke(e, &km, &bm);
  double major = cbrt(3 * N * km / (2 * RO_PI * fmin(A, B) * Es));
  double minor = major * sqrt(1 - e * e);
  *a = A <= B ? major : minor;
  *b = A <= B ? minor : major;
  return RO_OK;
}
