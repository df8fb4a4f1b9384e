/* Parameter identification of Betts & Huffman (2003), "Large scale parameter estimation
 * using sparse nonlinear programming methods", SIAM J. Optim. 14(1), section 5.1:
 *   y1' = y2,  y2' = mu^2 y1 - (mu^2 + p^2) sin(p t),  t in [0, 1], mu = 60,
 *   y1(0) = 0, y2(0) = pi;  exact solution y1 = sin(pi t), y2 = pi cos(pi t) for p = pi.
 * Data are the exact y1, fitted in the continuous least-squares sense
 *   min int_0^1 (y1 - sin(pi t))^2 dt,
 * so J = 0 at p = pi and the discrete optimum differs only by discretisation error.
 * The unstable mode e^(60 t) makes shooting from t = 0 hopeless; collocation is not
 * affected. */
#include "bench_impl.h"

#include <math.h>

#define MU 60.0

static const char *const xn[] = {"y1", "y2"};
static const char *const pn[] = {"p"};
static const char *const yn[] = {"residual2"};

static int eval(void *d, double t, int side, const double *x, const double *u,
                const double *p, double *f, double *y, double *fx, double *fu, double *fp,
                double *yx, double *yu, double *yp)
{
  (void)d, (void)side, (void)u, (void)fu, (void)yu;
  double sp = sin(p[0] * t), cp = cos(p[0] * t), r = x[0] - sin(RO_PI * t);
  if (f) f[0] = x[1], f[1] = MU * MU * x[0] - (MU * MU + p[0] * p[0]) * sp;
  if (y) y[0] = r * r;
  if (fx) fx[0] = 0, fx[1] = MU * MU, fx[2] = 1, fx[3] = 0;
  if (fp) fp[0] = 0, fp[1] = -2.0 * p[0] * sp - (MU * MU + p[0] * p[0]) * t * cp;
  if (yx) yx[0] = 2.0 * r, yx[1] = 0;
  if (yp) yp[0] = 0;
  return 0;
}

/* Hessian of wf^T f + wy^T y over V = (y1, y2, p), pattern (y1, y1), (p, p):
 * d2 y / dy1^2 = 2; d2 f2 / dp^2 = -2 sin(pt) - 4 p t cos(pt) + (mu^2 + p^2) t^2 sin(pt). */
static int hess(void *d, double t, int side, const double *x, const double *u,
                const double *p, const double *wf, const double *wy, int with_p, double *H)
{
  (void)d, (void)side, (void)x, (void)u, (void)with_p;
  double sp = sin(p[0] * t), cp = cos(p[0] * t);
  H[0] = 2.0 * wy[0];
  H[1] = wf[1] * (-2.0 * sp - 4.0 * p[0] * t * cp + (MU * MU + p[0] * p[0]) * t * t * sp);
  return 0;
}

static void guess(double t, double *x, double *u, double *p)
{
  (void)u;
  if (x) x[0] = 0.0, x[1] = RO_PI * (1.0 - 2.0 * t);
  if (p) p[0] = 2.5;
  (void)t;
}

ro_status ro_bench_betts_huffman(ro_ocp **out, ro_benchmark *b, ro_error *err)
{
  ro_ocp *o = ro_ocp_alloc(2, 0, 1, 1, 0);
  if (!o) return ro_error_set(err, RO_ERR_NOMEM, "benchmark: out of memory");
  o->name = "betts-huffman";
  o->s0 = 0.0, o->s1 = 1.0;
  o->x_names = xn, o->p_names = pn, o->y_names = yn;
  o->x0_lo[0] = o->x0_hi[0] = 0.0;
  o->x0_lo[1] = o->x0_hi[1] = RO_PI;
  o->x_scale[1] = RO_PI;
  o->p_scale[0] = RO_PI;
  o->eval = eval;
  static const ro_int diag[] = {0, 2};
  if (ro_bench_diag_hessian(o, hess, diag, 2, err) != RO_OK) {
    ro_ocp_free(o);
    return RO_ERR_NOMEM;
  }
  *b = (ro_benchmark){"betts-huffman",
                      "Betts & Huffman 2003, SIAM J. Optim. 14(1): exact solution p = pi, J = 0",
                      0.0, 1, RO_PI, RO_OBJ_INTEGRAL, 0, 0.01, guess};
  *out = o;
  return RO_OK;
}
