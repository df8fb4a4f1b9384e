/* Linear stability of a vehicle model on straight track: the eigenvalues of the
 * time-domain Jacobian v df/dx at the rest state (model.h, vehicle.h;
 * docs/vehicle-model.md section 10). */
#include "railopt/model.h"
#include "railopt/alloc.h"
#include "railopt/vehicle.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_matrix.h>
#include <math.h>
#include <string.h>

/* Eigenvalues of A (n x n, column-major) into re[], im[]; 0 on success. */
static int eigenvalues(const double *A, int n, double *re, double *im)
{
  gsl_matrix *M = gsl_matrix_alloc((size_t)n, (size_t)n);
  gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)n);
  gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc((size_t)n);
  int rc = !M || !ev || !w;
  for (int r = 0; !rc && r < n; r++)
    for (int c = 0; c < n; c++) gsl_matrix_set(M, (size_t)r, (size_t)c, A[r + (size_t)n * c]);
  if (!rc) rc = gsl_eigen_nonsymm(M, ev, w);
  for (int k = 0; !rc && k < n; k++) {
    gsl_complex z = gsl_vector_complex_get(ev, (size_t)k);
    re[k] = GSL_REAL(z), im[k] = GSL_IMAG(z);
  }
  if (w) gsl_eigen_nonsymm_free(w);
  if (ev) gsl_vector_complex_free(ev);
  if (M) gsl_matrix_free(M);
  return rc;
}

/* The least damped oscillatory mode and the largest real part. */
static void summarise(const double *re, const double *im, int n, double v, ro_stability *s)
{
  memset(s, 0, sizeof *s);
  s->v = v, s->max_re = -HUGE_VAL, s->damping = HUGE_VAL;
  for (int k = 0; k < n; k++) {
    s->max_re = fmax(s->max_re, re[k]);
    if (!(im[k] > 1e-9)) continue;
    double z = -re[k] / hypot(re[k], im[k]);
    if (z < s->damping) {
      s->damping = z, s->freq_hz = im[k] / (2.0 * RO_PI);
      s->wavelength = v / s->freq_hz;
    }
  }
  if (s->damping == HUGE_VAL) s->damping = NAN, s->freq_hz = s->wavelength = NAN;
}

ro_status ro_model_stability(const ro_model *m, ro_stability *out, ro_error *err)
{
  int n = m->nx;
  double *buf = ro_calloc((size_t)(n * n + 4 * n + m->ng + 1), sizeof(double));
  if (!buf) return ro_error_set(err, RO_ERR_NOMEM, "stability: out of memory");
  double *fx = buf, *x = fx + n * n, *f = x + n, *re = f + n, *im = re + n, *g = im + n;
  int rc = m->eval(m->data, 0.0, x, g, f, NULL, fx, NULL, NULL, NULL);
  for (int k = 0; !rc && k < n * n; k++) fx[k] *= m->speed;  /* d/dt = v d/ds */
  if (!rc) rc = eigenvalues(fx, n, re, im);
  if (!rc) summarise(re, im, n, m->speed, out);
  ro_free(buf);
  return rc ? ro_error_set(err, RO_ERR_NUMERIC, "stability: the Jacobian at rest or its "
                           "eigenvalues could not be computed (%d)", rc)
            : RO_OK;
}

/* Largest real part at speed v (NAN on failure), from a model made by a factory. */
typedef ro_status (*make_fn)(const void *ctx, double v, ro_model **m, ro_error *err);

static double max_re(make_fn make, const void *ctx, double v, ro_error *err)
{
  ro_model *m = NULL;
  ro_stability st;
  double r = NAN;
  if (make(ctx, v, &m, err) == RO_OK && ro_model_stability(m, &st, err) == RO_OK)
    r = st.max_re;
  ro_model_free(m);
  return r;
}

/* The scan and bisection of docs/vehicle-model.md 10 over models made by make(). */
static ro_status critical_speed(make_fn make, const void *ctx, double vlo, double vhi,
                                int nscan, double *vcrit, ro_error *err)
{
  *vcrit = NAN;
  if (!(vlo > 0 && vhi > vlo) || nscan < 2)
    return ro_error_set(err, RO_ERR_INPUT, "critical speed: need 0 < vlo < vhi and nscan >= 2");
  double a = vlo, ra = max_re(make, ctx, a, err);
  if (isnan(ra)) return ro_error_set(err, RO_ERR_NUMERIC, "critical speed: no eigenvalues at %g m/s", a);
  if (ra >= 0) return *vcrit = a, RO_OK;
  for (int k = 1; k < nscan; k++) {
    double b = vlo + (vhi - vlo) * k / (nscan - 1.0), rb = max_re(make, ctx, b, err);
    if (isnan(rb)) return ro_error_set(err, RO_ERR_NUMERIC, "critical speed: no eigenvalues at %g m/s", b);
    if (rb < 0) {
      a = b;
      continue;
    }
    for (int it = 0; it < 40 && b - a > 1e-3; it++) {  /* bisection to 1 mm/s */
      double c = 0.5 * (a + b), rc = max_re(make, ctx, c, err);
      if (isnan(rc)) return ro_error_set(err, RO_ERR_NUMERIC, "critical speed: no eigenvalues at %g m/s", c);
      if (rc < 0) a = c;
      else b = c;
    }
    *vcrit = 0.5 * (a + b);
    return RO_OK;
  }
  return RO_OK;
}

static ro_status make_spec(const void *ctx, double v, ro_model **m, ro_error *err)
{
  return ro_vehicle_create(ctx, v, m, err);
}

ro_status ro_vehicle_critical_speed(const ro_vehicle_spec *s, double vlo, double vhi,
                                    int nscan, double *vcrit, ro_error *err)
{
  return critical_speed(make_spec, s, vlo, vhi, nscan, vcrit, err);
}

/* A named model and its file (ro_model_create's arguments). */
typedef struct named_model {
  const char *name, *file;
} named_model;

static ro_status make_named(const void *ctx, double v, ro_model **m, ro_error *err)
{
  const named_model *n = ctx;
  return ro_model_create(n->name, n->file, v, m, err);
}

ro_status ro_model_critical_speed(const char *name, const char *param_file, double vlo,
                                  double vhi, int nscan, double *vcrit, ro_error *err)
{
  named_model n = {name, param_file};
  if (!name || strcmp(name, "vehicle") != 0 || !param_file)
    return critical_speed(make_named, &n, vlo, vhi, nscan, vcrit, err);
  /* a vehicle file is read once (a profile contact builds its tables while reading) */
  ro_vehicle_spec *s = NULL;
  ro_status st = ro_vehicle_spec_load(param_file, &s, err);
  if (st == RO_OK) st = ro_vehicle_critical_speed(s, vlo, vhi, nscan, vcrit, err);
  ro_vehicle_spec_free(s);
  return st;
}
