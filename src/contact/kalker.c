/* Kalker's linear creep coefficients C11, C22, C23 for elliptic contacts
 * (docs/contact.md section 3): Table E.3 of Kalker (1990) as in CONTACT's linrol
 * (PROFILES.md section 4); linear in g = min(a/b, b/a) between rows, 1/C quadratic in
 * nu through nu = 0, 0.25, 0.5.  Outside g in [0.1, 1] the end row is used. */
#include "contact/contact_impl.h"

#include <math.h>

#define KALKER_ROWS 19

/* Rows: a/b = 0.1 .. 1.0 (10 rows), then b/a = 0.9 .. 0.1; columns C11, C22, C23 at
 * nu = 0, 0.25, 0.5 (PROFILES.md section 4). */
static const double kt[KALKER_ROWS][9] = {
  {2.51, 3.31, 4.85, 2.51, 2.52, 2.53, 0.334, 0.473, 0.731},
  {2.59, 3.37, 4.81, 2.59, 2.63, 2.66, 0.483, 0.603, 0.809},
  {2.68, 3.44, 4.80, 2.68, 2.75, 2.81, 0.607, 0.715, 0.889},
  {2.78, 3.53, 4.82, 2.78, 2.88, 2.98, 0.720, 0.823, 0.977},
  {2.88, 3.62, 4.83, 2.88, 3.01, 3.14, 0.827, 0.929, 1.07},
  {2.98, 3.72, 4.91, 2.98, 3.14, 3.31, 0.930, 1.03, 1.18},
  {3.09, 3.81, 4.97, 3.09, 3.28, 3.48, 1.03, 1.14, 1.29},
  {3.19, 3.91, 5.05, 3.19, 3.41, 3.65, 1.13, 1.25, 1.40},
  {3.29, 4.01, 5.12, 3.29, 3.54, 3.82, 1.23, 1.36, 1.51},
  {3.40, 4.12, 5.20, 3.40, 3.67, 3.98, 1.33, 1.47, 1.63},
  {3.51, 4.22, 5.30, 3.51, 3.81, 4.16, 1.44, 1.59, 1.77},
  {3.65, 4.36, 5.42, 3.65, 3.99, 4.39, 1.58, 1.75, 1.94},
  {3.82, 4.54, 5.58, 3.82, 4.21, 4.67, 1.76, 1.95, 2.18},
  {4.06, 4.78, 5.80, 4.06, 4.50, 5.04, 2.01, 2.23, 2.50},
  {4.37, 5.10, 6.11, 4.37, 4.90, 5.56, 2.35, 2.62, 2.96},
  {4.84, 5.57, 6.57, 4.84, 5.48, 6.31, 2.88, 3.24, 3.70},
  {5.57, 6.34, 7.34, 5.57, 6.40, 7.51, 3.79, 4.32, 5.01},
  {6.96, 7.78, 8.82, 6.96, 8.14, 9.79, 5.72, 6.63, 7.89},
  {10.7, 11.7, 12.9, 10.7, 12.8, 16.0, 12.2, 14.6, 18.0},
};

/* Fractional row index of the ellipse a, b: 0 at a/b = 0.1, 9 at the circle, 18 at
 * b/a = 0.1. */
static double row_of(double a, double b)
{
  double r = a <= b ? 10 * a / b - 1 : 19 - 10 * b / a;
  return fmin(fmax(r, 0), KALKER_ROWS - 1);
}

void ro_kalker(double a, double b, double nu, double c[3])
{
  double r = row_of(a, b);
  int i = (int)floor(r);
  if (i >= KALKER_ROWS - 1) i = KALKER_ROWS - 2;
  double t = r - i;
  /* Lagrange weights of nu on the nodes 0, 0.25, 0.5 */
  double w[3] = {(nu - 0.25) * (nu - 0.5) / 0.125, -nu * (nu - 0.5) / 0.0625,
                 nu * (nu - 0.25) / 0.125};
  for (int k = 0; k < 3; k++) {
    double inv = 0;
    for (int j = 0; j < 3; j++)
      inv += w[j] / ((1 - t) * kt[i][3 * k + j] + t * kt[i + 1][3 * k + j]);
    c[k] = 1 / inv;
  }
}
