/* A terminal cost with a closed-form optimum (docs/validation.md):
 *   x' = -a x + u,  x(0) = 0,  t in [0, T],  min int_0^T u^2/2 dt + (w/2) (x(T) - 1)^2,
 * a = 1, T = 1, w = 4.  Pontryagin: l' = a l, l(T) = w (x(T) - 1), u = -l, so
 * u = -l(T) e^{a (t - T)}, x(T) = -l(T) S with S = (1 - e^{-2 a T}) / (2 a), hence
 * l(T) = -w / (1 + w S), x(T) = w S / (1 + w S) and J* = w / (2 (1 + w S)) (a = 0:
 * S = T, u* = w / (1 + w T) constant). */
#include "bench_impl.h"

#include <math.h>

enum { A = 1, W = 4 }; /* a and w; T = 1 */

static const char *const xn[] = {"x"};
static const char *const un[] = {"u"};
static const char *const yn[] = {"energy"};

static int eval(void *d, double t, int side, const double *x, const double *u,
                const double *p, double *f, double *y, double *fx, double *fu, double *fp,
                double *yx, double *yu, double *yp)
{
  (void)d, (void)t, (void)side, (void)p, (void)fp, (void)yp;
  if (f) f[0] = -A * x[0] + u[0];
  if (y) y[0] = 0.5 * u[0] * u[0];
  if (fx) fx[0] = -A;
  if (fu) fu[0] = 1.0;
  if (yx) yx[0] = 0.0;
  if (yu) yu[0] = u[0];
  return 0;
}

/* phi = (w/2) (x1 - 1)^2 over W = (x1): gradient w (x1 - 1), Hessian w. */
static int terminal(void *d, const double *x1, const double *p, double *phi, double *gx,
                    double *gp, double *H)
{
  (void)d, (void)p, (void)gp;
  if (phi) *phi = 0.5 * W * (x1[0] - 1.0) * (x1[0] - 1.0);
  if (gx) gx[0] = W * (x1[0] - 1.0);
  if (H) H[0] = W;
  return 0;
}

static void guess(double t, double *x, double *u, double *p)
{
  (void)t, (void)p;
  if (x) x[0] = 0.0;
  if (u) u[0] = 0.0;
}

ro_status ro_bench_terminal_cost(ro_ocp **out, ro_benchmark *b, ro_error *err)
{
  ro_ocp *o = ro_ocp_alloc(1, 1, 0, 1, 0);
  if (!o) return ro_error_set(err, RO_ERR_NOMEM, "benchmark: out of memory");
  o->name = "terminal-cost";
  o->s0 = 0.0, o->s1 = 1.0;
  o->x_names = xn, o->u_names = un, o->y_names = yn;
  o->x0_lo[0] = o->x0_hi[0] = 0.0;
  o->eval = eval;
  static const ro_int diag[] = {1}; /* over V = (x, u): only (u, u) = wy */
  unsigned char one = 1;
  o->terminal = terminal;
  o->pat_terminal = ro_csc_from_mask(1, 1, &one);
  if (!o->pat_terminal || ro_bench_diag_hessian(o, ro_bench_hess_half_u2, diag, 1, err) != RO_OK) {
    ro_ocp_free(o);
    return ro_error_set(err, RO_ERR_NOMEM, "benchmark: out of memory");
  }
  double S = (1.0 - exp(-2.0 * A)) / (2.0 * A);
  *b = (ro_benchmark){"terminal-cost",
                      "analytic (Pontryagin): J* = w / (2 (1 + w S)), S = (1 - e^{-2a}) / (2a)",
                      W / (2.0 * (1.0 + W * S)), 0, 0.0, RO_OBJ_INTEGRAL, 0, 0.05, guess};
  *out = o;
  return RO_OK;
}
