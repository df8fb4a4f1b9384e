/* The seed's five curvature types from the normalised curvature f(x) = R k (classify.h;
 * the rule and its thresholds: docs/study.md, "Classification of the curvature"). */
#include "railopt/classify.h"
#include "railopt/alloc.h"

#include <math.h>
#include <string.h>

enum { NG = RO_CLASS_GRID };

const char *ro_curv_type_name(ro_curv_type t)
{
  static const char *const names[] = {"none", "standard-like", "inflection", "linear",
                                      "convex", "concave"};
  return (t >= RO_CURV_NONE && t <= RO_CURV_CONCAVE) ? names[t] : "none";
}

/* Degree of the reference standard curve: the curve's own odd degree >= 5, else 9. */
static int ref_degree(const ro_curve *c)
{
  int n = c->degree;
  int poly = c->family == RO_FAM_POLY || c->family == RO_FAM_STANDARD;
  return (poly && n >= 5 && n % 2 == 1) ? n : 9;
}

/* Sample f and f'' of curve c at x_i = i / NG (the left limit at x = 1). */
static void sample(const ro_curve *c, double *f, double *ddf)
{
  for (int i = 0; i <= NG; i++) {
    ro_shape sh;
    ro_curve_shape(c, (double)i / NG, i == NG ? -1 : +1, &sh);
    f[i] = sh.f;
    if (ddf) ddf[i] = sh.ddf;
  }
}

/* Significant sign changes of v on the grid (docs/study.md): the sign-constant lobes
 * whose trapezoidal integral of |v| is below RO_CLASS_LOBE of the total are dropped,
 * adjacent lobes of one sign merged, and each change between the remaining lobes is
 * placed midway between them.  Returns the number of changes; *x_mid gets the change
 * closest to 1/2 (NaN if none). */
static int sign_changes(const double *v, double *x_mid)
{
  double total = 0.0;
  for (int i = 0; i < NG; i++) total += 0.5 * (fabs(v[i]) + fabs(v[i + 1])) / NG;
  int changes = 0, last_sign = 0;
  double last_end = 0.0, best = NAN;
  int i = 0;
  while (i < NG) {
    int sg = (v[i] + v[i + 1] >= 0.0) ? 1 : -1, j = i;
    double area = 0.0;
    while (j < NG && ((v[j] + v[j + 1] >= 0.0) ? 1 : -1) == sg) {
      area += 0.5 * (fabs(v[j]) + fabs(v[j + 1])) / NG;
      j++;
    }
    if (total > 0.0 && area >= RO_CLASS_LOBE * total) {
      if (last_sign && sg != last_sign) {
        double x = 0.5 * (last_end + (double)i / NG);
        changes++;
        if (isnan(best) || fabs(x - 0.5) < fabs(best - 0.5)) best = x;
      }
      last_sign = sg;
      last_end = (double)j / NG;
    }
    i = j;
  }
  *x_mid = best;
  return changes;
}

/* Deviations of g = f / f1 from the line and from the standard curve fs, scaled by D. */
static void deviations(const double *g, const double *fs, ro_curv_class *k)
{
  double D = 0.0, dl = 0.0, ds = 0.0, up = 0.0, dn = 0.0, num = 0.0, den = 0.0;
  for (int i = 0; i <= NG; i++) {
    double x = (double)i / NG, e = g[i] - x, es = fs[i] - x;
    D = fmax(D, fabs(es));
    dl = fmax(dl, fabs(e));
    ds = fmax(ds, fabs(g[i] - fs[i]));
    up = fmax(up, e);
    dn = fmax(dn, -e);
    num += e * es;    /* least squares g - x ~ alpha (fs - x) */
    den += es * es;
  }
  k->dev_line = dl / D, k->dev_std = ds / D;
  k->above = up / D, k->below = dn / D;
  k->alpha = num / den;
}

/* The rule of docs/study.md on the features. */
static ro_curv_type decide(const ro_curv_class *k)
{
  if (k->dev_line <= RO_CLASS_T_LINE) return RO_CURV_LINEAR;
  double lo = fmin(k->above, k->below), hi = fmax(k->above, k->below);
  if (lo <= RO_CLASS_T_SIDE * hi) return k->below > k->above ? RO_CURV_CONVEX : RO_CURV_CONCAVE;
  return k->dev_std <= RO_CLASS_T_STD ? RO_CURV_STANDARD : RO_CURV_INFLECTION;
}

/* Features and type of curve c; w holds 4 (NG + 1) doubles of work space. */
static ro_status classify(const ro_curve *c, double *w, ro_curv_class *out, ro_error *err)
{
  double *f = w, *ddf = w + (NG + 1), *fs = w + 2 * (NG + 1), *e = w + 3 * (NG + 1);
  ro_curve std;
  out->ref_degree = ref_degree(c);
  ro_status st = ro_curve_standard(out->ref_degree, &std, err);
  if (st != RO_OK) return st;
  sample(c, f, ddf);
  sample(&std, fs, NULL);
  out->f1 = f[NG];
  if (!isfinite(out->f1) || !(out->f1 > 0.0)) return RO_OK;  /* RO_CURV_NONE */
  for (int i = 0; i <= NG; i++) {
    f[i] /= out->f1;         /* g = f / f(1) */
    ddf[i] /= out->f1;
    e[i] = f[i] - (double)i / NG;
  }
  deviations(f, fs, out);
  double xe;
  out->changes_e = sign_changes(e, &xe);
  out->changes_ddf = sign_changes(ddf, &out->x_inflection);
  out->type = decide(out);
  return RO_OK;
}

ro_status ro_curve_classify(const ro_curve *c, ro_curv_class *out, ro_error *err)
{
  memset(out, 0, sizeof *out);
  out->x_inflection = NAN;
  ro_route probe = ro_route_make(1000.0, 0.1, 100.0, *c);
  ro_status st = ro_route_check(&probe, err);
  if (st != RO_OK) return st;
  double *w = ro_malloc(sizeof(double) * 4 * (NG + 1));
  if (!w) return ro_error_set(err, RO_ERR_NOMEM, "classify: out of memory");
  st = classify(c, w, out, err);
  ro_free(w);
  return st;
}
