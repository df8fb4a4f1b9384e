/* Three problems on the double integrator x1' = x2, x2' = u, t in [0, 1], with the
 * objective J = int_0^1 u^2/2 dt; optima from Pontryagin's principle (docs/validation.md):
 *  - bryson-denham: x(0) = (0, 1), x(1) = (0, -1), x1 <= l = 1/9 (Bryson & Ho,
 *    Applied Optimal Control, 1975, sec. 3.11): J = 4/(9 l) = 4;
 *  - min-energy: x(0) = (0, 0), x(1) = (1, 0): u = 6 - 12 t, J = 6;
 *  - target-line: x(0) = (0, 0), terminal x1 - 2 x2 = 1: u = -(3/7)(1 + t), J = 3/14. */
#include "bench_impl.h"

#include <math.h>

static const char *const xn[] = {"x1", "x2"};
static const char *const un[] = {"u"};
static const char *const yn[] = {"energy"};

static int eval(void *d, double t, int side, const double *x, const double *u,
                const double *p, double *f, double *y, double *fx, double *fu, double *fp,
                double *yx, double *yu, double *yp)
{
  (void)d, (void)t, (void)side, (void)p, (void)fp, (void)yp;
  if (f) f[0] = x[1], f[1] = u[0];
  if (y) y[0] = 0.5 * u[0] * u[0];
  if (fx) fx[0] = 0, fx[1] = 0, fx[2] = 1, fx[3] = 0;
  if (fu) fu[0] = 0, fu[1] = 1;
  if (yx) yx[0] = 0, yx[1] = 0;
  if (yu) yu[0] = u[0];
  return 0;
}

static void guess_zero(double t, double *x, double *u, double *p)
{
  (void)t, (void)p;
  if (x) x[0] = x[1] = 0.0;
  if (u) u[0] = 0.0;
}

static ro_status make(ro_ocp **out, ro_error *err)
{
  ro_ocp *o = ro_ocp_alloc(2, 1, 0, 1, 1);
  if (!o) return ro_error_set(err, RO_ERR_NOMEM, "benchmark: out of memory");
  o->s0 = 0.0, o->s1 = 1.0;
  o->x_names = xn, o->u_names = un, o->y_names = yn;
  o->eval = eval;
  o->nlinend = 0;
  static const ro_int diag[] = {2}; /* f linear, y = u^2/2: only (u, u) = wy */
  if (ro_bench_diag_hessian(o, ro_bench_hess_half_u2, diag, 1, err) != RO_OK) {
    ro_ocp_free(o);
    return RO_ERR_NOMEM;
  }
  *out = o;
  return RO_OK;
}

ro_status ro_bench_bryson_denham(ro_ocp **out, ro_benchmark *b, ro_error *err)
{
  ro_status st = make(out, err);
  if (st != RO_OK) return st;
  ro_ocp *o = *out;
  o->name = "bryson-denham";
  o->x0_lo[0] = o->x0_hi[0] = 0.0, o->x0_lo[1] = o->x0_hi[1] = 1.0;
  o->x1_lo[0] = o->x1_hi[0] = 0.0, o->x1_lo[1] = o->x1_hi[1] = -1.0;
  o->x_hi[0] = 1.0 / 9.0;
  o->x_scale[0] = 0.1;
  o->u_scale[0] = 4.0;
  *b = (ro_benchmark){"bryson-denham", "Bryson & Ho 1975, sec. 3.11: J = 4/(9 l) = 4 for l = 1/9",
                      4.0, 0, 0.0, RO_OBJ_INTEGRAL, 0, 1.0 / 30.0, guess_zero};
  return RO_OK;
}

ro_status ro_bench_min_energy(ro_ocp **out, ro_benchmark *b, ro_error *err)
{
  ro_status st = make(out, err);
  if (st != RO_OK) return st;
  ro_ocp *o = *out;
  o->name = "min-energy";
  o->x0_lo[0] = o->x0_hi[0] = 0.0, o->x0_lo[1] = o->x0_hi[1] = 0.0;
  o->x1_lo[0] = o->x1_hi[0] = 1.0, o->x1_lo[1] = o->x1_hi[1] = 0.0;
  o->u_scale[0] = 6.0;
  *b = (ro_benchmark){"min-energy", "analytic (Pontryagin): u = 6 - 12 t, J = 6", 6.0, 0, 0.0,
                      RO_OBJ_INTEGRAL, 0, 0.05, guess_zero};
  return RO_OK;
}

ro_status ro_bench_target_line(ro_ocp **out, ro_benchmark *b, ro_error *err)
{
  ro_status st = make(out, err);
  if (st != RO_OK) return st;
  ro_ocp *o = *out;
  o->name = "target-line";
  o->x0_lo[0] = o->x0_hi[0] = 0.0, o->x0_lo[1] = o->x0_hi[1] = 0.0;
  o->nlinend = 1;
  o->E1[0] = 1.0, o->E1[1] = -2.0;
  o->e_lo[0] = o->e_hi[0] = 1.0;
  *b = (ro_benchmark){"target-line", "analytic (Pontryagin): u = -(3/7)(1 + t), J = 3/14",
                      3.0 / 14.0, 0, 0.0, RO_OBJ_INTEGRAL, 0, 0.05, guess_zero};
  return RO_OK;
}
