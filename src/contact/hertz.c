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

ro_status ro_hertz(double A, double B, double N, double E, double nu, double *a,
                   double *b)
{
  if (!(A > 0 && B > 0 && N > 0 && E > 0)) return RO_ERR_INPUT;
  double lo = 0, hi = 1 - 1e-15, ratio = fmax(A, B) / fmin(A, B), km, bm;
  /* bisection in e: the ratio bm / km grows from 1 (e = 0) to infinity (e -> 1) */
  for (int it = 0; it < 200 && hi - lo > 1e-15; it++) {
    double mid = 0.5 * (lo + hi);
    ke(mid, &km, &bm);
    if (bm / km < ratio) lo = mid;
    else hi = mid;
  }
  double e = 0.5 * (lo + hi), Es = E / (2 * (1 - nu * nu));
  ke(e, &km, &bm);
  double major = cbrt(3 * N * km / (2 * RO_PI * fmin(A, B) * Es));
  double minor = major * sqrt(1 - e * e);
  *a = A <= B ? major : minor;
  *b = A <= B ? minor : major;
  return RO_OK;
}
