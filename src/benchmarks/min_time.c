/* Minimum-time double integrator (docs/validation.md): x1' = x2, x2' = u, |u| <= 1,
 * x(0) = (0, 0), x(tf) = (1, 0), min tf.  Pontryagin: bang-bang u = +1 on [0, tf/2],
 * -1 after, x1(tf) = tf^2/4 = 1, so tf* = 2.  Written as a free-final-time OCP
 * (ro_ocp_free_time_create): inner problem on t in [0, tf] with the running cost y = 1,
 * whose integral after the time scaling is int_0^1 tf dtau = tf. */
#include "bench_impl.h"

#include <math.h>

static const char *const xn[] = {"x1", "x2"};
static const char *const un[] = {"u"};
static const char *const yn[] = {"one"};

static int eval(void *d, double t, int side, const double *x, const double *u,
                const double *p, double *f, double *y, double *fx, double *fu, double *fp,
                double *yx, double *yu, double *yp)
{
  (void)d, (void)t, (void)side, (void)p, (void)fp, (void)yp;
  if (f) f[0] = x[1], f[1] = u[0];
  if (y) y[0] = 1.0;
  if (fx) fx[0] = 0, fx[1] = 0, fx[2] = 1, fx[3] = 0;
  if (fu) fu[0] = 0, fu[1] = 1;
  if (yx) yx[0] = 0, yx[1] = 0;
  if (yu) yu[0] = 0;
  return 0;
}

/* f is linear and y constant: the Hessian over (x1, x2, u) is zero (declared (u, u)). */
static int hess(void *d, double t, int side, const double *x, const double *u,
                const double *p, const double *wf, const double *wy, int with_p, double *H)
{
  (void)d, (void)t, (void)side, (void)x, (void)u, (void)p, (void)wf, (void)wy, (void)with_p;
  H[0] = 0.0;
  return 0;
}

/* Not the solution: x1 linear, x2 = 1 throughout, u = 0, tf = 3 (tau = s in [0, 1]). */
static void guess(double s, double *x, double *u, double *p)
{
  if (x) x[0] = s, x[1] = 1.0;
  if (u) u[0] = 0.0;
  if (p) p[0] = 3.0;
}

ro_status ro_bench_min_time(ro_ocp **out, ro_benchmark *b, ro_error *err)
{
  ro_ocp *in = ro_ocp_alloc(2, 1, 0, 1, 0);
  if (!in) return ro_error_set(err, RO_ERR_NOMEM, "benchmark: out of memory");
  in->name = "min-time";
  in->s0 = 0.0, in->s1 = 2.0;
  in->x_names = xn, in->u_names = un, in->y_names = yn;
  in->x0_lo[0] = in->x0_hi[0] = in->x0_lo[1] = in->x0_hi[1] = 0.0;
  in->x1_lo[0] = in->x1_hi[0] = 1.0, in->x1_lo[1] = in->x1_hi[1] = 0.0;
  in->u_lo[0] = -1.0, in->u_hi[0] = 1.0;
  in->eval = eval;
  static const ro_int diag[] = {2};
  if (ro_bench_diag_hessian(in, hess, diag, 1, err) != RO_OK) {
    ro_ocp_free(in);
    return RO_ERR_NOMEM;
  }
  ro_status st = ro_ocp_free_time_create(in, 0, 0.1, 10.0, 2.0, out, err); /* owns in */
  if (st != RO_OK) return st;
  *b = (ro_benchmark){"min-time", "analytic (Pontryagin): bang-bang u = +-1, tf* = 2", 2.0, 1,
                      2.0, RO_OBJ_INTEGRAL, 1, 0.05, guess};
  return RO_OK;
}
