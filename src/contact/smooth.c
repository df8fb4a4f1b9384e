/* The contact table as C4 functions of the lateral shift for the vehicle models: the
 * piecewise-linear table convolved with a triweight kernel of width w, then a uniform
 * quintic B-spline quasi-interpolant (docs/contact.md section 8). */
#include "contact/contact_impl.h"

#include <math.h>

#include "railopt/alloc.h"

/* Quadrature nodes of the convolution (midpoint rule). */
#define SMOOTH_NQ 256

/* The piecewise-linear interpolant of f[n] over u = lo + i h, continued linearly. */
static double lin(const double *f, ro_int n, double lo, double h, double u)
{
  double x = (u - lo) / h;
  ro_int i = (ro_int)floor(x);
  if (i < 0) i = 0;
  if (i > n - 2) i = n - 2;
  double t = x - (double)i;
  return (1 - t) * f[i] + t * f[i + 1];
}

/* The interpolant convolved with K(v) = 35/(16 a) (1 - (v/a)^2)^3, a = w/2: a C2 kernel
 * whose weights are normalised to sum 1 (constants and lines are kept exactly). */
static double smoothed(const double *f, ro_int n, double lo, double h, double w, double u)
{
  if (w <= 0) return lin(f, n, lo, h, u);
  double a = 0.5 * w, sum = 0, ws = 0;
  for (int j = 0; j < SMOOTH_NQ; j++) {
    double z = -1.0 + (2.0 * j + 1.0) / SMOOTH_NQ, q = 1.0 - z * z, k = q * q * q;
    sum += k * lin(f, n, lo, h, u + a * z), ws += k;
  }
  return sum / ws;
}

/* One function from its table values f[n] (grid lo, step h). */
static void fit(const double *f, ro_int n, double lo, double h, double w, ro_contact_fn *o)
{
  o->n = n + 6, o->h = h, o->u0 = lo - 3 * h, o->lo = lo, o->hi = lo + (n - 1) * h;
  for (ro_int k = 0; k < o->n; k++) o->c[k] = smoothed(f, n, lo, h, w, o->u0 + k * h);
}

/* B^p(t + m), m = 0..p, of the uniform B-spline of degree p with support [0, p + 1]
 * (Cox-de Boor: B^q(x) = (x B^(q-1)(x) + (q + 1 - x) B^(q-1)(x - 1)) / q). */
static void basis(double t, int p, double *b)
{
  b[0] = 1.0;
  for (int q = 1; q <= p; q++) {
    b[q] = 0.0;
    for (int m = q; m >= 0; m--) {
      double lo = m > 0 ? b[m - 1] : 0.0;
      b[m] = ((t + m) * b[m] + (q + 1 - t - m) * lo) / q;
    }
  }
}

/* Inside the knots: f^(r) = h^-r sum_m (Delta^r c)_(i-m) B^(5-r)(t + m). */
static void inside(const ro_contact_fn *f, double u, double d[4])
{
  double x = (u - f->u0) / f->h + 3.0;
  ro_int i = (ro_int)floor(x);
  if (i > f->n - 1) i = f->n - 1;
  if (i < 5) i = 5;
  double t = x - (double)i, c[6], b[6], s = 1.0;
  for (int m = 0; m < 6; m++) c[m] = f->c[i - 5 + m];  /* c[m] = c_(i-5+m) */
  for (int r = 0; r < 4; r++) {
    basis(t, 5 - r, b);
    double v = 0.0;
    for (int m = 0; m <= 5 - r; m++) v += c[5 - m] * b[m];
    d[r] = v / s;
    for (int m = 5; m > r; m--) c[m] -= c[m - 1];  /* differences, in place */
    s *= f->h;
  }
}

void ro_contact_fn_eval(const ro_contact_fn *f, double u, double d[4])
{
  double e = u < f->lo ? f->lo : u > f->hi ? f->hi : u;
  inside(f, e, d);
  if (e == u) return;
  d[0] += d[1] * (u - e), d[2] = d[3] = 0.0;  /* linear beyond the table */
}

/* Number of smoothed functions: rho and tg per wheel, the roll, the centre's rise. */
enum { NFN = 6 };

/* The tables of the functions: rho and tg per wheel, the roll, the centre's rise. */
static ro_status columns(const ro_contact_setup *s, const ro_contact_table *t, double *col[NFN],
                         ro_error *err)
{
  ro_int half = t->n / 2;
  for (ro_int i = 0; i < t->n; i++) {
    col[4][i] = t->row[i].phi;
    col[5][i] = t->row[i].z - t->row[half].z;
    for (int w = 0; w < 2; w++) {
      const ro_contact_point *p = &t->row[i].side[w];
      double F[3];
      if (ro_profile_eval(&s->wheel[w], p->s, F) != 0)
        return ro_error_set(err, RO_ERR_NUMERIC, "contact: no wheel profile at s = %g mm", p->s);
      col[w][i] = p->r - t->row[half].side[w].r;
      col[2 + w][i] = -F[1];
    }
  }
  return RO_OK;
}

ro_status ro_contact_smooth_build(const ro_contact_setup *s, double step, double w,
                                  ro_contact_smooth *out, ro_error *err)
{
  if (!(step > 0) || 2.0 * floor(s->umax / step + 1e-9) + 7 > RO_CONTACT_FN_MAXN)
    return ro_error_set(err, RO_ERR_INPUT, "contact: step %g mm is out of range (allowed "
                        ">= %g mm for umax %g)", step, 2 * s->umax / (RO_CONTACT_FN_MAXN - 7), s->umax);
  ro_contact_table t;
  ro_status st = ro_contact_table_build(s, step, &t, err);
  if (st != RO_OK) return st;
  double *buf = ro_malloc(sizeof(double) * NFN * (size_t)t.n), *col[NFN];
  if (!buf) st = ro_error_set(err, RO_ERR_NOMEM, "out of memory");
  for (int k = 0; k < NFN && buf; k++) col[k] = buf + k * t.n;
  if (st == RO_OK) st = columns(s, &t, col, err);
  out->w = w;
  ro_contact_fn *fn[NFN] = {&out->rho[0], &out->rho[1], &out->tg[0], &out->tg[1], &out->phi,
                            &out->zc};
  for (int k = 0; k < NFN && st == RO_OK; k++) {
    ro_contact_fn *f = fn[k];
    fit(col[k], t.n, t.row[0].u, t.row[1].u - t.row[0].u, w, f);
    if (k < 2 || k == 5) {  /* rho(0) = zc(0) = 0 after smoothing (partition of unity) */
      double d[4];
      ro_contact_fn_eval(f, 0.0, d);
      for (ro_int j = 0; j < f->n; j++) f->c[j] -= d[0];
    }
  }
  ro_free(buf);
  ro_contact_table_clear(&t);
  return st;
}
