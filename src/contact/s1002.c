/* The S1002 wheel profile, analytic in eight sections A..H (docs/contact.md section 1.1;
 * coefficients of PROFILES.md section 1, the DLR/Netter routine).  F(S) is the radius
 * increase over the taping-line radius, S the lateral coordinate from the taping line,
 * positive away from the flange. */
#include "contact/contact_impl.h"

#include <math.h>

/* Section B: AB - BB S + CB S^2 - DB S^3 + EB S^4 - FB S^5 + GB S^6 - HB S^7 + IB S^8. */
static const double cb[9] = {0.0, -3.358537058e-02, 1.565681624e-03, -2.810427944e-05,
                             5.844240864e-08, -1.562379023e-08, 5.309217349e-15,
                             -5.957839843e-12, 2.646656573e-13};
/* Section C: -(AC + BC S + ... + HC S^7). */
static const double cc[8] = {-4.320221063e+03, -1.038384026e+03, -1.065501873e+02,
                             -6.051367875, -2.054332446e-01, -4.169739389e-03,
                             -4.687195829e-05, -2.252755540e-07};

/* A polynomial sum c[k] S^k and its two derivatives. */
static void poly(const double *c, int n, double S, double f[3])
{
  f[0] = f[1] = f[2] = 0;
  for (int k = n - 1; k >= 0; k--) {
    f[2] = f[2] * S + 2 * f[1];
    f[1] = f[1] * S + f[0];
    f[0] = f[0] * S + c[k];
  }
}

/* A + sg sqrt(R^2 - (S + C)^2) and its two derivatives. */
static void arc(double A, double R, double C, double sg, double S, double f[3])
{
  double w = S + C, q = sqrt(fmax(R * R - w * w, 1e-300));
  f[0] = A + sg * q;
  f[1] = -sg * w / q;
  f[2] = -sg * R * R / (q * q * q);
}

void ro_s1002_eval(double S, double f[3])
{
  if (S >= 32.15796) {
    f[0] = 1.364323640 - 0.066666667 * S, f[1] = -0.066666667, f[2] = 0;
  } else if (S >= -26.0) {
    poly(cb, 9, S, f);
  } else if (S >= -35.0) {
    poly(cc, 8, S, f);
  } else if (S >= -38.426669071) {
    arc(16.446, 13.0, 26.210665, -1, S, f);
  } else if (S >= -39.764473993) {
    f[0] = -93.576667419 - 2.747477419 * S, f[1] = -2.747477419, f[2] = 0;
  } else if (S >= -49.662510381) {
    arc(8.834924130, 20.0, 58.558326413, 1, S, f);
  } else if (S >= -62.764705882) {
    arc(16.0, 12.0, 55.0, 1, S, f);
  } else {
    arc(9.519259302, 20.5, 49.5, 1, S, f);
  }
}

void ro_profile_s1002(ro_profile *p)
{
  *p = (ro_profile){.kind = RO_PROFILE_S1002, .lo = -70.0, .hi = 60.0};
}
