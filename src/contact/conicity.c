/* Equivalent conicity by harmonic linearisation (docs/contact.md section 4):
 * lambda_e(A) = 1 / (2 pi A) * integral over t in [0, 2 pi] of dr(A sin t) sin t dt,
 * the principle of EN 15302 (not its procedure); dr interpolated linearly in the table,
 * the integral by the midpoint rule on CONICITY_NT points (periodic: spectrally accurate
 * for smooth dr; first order at the table's kinks). */
#include "contact/contact_impl.h"

#include <math.h>

#define CONICITY_NT 4096

double ro_conicity(const ro_contact_table *t, double A)
{
  if (t->n < 2 || !(A > 0) || t->row[0].u > -A + 1e-9 || t->row[t->n - 1].u < A - 1e-9)
    return NAN;
  double sum = 0, h = 2 * RO_PI / CONICITY_NT;
  for (int k = 0; k < CONICITY_NT; k++) {
    double st = sin((k + 0.5) * h);
    sum += ro_contact_dr(t, A * st) * st;
  }
  return sum * h / (2 * RO_PI * A);
}
