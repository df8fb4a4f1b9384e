/* Normalised shapes f(x) of the transition families with their derivatives and the
 * integrals F1 = int_0^x f, F2 = int_0^x F1 (docs/geometry.md, "Families"). */
#include "geometry/geometry_impl.h"

#include <math.h>

/* Differences of sin/cos from their leading Taylor terms, theta = t:
 *   s1 = t - sin t,  c1 = 1 - cos t,  c2 = t^2/2 - c1,  s2 = t^3/6 - s1.
 * For |t| < 2 they are summed as series (no cancellation near t = 0); beyond, directly
 * (then no term cancels by more than a factor of about 10). */
typedef struct trig_tails {
  double sn, cs, s1, c1, c2, s2;
} trig_tails;

/* Alternating Taylor tail sum_{j >= 0} (-1)^j t^(p+2j)/(p+2j)!, given its first term
 * term = t^p/p!; stops when a term no longer changes the sum. */
static double series(double t, double term, int p)
{
  double sum = 0.0, t2 = t * t;
  for (int j = p; j < p + 60; j += 2) {
    sum += term;
    if (fabs(term) <= 1e-18 * fabs(sum)) break;
    term *= -t2 / ((double)(j + 1) * (double)(j + 2));
  }
  return sum;
}

static void tails(double t, trig_tails *tt)
{
  if (fabs(t) < 2.0) {
    double t2 = t * t;
    tt->s1 = series(t, t * t2 / 6.0, 3);          /* t^3/3! - t^5/5! + ... */
    tt->c2 = series(t, t2 * t2 / 24.0, 4);        /* t^4/4! - t^6/6! + ... */
    tt->s2 = series(t, t * t2 * t2 / 120.0, 5);   /* t^5/5! - t^7/7! + ... */
    tt->c1 = t2 / 2.0 - tt->c2;
    tt->sn = t - tt->s1;
    tt->cs = 1.0 - tt->c1;
  } else {
    tt->sn = sin(t);
    tt->cs = cos(t);
    tt->s1 = t - tt->sn;
    tt->c1 = 1.0 - tt->cs;
    tt->c2 = t * t / 2.0 - tt->c1;
    tt->s2 = t * t * t / 6.0 - tt->s1;
  }
}

static void shape_parabola(double x, ro_shape *sh)
{
  sh->f = x;
  sh->df = 1.0;
  sh->ddf = 0.0;
  sh->dddf = 0.0;
  sh->F1 = x * x / 2.0;
  sh->F2 = x * x * x / 6.0;
}

static void shape_bloss(double x, ro_shape *sh)
{
  double x2 = x * x;
  sh->f = x2 * (3.0 - 2.0 * x);
  sh->df = 6.0 * x * (1.0 - x);
  sh->ddf = 6.0 - 12.0 * x;
  sh->dddf = -12.0;
  sh->F1 = x2 * x * (1.0 - x / 2.0);
  sh->F2 = x2 * x2 * (0.25 - x / 10.0);
}

/* f = (1 - cos(pi x))/2 (docs: cosine) */
static void shape_cosine(double x, ro_shape *sh)
{
  const double pi = RO_PI;
  trig_tails tt;
  tails(pi * x, &tt);
  sh->f = tt.c1 / 2.0;
  sh->df = pi / 2.0 * tt.sn;
  sh->ddf = pi * pi / 2.0 * tt.cs;
  sh->dddf = -pi * pi * pi / 2.0 * tt.sn;
  sh->F1 = tt.s1 / (2.0 * pi);
  sh->F2 = tt.c2 / (2.0 * pi * pi);
}

/* f = x - sin(2 pi x)/(2 pi) (docs: sine / Klein) */
static void shape_sine(double x, ro_shape *sh)
{
  const double tp = 2.0 * RO_PI;
  trig_tails tt;
  tails(tp * x, &tt);
  sh->f = tt.s1 / tp;
  sh->df = tt.c1;
  sh->ddf = tp * tt.sn;
  sh->dddf = tp * tp * tt.cs;
  sh->F1 = tt.c2 / (tp * tp);
  sh->F2 = tt.s2 / (tp * tp * tp);
}

/* Two quadratic parabolas joined at x = 1/2 (docs: Helmert) */
static void shape_helmert(double x, int side, ro_shape *sh)
{
  if (x < 0.5 || (x == 0.5 && side < 0)) {
    sh->f = 2.0 * x * x;
    sh->df = 4.0 * x;
    sh->ddf = 4.0;
    sh->F1 = 2.0 * x * x * x / 3.0;
    sh->F2 = x * x * x * x / 6.0;
  } else {
    double u = 1.0 - x, w = x - 0.5;
    sh->f = 1.0 - 2.0 * u * u;
    sh->df = 4.0 * u;
    sh->ddf = -4.0;
    sh->F1 = w + 2.0 * u * u * u / 3.0;
    sh->F2 = w * w / 2.0 - u * u * u * u / 6.0 + 1.0 / 48.0;
  }
  sh->dddf = 0.0;
}

void ro_viennese_base_(double x, double *d, double *I)
{
  /* P = x^4 (35 - 84 x + 70 x^2 - 20 x^3): IFC 4.3 IfcAlignmentHorizontalSegmentTypeEnum */
  double x2 = x * x, x3 = x2 * x;
  d[0] = x2 * x2 * (35.0 + x * (-84.0 + x * (70.0 - 20.0 * x)));
  d[1] = x3 * (140.0 + x * (-420.0 + x * (420.0 - 140.0 * x)));
  d[2] = x2 * (420.0 + x * (-1680.0 + x * (2100.0 - 840.0 * x)));
  d[3] = x * (840.0 + x * (-5040.0 + x * (8400.0 - 4200.0 * x)));
  d[4] = 840.0 + x * (-10080.0 + x * (25200.0 - 16800.0 * x));
  d[5] = -10080.0 + x * (50400.0 - 50400.0 * x);
  d[6] = 50400.0 - 100800.0 * x;
  I[0] = x3 * x2 * (7.0 + x * (-14.0 + x * (10.0 - 2.5 * x)));
  I[1] = x3 * x3 * (7.0 / 6.0 + x * (-2.0 + x * (1.25 - 5.0 / 18.0 * x)));
}

static void shape_viennese(double x, ro_shape *sh)
{
  double d[7], I[2];
  ro_viennese_base_(x, d, I);
  sh->f = d[0];
  sh->df = d[1];
  sh->ddf = d[2];
  sh->dddf = d[3];
  sh->F1 = I[0];
  sh->F2 = I[1];
}

void ro_curve_shape(const ro_curve *c, double x, int side, ro_shape *sh)
{
  switch (c->family) {
  case RO_FAM_POLY: ro_poly_shape_(c->A, c->ncoef, x, sh); return;
  case RO_FAM_STANDARD: ro_poly_shape_(c->A, c->degree - 2, x, sh); return;
  case RO_FAM_PARABOLA: shape_parabola(x, sh); return;
  case RO_FAM_BLOSS: shape_bloss(x, sh); return;
  case RO_FAM_COSINE: shape_cosine(x, sh); return;
  case RO_FAM_SINE: shape_sine(x, sh); return;
  case RO_FAM_HELMERT: shape_helmert(x, side, sh); return;
  case RO_FAM_VIENNESE: shape_viennese(x, sh); return;
  case RO_FAM_SPLINE: ro_spline_shape_(c, x, side, sh); return;
  case RO_FAM_COUNT: break;
  }
  sh->f = sh->df = sh->ddf = sh->dddf = sh->F1 = sh->F2 = NAN;
}
