/* The starting curves of a multi-start (pipeline.h, ro_design_multistart;
 * docs/collocation.md section 16): the standard curve, the parabola, and random curves
 * around the standard curve drawn by splitmix64 and kept only when their curvature stays
 * within [0, RO_MULTISTART_F_MAX / R] on the transition. */
#include "pipeline/pipeline_impl.h"
#include "railopt/bc.h"
#include "railopt/geometry.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* splitmix64 (Steele, Lea, Flood 2014): the next 64 random bits of state *x. */
static unsigned long long splitmix64(unsigned long long *x)
{
  unsigned long long z = (*x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/* Uniform in [0, 1): the top 53 bits. */
static double uniform(unsigned long long *x)
{
  return (double)(splitmix64(x) >> 11) * 0x1.0p-53;
}

/* The shape f = R k of the polynomial curve A (degree n) at x. */
static double shape_at(int n, const double *A, ro_int ncoef, double x)
{
  ro_curve c;
  memset(&c, 0, sizeof c);
  c.family = RO_FAM_POLY, c.degree = n, c.ncoef = ncoef;
  memcpy(c.A, A, sizeof(double) * (size_t)ncoef);
  ro_shape sh;
  ro_curve_shape(&c, x, 1, &sh);
  return sh.f;
}

/* Largest |f| of curve A on the check grid (with lo/hi: its smallest and largest f). */
static double shape_range(int n, const double *A, ro_int ncoef, double *lo, double *hi)
{
  double mn = HUGE_VAL, mx = -HUGE_VAL;
  for (int j = 0; j <= RO_MULTISTART_GRID; j++) {
    double f = shape_at(n, A, ncoef, (double)j / RO_MULTISTART_GRID);
    mn = fmin(mn, f), mx = fmax(mx, f);
  }
  if (lo) *lo = mn;
  if (hi) *hi = mx;
  return fmax(fabs(mn), fabs(mx));
}

/* One draw: A = A_p + N (zc + delta), delta = rho u / max|f(N u)|, u uniform in
 * [-1, 1]^nfree, rho uniform in [0.05, 0.5].  1 if accepted (0 <= f <= F_MAX). */
static int draw_once(const ro_bc *bc, const double *zc, unsigned long long *rng,
                     ro_multistart_start *st)
{
  double u[RO_MAX_COEF], du[RO_MAX_COEF], z[RO_MAX_COEF];
  ro_int nc = bc->ncoef, nf = bc->nfree;
  for (ro_int j = 0; j < nf; j++) u[j] = 2.0 * uniform(rng) - 1.0;
  double rho = 0.05 + 0.45 * uniform(rng);
  for (ro_int i = 0; i < nc; i++) {
    du[i] = 0.0;
    for (ro_int j = 0; j < nf; j++) du[i] += bc->N[j * nc + i] * u[j];
  }
  double size = shape_range(bc->degree, du, nc, NULL, NULL); /* f is linear in A */
  if (!(size > 0)) return 0;
  for (ro_int j = 0; j < nf; j++) z[j] = zc[j] + rho / size * u[j];
  ro_bc_coeffs(bc, z, st->A0);
  double lo, hi;
  shape_range(bc->degree, st->A0, nc, &lo, &hi);
  st->rho = rho;
  return lo >= 0.0 && hi <= RO_MULTISTART_F_MAX;
}

/* The centre of the random draws: the standard curve of the degree, or the parabola
 * when the degree has none (even n). */
static ro_status centre(int n, ro_curve *c, ro_error *err)
{
  if (n % 2 == 1) return ro_curve_standard(n, c, err);
  return ro_curve_parabola(n, c, err);
}

static ro_status draw_random(const ro_problem *p, const ro_bc *bc, unsigned long long *rng,
                             ro_multistart_start *st, ro_error *err)
{
  ro_curve c;
  ro_status s = centre(p->route.curve.degree, &c, err);
  if (s != RO_OK) return s;
  double zc[RO_MAX_COEF];
  ro_bc_project(bc, c.A, zc);
  for (st->draws = 1; st->draws <= RO_MULTISTART_DRAWS; st->draws++)
    if (draw_once(bc, zc, rng, st)) return RO_OK;
  st->draws = RO_MULTISTART_DRAWS;
  return ro_error_set(err, RO_ERR_INPUT, "%s: multi-start: no random start with 0 <= R k <= "
                      "%g on the transition in %d draws", p->path, RO_MULTISTART_F_MAX,
                      RO_MULTISTART_DRAWS);
}

ro_status ro_multistart_draw_(const ro_problem *p, int k, unsigned long long *rng,
                              ro_multistart_start *st, ro_error *err)
{
  const ro_route *r = &p->route;
  int n = r->curve.degree;
  ro_bc *bc = NULL;
  ro_status s = ro_bc_setup(p->bc, p->nbc, n, r->R, r->l0, &bc, err);
  if (s != RO_OK) return s;
  static const char *const names[] = {"standard", "parabola", "random"};
  st->kind = k == 0 ? RO_START_STANDARD : k == 1 ? RO_START_PARABOLA : RO_START_RANDOM;
  snprintf(st->kind_name, sizeof st->kind_name, "%s", names[st->kind]);
  ro_curve c;
  if (st->kind == RO_START_RANDOM) s = draw_random(p, bc, rng, st, err);
  else s = st->kind == RO_START_STANDARD ? ro_curve_standard(n, &c, err)
                                         : ro_curve_parabola(n, &c, err);
  if (s == RO_OK && st->kind != RO_START_RANDOM) {
    double z[RO_MAX_COEF];
    ro_bc_project(bc, c.A, z);
    ro_bc_coeffs(bc, z, st->A0);
  }
  ro_bc_free(bc);
  return s;
}
