/* The collocation polynomial of a solution on one interval (docs/collocation.md section
 * 13): what the error estimates and the warm starts evaluate between the points.
 *
 *   x(t) = X_0 + h sum_{j in F} f_j L_j(t),   L_j(t) = int_0^t l^F_j,
 *
 * with F the scheme points where f is evaluated and l^F their Lagrange basis.  For the
 * trapezoidal rule it is the quadratic with x(0) = X_0, x' = f at both ends; for
 * Hermite-Simpson the cubic Hermite polynomial; for Radau IIA the collocation cubic:
 * each takes the values X_j at every scheme point. */
#include "colloc_impl.h"
#include "polyabs.h"

#include <string.h>

void ro_colloc_interp_setup(ro_colloc *c)
{
  const scheme_table *t = c->sch;
  double cf[RO_SCHEME_MAXPTS];
  c->nf = 0;
  for (int j = 0; j < t->npts; j++) {
    int nf = 0;
    for (int r = 0; r < t->ndef; r++) nf |= t->beta[r][j] != 0.0;
    if (nf) cf[c->nf] = t->c[j], c->fj[c->nf++] = j;
  }
  ro_poly_lagrange(cf, c->nf, c->fM);
}

ro_int ro_colloc_find_interval(const ro_colloc *c, double s, int side)
{
  ro_int lo = 0, hi = c->nint - 1;
  while (lo < hi) { /* last interval with start < s, or <= s from the right */
    ro_int mid = lo + (hi - lo + 1) / 2;
    double a = c->iv[mid].s;
    if (a < s || (side > 0 && a == s)) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

void ro_colloc_interp_x(const ro_colloc *c, const double *v, ro_int k, double t, double *x)
{
  const ro_int nx = c->ocp->nx;
  const cinterval *I = &c->iv[k];
  memcpy(x, v + I->xv[0], sizeof(double) * (size_t)nx);
  for (int m = 0; m < c->nf; m++) {
    double w = I->h * ro_poly_integral(c->fM + m * c->nf, c->nf, 0.0, t);
    const double *f = c->buf[I->pt[c->fj[m]]].f;
    for (ro_int i = 0; i < nx; i++) x[i] += w * f[i];
  }
}

void ro_colloc_interp_dx(const ro_colloc *c, ro_int k, double t, double *dx)
{
  const ro_int nx = c->ocp->nx;
  const cinterval *I = &c->iv[k];
  memset(dx, 0, sizeof(double) * (size_t)nx);
  for (int m = 0; m < c->nf; m++) {
    double w = ro_poly_eval(c->fM + m * c->nf, c->nf, t);
    const double *f = c->buf[I->pt[c->fj[m]]].f;
    for (ro_int i = 0; i < nx; i++) dx[i] += w * f[i];
  }
}

void ro_colloc_interp_u(const ro_colloc *c, const double *v, ro_int k, double t, double *u)
{
  const ro_int nu = c->ocp->nu;
  const cinterval *I = &c->iv[k];
  double cu[RO_SCHEME_MAXPTS] = {0}, M[RO_SCHEME_MAXPTS * RO_SCHEME_MAXPTS];
  int j_of[RO_SCHEME_MAXPTS], n = 0;
  if (nu == 0) return;
  for (int j = 0; j < c->sch->npts; j++)
    if (I->pt[j] >= 0) cu[n] = c->sch->c[j], j_of[n++] = j;
  ro_poly_lagrange(cu, n, M);
  memset(u, 0, sizeof(double) * (size_t)nu);
  for (int m = 0; m < n; m++) {
    double w = ro_poly_eval(M + m * n, n, t);
    const double *um = v + c->pt[I->pt[j_of[m]]].uv;
    for (ro_int i = 0; i < nu; i++) u[i] += w * um[i];
  }
}
