/* Curve families: names, construction, validation, peak slope (docs/geometry.md). */
#include "geometry/geometry_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const family_names[RO_FAM_COUNT] = {
    "polynomial", "parabola", "standard", "bloss",
    "cosine",     "sine",     "helmert",  "viennese", "spline",
};

const char *ro_family_name(ro_family f)
{
  return (f >= 0 && f < RO_FAM_COUNT) ? family_names[f] : NULL;
}

int ro_family_from_name(const char *name)
{
  if (!name) return -1;
  for (int f = 0; f < RO_FAM_COUNT; f++)
    if (strcmp(name, family_names[f]) == 0) return f;
  return -1;
}

static ro_status check_degree(ro_family fam, int degree, ro_error *err)
{
  int odd = fam == RO_FAM_STANDARD;
  if (degree < 3 || degree > RO_MAX_DEGREE || (odd && degree % 2 == 0))
    return ro_error_set(err, RO_ERR_INPUT,
                        "curve.degree: %d is out of range (allowed %s3..%d)", degree,
                        odd ? "odd " : "", RO_MAX_DEGREE);
  return RO_OK;
}

static ro_status check_hcg(double h_cg, ro_error *err)
{
  if (!(h_cg >= 0.0 && h_cg <= RO_HCG_MAX))
    return ro_error_set(err, RO_ERR_INPUT,
                        "curve.h_cg: %g is out of range (allowed [0, %g] m)", h_cg,
                        RO_HCG_MAX);
  return RO_OK;
}

ro_status ro_curve_init(ro_curve *c, ro_family family, int degree, double h_cg,
                        ro_error *err)
{
  memset(c, 0, sizeof *c);
  c->family = family;
  if (family < 0 || family >= RO_FAM_COUNT)
    return ro_error_set(err, RO_ERR_INPUT, "curve.family: %d is not a family (allowed 0..%d)",
                        (int)family, RO_FAM_COUNT - 1);
  if (family == RO_FAM_POLY) return ro_curve_parabola(degree, c, err);
  if (family == RO_FAM_SPLINE)
    return ro_error_set(err, RO_ERR_INPUT, "curve.family: spline: build it with "
                        "ro_curve_spline (knots)");
  if (family == RO_FAM_STANDARD) {
    ro_status st = check_degree(family, degree, err);
    if (st != RO_OK) return st;
    c->degree = degree;
    return ro_standard_coeffs_(degree, c->A, err);
  }
  if (family == RO_FAM_VIENNESE) {
    ro_status st = check_hcg(h_cg, err);
    if (st != RO_OK) return st;
    c->h_cg = h_cg;
  }
  return RO_OK;
}

/* A STANDARD curve must carry exactly the generated coefficients. */
static ro_status check_standard(const ro_curve *c, ro_error *err)
{
  double A[RO_MAX_COEF];
  ro_status st = ro_standard_coeffs_(c->degree, A, err);
  if (st != RO_OK) return st;
  for (int i = 0; i < c->degree - 2; i++)
    if (!(fabs(c->A[i] - A[i]) <= 1e-14 * fmax(1.0, fabs(A[i]))))
      return ro_error_set(err, RO_ERR_INPUT,
                          "curve.A%d: %.17g differs from the standard curve's %.17g "
                          "(build the curve with ro_curve_init)", i + 3, c->A[i], A[i]);
  return RO_OK;
}

static ro_status check_poly(const ro_curve *c, ro_error *err)
{
  if (c->ncoef != c->degree - 2)
    return ro_error_set(err, RO_ERR_INPUT, "curve.ncoef: %d does not match degree %d "
                        "(allowed degree - 2 = %d)", (int)c->ncoef, c->degree, c->degree - 2);
  for (ro_int i = 0; i < c->ncoef; i++)
    if (!isfinite(c->A[i]))
      return ro_error_set(err, RO_ERR_INPUT, "curve.A%d: %g is not finite", (int)i + 3,
                          c->A[i]);
  return RO_OK;
}

static ro_status check_spline(const ro_curve *c, ro_error *err)
{
  ro_status st = ro_spline_check_knots_(c->nknot, c->knot, err);
  if (st != RO_OK) return st;
  if (c->ncoef != c->nknot + 1)
    return ro_error_set(err, RO_ERR_INPUT, "curve.ncoef: %d does not match %d knots "
                        "(allowed knots + 1 = %d)", (int)c->ncoef, (int)c->nknot,
                        (int)c->nknot + 1);
  for (ro_int i = 0; i < c->ncoef; i++)
    if (!isfinite(c->A[i]))
      return ro_error_set(err, RO_ERR_INPUT, "curve.c%d: %g is not finite", (int)i + 1,
                          c->A[i]);
  return RO_OK;
}

const char *ro_curve_coef_name(const ro_curve *c, ro_int i, char *buf, size_t len)
{
  int spline = c && c->family == RO_FAM_SPLINE;
  snprintf(buf, len, spline ? "c%d" : "A%d", (int)i + (spline ? 1 : 3));
  return buf;
}

int ro_curve_has_coeffs(const ro_curve *c)
{
  return (c->family == RO_FAM_POLY || c->family == RO_FAM_SPLINE) && c->ncoef > 0;
}

ro_status ro_curve_check_(const ro_curve *c, ro_error *err)
{
  if (c->family < 0 || c->family >= RO_FAM_COUNT)
    return ro_error_set(err, RO_ERR_INPUT, "curve.family: %d is not a family (allowed 0..%d)",
                        (int)c->family, RO_FAM_COUNT - 1);
  if (c->family == RO_FAM_POLY || c->family == RO_FAM_STANDARD) {
    ro_status st = check_degree(c->family, c->degree, err);
    if (st != RO_OK) return st;
  }
  if (c->family == RO_FAM_SPLINE) return check_spline(c, err);
  if (c->family != RO_FAM_POLY && c->ncoef != 0)
    return ro_error_set(err, RO_ERR_INPUT, "curve.ncoef: %d for the %s family (allowed 0: "
                        "only the polynomial family has free coefficients)", (int)c->ncoef,
                        ro_family_name(c->family));
  if (c->family == RO_FAM_POLY) return check_poly(c, err);
  if (c->family == RO_FAM_STANDARD) return check_standard(c, err);
  if (c->family == RO_FAM_VIENNESE) return check_hcg(c->h_cg, err);
  return RO_OK;
}

static double slope_at(const ro_curve *c, double x)
{
  ro_shape sh;
  ro_curve_shape(c, x, +1, &sh);
  return sh.df;
}

/* Golden-section search for the maximum of f' on [a, b]; returns the best value seen,
 * starting from fbest. */
static double golden_max(const ro_curve *c, double a, double b, double fbest)
{
  const double g = 0.6180339887498949;
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = slope_at(c, x1), f2 = slope_at(c, x2);
  while (b - a > 1e-13) {
    if (f1 >= f2) {
      b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = slope_at(c, x1);
    } else {
      a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = slope_at(c, x2);
    }
  }
  return fmax(fbest, fmax(f1, f2));
}

double ro_curve_peak_slope(const ro_curve *c)
{
  if (ro_curve_check_(c, NULL) != RO_OK) return NAN;
  enum { NGRID = 1024 };
  int best = 0;
  double fbest = slope_at(c, 0.0);
  for (int i = 1; i <= NGRID; i++) {
    double v = slope_at(c, (double)i / NGRID);
    if (v > fbest) fbest = v, best = i;
  }
  double a = (double)(best > 0 ? best - 1 : 0) / NGRID;
  double b = (double)(best < NGRID ? best + 1 : NGRID) / NGRID;
  return golden_max(c, a, b, fbest);
}
