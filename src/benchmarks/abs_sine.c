/* An L1 fit through a kinked integrand (docs/validation.md): the harmonic oscillator
 *   x1' = x2,  x2' = -x1,  x(0) = (0, 1),  s in [0, 10]   (so x1 = sin s),
 * with one free parameter p and the objective mean_abs of y = x1 - p,
 *   min (1/10) int_0^10 |sin s - p| ds.
 * y changes sign four times, at points that are not mesh nodes, as a_b does in the design
 * problem.  The optimum has measure{sin s > p} = 5: with the crossings asin p + 2 pi k and
 * pi - asin p + 2 pi k, bisection on p gives p* = 0.31532236239526834 and
 * J* = 0.5752805425768237 (sum of |cos a - cos b - p (b - a)| over the pieces between
 * crossings, / 10; a midpoint sum on 2e6 intervals agrees to 4e-13). */
#include "bench_impl.h"

static const char *const xn[] = {"x1", "x2"};
static const char *const pn[] = {"p"};
static const char *const yn[] = {"residual"};

static int eval(void *d, double s, int side, const double *x, const double *u,
                const double *p, double *f, double *y, double *fx, double *fu, double *fp,
                double *yx, double *yu, double *yp)
{
  (void)d, (void)s, (void)side, (void)u, (void)fu, (void)yu;
  if (f) f[0] = x[1], f[1] = -x[0];
  if (y) y[0] = x[0] - p[0];
  if (fx) fx[0] = 0, fx[1] = -1, fx[2] = 1, fx[3] = 0;
  if (fp) fp[0] = fp[1] = 0;
  if (yx) yx[0] = 1, yx[1] = 0;
  if (yp) yp[0] = -1;
  return 0;
}

/* Hessian of wf^T f + wy^T y over V = (x, p): f and y are linear, so it is zero (the
 * diagonal of x declared, as zeros). */
static int hess(void *d, double s, int side, const double *x, const double *u,
                const double *p, const double *wf, const double *wy, int with_p, double *H)
{
  (void)d, (void)s, (void)side, (void)x, (void)u, (void)p, (void)wf, (void)wy, (void)with_p;
  H[0] = H[1] = 0.0;
  return 0;
}

static void guess(double s, double *x, double *u, double *p)
{
  (void)s, (void)u;
  if (x) x[0] = 0.0, x[1] = 1.0;
  if (p) p[0] = 0.5; /* y = x1 - p away from 0: no sign change to start from */
}

ro_status ro_bench_abs_sine(ro_ocp **out, ro_benchmark *b, ro_error *err)
{
  ro_ocp *o = ro_ocp_alloc(2, 0, 1, 1, 0);
  if (!o) return ro_error_set(err, RO_ERR_NOMEM, "benchmark: out of memory");
  o->name = "abs-sine";
  o->s0 = 0.0, o->s1 = 10.0;
  o->x_names = xn, o->p_names = pn, o->y_names = yn;
  o->x0_lo[0] = o->x0_hi[0] = 0.0;
  o->x0_lo[1] = o->x0_hi[1] = 1.0;
  o->eval = eval;
  static const ro_int diag[] = {0, 1};
  if (ro_bench_diag_hessian(o, hess, diag, 2, err) != RO_OK) {
    ro_ocp_free(o);
    return RO_ERR_NOMEM;
  }
  *b = (ro_benchmark){"abs-sine",
                      "closed form: crossings of sin s = p by asin, p* by bisection on "
                      "measure{sin s > p} = 5 (src/benchmarks/abs_sine.c)",
                      0.5752805425768237, 0, 0.31532236239526834, RO_OBJ_MEAN_ABS, 0, 0.5,
                      guess};
  *out = o;
  return RO_OK;
}
