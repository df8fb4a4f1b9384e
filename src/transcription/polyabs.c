/* Exact integral of |p| over [0, 1] for the interpolating polynomial p of an interval,
 * its gradient in the node values and the root terms of its Hessian
 * (docs/collocation.md section 5.2). */
#include "polyabs.h"

#include <float.h>
#include <math.h>
#include <string.h>

void ro_poly_lagrange(const double *c, int n, double *M)
{
  for (int j = 0; j < n; j++) {
    double *m = M + j * n, den = 1.0;
    memset(m, 0, sizeof(double) * (size_t)n);
    m[0] = 1.0;
    int deg = 0;
    for (int i = 0; i < n; i++) {
      if (i == j) continue;
      for (int d = ++deg; d >= 0; d--) /* m *= (t - c_i) */
        m[d] = (d > 0 ? m[d - 1] : 0.0) - c[i] * m[d];
      den *= c[j] - c[i];
    }
    for (int d = 0; d < n; d++) m[d] /= den;
  }
}

double ro_poly_eval(const double *a, int n, double t)
{
  double s = 0.0;
  for (int d = n - 1; d >= 0; d--) s = s * t + a[d];
  return s;
}

/* Antiderivative P(t) = sum a_d t^(d+1) / (d+1). */
static double antider(const double *a, int n, double t)
{
  double s = 0.0;
  for (int d = n - 1; d >= 0; d--) s = s * t + a[d] / (d + 1);
  return s * t;
}

double ro_poly_integral(const double *a, int n, double u, double v)
{
  return antider(a, n, v) - antider(a, n, u);
}

/* The root of p in (u, v) where p(u), p(v) have opposite signs and p is monotone. */
static double bisect(const double *a, int n, double u, double v, double pu)
{
  for (int it = 0; it < 200 && v - u > 2.0 * DBL_EPSILON * fmax(1.0, fabs(u)); it++) {
    double m = 0.5 * (u + v), pm = ro_poly_eval(a, n, m);
    if (pm == 0.0) return m;
    if ((pm < 0) == (pu < 0)) u = m, pu = pm;
    else v = m;
  }
  return 0.5 * (u + v);
}

int ro_poly_sign_roots(const double *a, int n, double *r)
{
  while (n > 0 && a[n - 1] == 0.0) n--; /* true degree */
  if (n <= 1) return 0;
  double da[RO_POLY_MAXN], cut[RO_POLY_MAXN + 1];
  for (int d = 0; d + 1 < n; d++) da[d] = (d + 1) * a[d + 1];
  int nc = ro_poly_sign_roots(da, n - 1, cut + 1); /* extrema: p monotone between */
  cut[0] = 0.0, cut[nc + 1] = 1.0;
  int nr = 0;
  for (int k = 0; k <= nc; k++) {
    double pu = ro_poly_eval(a, n, cut[k]), pv = ro_poly_eval(a, n, cut[k + 1]);
    if ((pu < 0 && pv > 0) || (pu > 0 && pv < 0)) r[nr++] = bisect(a, n, cut[k], cut[k + 1], pu);
  }
  return nr;
}

/* H += f l(r) l(r)^T / |p'(r)|: a sign change at r moves with y (f = 2). */
static void root_term(const double *M, int n, const double *a, double r, double f, double *H)
{
  double da[RO_POLY_MAXN] = {0}, l[RO_POLY_MAXN];
  for (int d = 0; d + 1 < n; d++) da[d] = (d + 1) * a[d + 1];
  double dp = fabs(ro_poly_eval(da, n - 1, r));
  if (!(dp > 0)) return;
  for (int j = 0; j < n; j++) l[j] = ro_poly_eval(M + j * n, n, r);
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) H[j * n + i] += f * l[i] * l[j] / dp;
}

double ro_poly_abs_integral(const double *M, int n, const double *y, double *grad,
                            double *H)
{
  double a[RO_POLY_MAXN] = {0}, r[RO_POLY_MAXN + 1];
  for (int j = 0; j < n; j++)
    for (int d = 0; d < n; d++) a[d] += y[j] * M[j * n + d];
  int nr = ro_poly_sign_roots(a, n, r + 1);
  r[0] = 0.0, r[nr + 1] = 1.0;
  double A = 0.0;
  if (grad) memset(grad, 0, sizeof(double) * (size_t)n);
  if (H) memset(H, 0, sizeof(double) * (size_t)(n * n));
  for (int k = 0; k <= nr; k++) { /* sign-constant pieces */
    double val = ro_poly_integral(a, n, r[k], r[k + 1]), sg = (val > 0) - (val < 0);
    A += fabs(val);
    for (int j = 0; grad && j < n; j++) grad[j] += sg * ro_poly_integral(M + j * n, n, r[k], r[k + 1]);
  }
  if (!H) return A;
  for (int k = 1; k <= nr; k++) root_term(M, n, a, r[k], 2.0, H);
  double ymax = 0.0; /* a root at an end to rounding: the mean of the one-sided terms */
  for (int j = 0; j < n; j++) ymax = fmax(ymax, fabs(y[j]));
  for (int e = 0; e <= 1; e++)
    if (fabs(ro_poly_eval(a, n, e)) <= RO_POLY_END_ROOT * ymax) root_term(M, n, a, e, 1.0, H);
  return A;
}

/* Product c = a b of polynomials with na, nb coefficients (na + nb - 1 of c). */
static void poly_mul(const double *a, int na, const double *b, int nb, double *c)
{
  memset(c, 0, sizeof(double) * (size_t)(na + nb - 1));
  for (int i = 0; i < na; i++)
    for (int j = 0; j < nb; j++) c[i + j] += a[i] * b[j];
}

/* Integral of the Huber function phi(p) on one piece [u, v] that lies in the band
 * |p| <= delta (band = 1) or outside it with sign sg (band = 0); gradient and Hessian
 * parts added. */
static double huber_piece(const double *M, int n, const double *a, double delta, double u,
                          double v, int band, double sg, double *grad, double *H)
{
  double pp[2 * RO_POLY_MAXN], pl[2 * RO_POLY_MAXN];
  if (!band) {
    for (int j = 0; grad && j < n; j++) grad[j] += sg * ro_poly_integral(M + j * n, n, u, v);
    return sg * ro_poly_integral(a, n, u, v);
  }
  poly_mul(a, n, a, n, pp);
  for (int j = 0; grad && j < n; j++) {
    poly_mul(a, n, M + j * n, n, pl);
    grad[j] += ro_poly_integral(pl, 2 * n - 1, u, v) / delta;
  }
  for (int j = 0; H && j < n; j++)
    for (int i = 0; i <= j; i++) {
      poly_mul(M + i * n, n, M + j * n, n, pl);
      double e = ro_poly_integral(pl, 2 * n - 1, u, v) / delta;
      H[j * n + i] += e;
      if (i != j) H[i * n + j] += e;
    }
  return ro_poly_integral(pp, 2 * n - 1, u, v) / (2.0 * delta) + 0.5 * delta * (v - u);
}

/* Sorted union of the sign changes of p - delta and p + delta in (0, 1), with 0 and 1. */
static int band_cuts(const double *a, int n, double delta, double *cut)
{
  double b[RO_POLY_MAXN], r1[RO_POLY_MAXN], r2[RO_POLY_MAXN];
  memcpy(b, a, sizeof(double) * (size_t)n);
  b[0] = a[0] - delta;
  int n1 = ro_poly_sign_roots(b, n, r1);
  b[0] = a[0] + delta;
  int n2 = ro_poly_sign_roots(b, n, r2), i = 0, j = 0, k = 1;
  cut[0] = 0.0;
  while (i < n1 || j < n2) cut[k++] = (j >= n2 || (i < n1 && r1[i] < r2[j])) ? r1[i++] : r2[j++];
  cut[k] = 1.0;
  return k;
}

double ro_poly_huber_integral(const double *M, int n, const double *y, double delta,
                              double *grad, double *H)
{
  if (!(delta > 0) || n > RO_POLY_MAXN / 2 + 1) return ro_poly_abs_integral(M, n, y, grad, H);
  double a[RO_POLY_MAXN] = {0}, cut[2 * RO_POLY_MAXN + 2], A = 0.0;
  for (int j = 0; j < n; j++)
    for (int d = 0; d < n; d++) a[d] += y[j] * M[j * n + d];
  if (grad) memset(grad, 0, sizeof(double) * (size_t)n);
  if (H) memset(H, 0, sizeof(double) * (size_t)(n * n));
  int np = band_cuts(a, n, delta, cut);
  for (int k = 0; k < np; k++) {
    double pm = ro_poly_eval(a, n, 0.5 * (cut[k] + cut[k + 1]));
    A += huber_piece(M, n, a, delta, cut[k], cut[k + 1], fabs(pm) <= delta, pm < 0 ? -1.0 : 1.0,
                     grad, H);
  }
  return A;
}
