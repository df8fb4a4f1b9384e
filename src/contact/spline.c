/* Profiles from CSV point tables as natural cubic splines (docs/contact.md section 1.3):
 * C2, so that the curvature Hertz needs is continuous; interpolating, because profile
 * point files are exact samples. */
#include "contact/contact_impl.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railopt/alloc.h"

void ro_spline_fit(ro_int n, const double *x, const double *f, double *m, double *c)
{
  /* Thomas algorithm on the tridiagonal system for the inner second derivatives;
   * natural ends m[0] = m[n-1] = 0; m holds the modified diagonal's rhs in place. */
  m[0] = m[n - 1] = 0;
  if (n < 3) return;
  c[0] = 0;
  for (ro_int i = 1; i < n - 1; i++) {
    double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
    double r = 6 * ((f[i + 1] - f[i]) / h1 - (f[i] - f[i - 1]) / h0);
    double d = 2 * (h0 + h1) - h0 * c[i - 1];
    c[i] = h1 / d;
    m[i] = (r - h0 * m[i - 1]) / d;
  }
  for (ro_int i = n - 2; i >= 1; i--) m[i] -= c[i] * m[i + 1];
}

void ro_spline_eval(const ro_profile *p, double x, double f[3])
{
  ro_int lo = 0, hi = p->n - 1;
  while (hi - lo > 1) {
    ro_int mid = (lo + hi) / 2;
    if (p->x[mid] <= x) lo = mid;
    else hi = mid;
  }
  double h = p->x[hi] - p->x[lo], A = (p->x[hi] - x) / h, B = 1 - A;
  double m0 = p->m[lo], m1 = p->m[hi];
  f[0] = A * p->f[lo] + B * p->f[hi] + ((A * A * A - A) * m0 + (B * B * B - B) * m1) * h * h / 6;
  f[1] = (p->f[hi] - p->f[lo]) / h + ((1 - 3 * A * A) * m0 + (3 * B * B - 1) * m1) * h / 6;
  f[2] = A * m0 + B * m1;
}

/* Append (x, y) to the growing arrays of p; 0 on success. */
static int push(ro_profile *p, ro_int *cap, double x, double y)
{
  if (p->n == *cap) {
    ro_int nc = *cap ? 2 * *cap : 256;
    double *nx = ro_realloc(p->x, sizeof(double) * (size_t)nc);
    if (!nx) return -1;
    p->x = nx;
    double *nf = ro_realloc(p->f, sizeof(double) * (size_t)nc);
    if (!nf) return -1;
    p->f = nf;
    *cap = nc;
  }
  p->x[p->n] = x, p->f[p->n] = y, p->n++;
  return 0;
}

/* Parse one line "x, y" (comma or blanks); 1: a point, 0: blank or comment, -1: bad. */
static int parse_line(const char *line, double *x, double *y)
{
  const char *q = line + strspn(line, " \t\r\n");
  if (*q == '\0' || *q == '#') return 0;
  char *end;
  errno = 0;
  *x = strtod(q, &end);
  if (end == q) return -1;
  q = end + strspn(end, " \t,;");
  *y = strtod(q, &end);
  if (end == q || errno) return -1;
  return end[strspn(end, " \t\r\n,")] == '\0' ? 1 : -1;
}

/* Read the points of fp into p; errors name path:line. */
static ro_status read_points(FILE *fp, const char *path, ro_profile *p, ro_error *err)
{
  char line[512];
  ro_int cap = 0, lineno = 0, header = 0;
  while (fgets(line, sizeof line, fp)) {
    double x, y;
    int k = parse_line(line, &x, &y);
    lineno++;
    if (k < 0 && p->n == 0 && !header) { header = 1; continue; }
    if (k < 0)
      return ro_error_set(err, RO_ERR_INPUT, "%s:%d: profile point: not two numbers "
                          "'lateral, vertical' (mm)", path, (int)lineno);
    if (k == 0) continue;
    if (p->n > 0 && !(x > p->x[p->n - 1]))
      return ro_error_set(err, RO_ERR_INPUT, "%s:%d: profile point: lateral %g does not "
                          "increase (allowed > %g)", path, (int)lineno, x, p->x[p->n - 1]);
    if (push(p, &cap, x, y)) return ro_error_set(err, RO_ERR_NOMEM, "out of memory");
  }
  if (p->n < 4)
    return ro_error_set(err, RO_ERR_INPUT, "%s:%d: profile: %d points (allowed at least 4)",
                        path, (int)lineno, (int)p->n);
  return RO_OK;
}

ro_status ro_profile_load_csv(const char *path, ro_profile *p, ro_error *err)
{
  *p = (ro_profile){.kind = RO_PROFILE_SPLINE};
  FILE *fp = fopen(path, "r");
  if (!fp) return ro_error_set(err, RO_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
  ro_status st = read_points(fp, path, p, err);
  fclose(fp);
  if (st == RO_OK && !(p->m = ro_malloc(2 * sizeof(double) * (size_t)p->n)))
    st = ro_error_set(err, RO_ERR_NOMEM, "out of memory");
  if (st != RO_OK) {
    ro_profile_clear(p);
    return st;
  }
  ro_spline_fit(p->n, p->x, p->f, p->m, p->m + p->n);  /* second half: workspace */
  p->lo = p->x[0], p->hi = p->x[p->n - 1];
  return RO_OK;
}
