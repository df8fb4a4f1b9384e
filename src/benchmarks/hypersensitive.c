/* Linear hypersensitive problem (Rao & Mease 2000, Optim. Control Appl. Meth. 21):
 *   x' = -x + u,  x(0) = 1.5,  x(10) = 1,  min int_0^10 (x^2 + u^2)/2 dt.
 * The optimum solves the linear two-point problem x' = -x - l, l' = -x + l (u = -l), whose
 * matrix M has M^2 = 2 I: exp(M t) = cosh(sqrt2 t) I + sinh(sqrt2 t)/sqrt2 M.  l(0) from
 * x(10) = 1 and J by Simpson's rule on 2e5 intervals give J = 1.673093978373 (the
 * literature's 1.6730940 to its 7 digits; docs/validation.md). */
#include "bench_impl.h"

static const char *const xn[] = {"x"};
static const char *const un[] = {"u"};
static const char *const yn[] = {"cost"};

static int eval(void *d, double t, int side, const double *x, const double *u,
                const double *p, double *f, double *y, double *fx, double *fu, double *fp,
                double *yx, double *yu, double *yp)
{
  (void)d, (void)t, (void)side, (void)p, (void)fp, (void)yp;
  if (f) f[0] = -x[0] + u[0];
  if (y) y[0] = 0.5 * (x[0] * x[0] + u[0] * u[0]);
  if (fx) fx[0] = -1.0;
  if (fu) fu[0] = 1.0;
  if (yx) yx[0] = x[0];
  if (yu) yu[0] = u[0];
  return 0;
}

/* Hessian of wf^T f + wy^T y over V = (x, u): f is linear, y = (x^2 + u^2)/2, so
 * (x, x) = (u, u) = wy. */
static int hess(void *d, double t, int side, const double *x, const double *u,
                const double *p, const double *wf, const double *wy, int with_p, double *H)
{
  (void)d, (void)t, (void)side, (void)x, (void)u, (void)p, (void)wf, (void)with_p;
  H[0] = H[1] = wy[0];
  return 0;
}

static void guess(double t, double *x, double *u, double *p)
{
  (void)p;
  if (x) x[0] = 1.5 + (1.0 - 1.5) * t / 10.0;
  if (u) u[0] = 0.0;
}

ro_status ro_bench_hypersensitive(ro_ocp **out, ro_benchmark *b, ro_error *err)
{
  ro_ocp *o = ro_ocp_alloc(1, 1, 0, 1, 0);
  if (!o) return ro_error_set(err, RO_ERR_NOMEM, "benchmark: out of memory");
  o->name = "hypersensitive";
  o->s0 = 0.0, o->s1 = 10.0;
  o->x_names = xn, o->u_names = un, o->y_names = yn;
  o->x0_lo[0] = o->x0_hi[0] = 1.5;
  o->x1_lo[0] = o->x1_hi[0] = 1.0;
  o->eval = eval;
  static const ro_int diag[] = {0, 1};
  if (ro_bench_diag_hessian(o, hess, diag, 2, err) != RO_OK) {
    ro_ocp_free(o);
    return RO_ERR_NOMEM;
  }
  *b = (ro_benchmark){"hypersensitive",
                      "Rao & Mease 2000 (linear case): J = 1.673093978373 from the closed-form solution",
                      1.673093978373, 0, 0.0, RO_OBJ_INTEGRAL, 0, 0.1, guess};
  *out = o;
  return RO_OK;
}
