/* Allocation of an OCP with default bounds, scales and dense patterns (ocp.h).
 * All bound, scale and endpoint arrays live in one block owned through x_lo. */
#include "railopt/ocp.h"
#include "railopt/alloc.h"

#include <math.h>
#include <string.h>

/* Carve n doubles set to v out of *blk. */
static double *carve(double **blk, ro_int n, double v)
{
  double *a = *blk;
  for (ro_int k = 0; k < n; k++) a[k] = v;
  *blk += n;
  return a;
}

static void carve_all(ro_ocp *o, double *b)
{
  const double inf = HUGE_VAL;
  ro_int nx = o->nx, nu = o->nu, np = o->np, ny = o->ny, ne = o->nlinend;
  o->x_lo = carve(&b, nx, -inf), o->x_hi = carve(&b, nx, inf);
  o->u_lo = carve(&b, nu, -inf), o->u_hi = carve(&b, nu, inf);
  o->p_lo = carve(&b, np, -inf), o->p_hi = carve(&b, np, inf);
  o->y_lo = carve(&b, ny, -inf), o->y_hi = carve(&b, ny, inf);
  o->x0_lo = carve(&b, nx, -inf), o->x0_hi = carve(&b, nx, inf);
  o->x1_lo = carve(&b, nx, -inf), o->x1_hi = carve(&b, nx, inf);
  o->e_lo = carve(&b, ne, -inf), o->e_hi = carve(&b, ne, inf);
  o->x_scale = carve(&b, nx, 1.0), o->u_scale = carve(&b, nu, 1.0);
  o->p_scale = carve(&b, np, 1.0), o->y_scale = carve(&b, ny, 1.0);
  o->E0 = carve(&b, ne * nx, 0.0), o->E1 = carve(&b, ne * nx, 0.0);
}

void ro_ocp_free(ro_ocp *o)
{
  if (!o) return;
  if (o->destroy) o->destroy(o->data);
  ro_free(o->x_lo);
  ro_csc_free(o->pat_fx), ro_csc_free(o->pat_fu), ro_csc_free(o->pat_fp);
  ro_csc_free(o->pat_yx), ro_csc_free(o->pat_yu), ro_csc_free(o->pat_yp);
  ro_csc_free(o->pat_hess);
  ro_csc_free(o->pat_terminal);
  ro_free(o->linear_p);
  ro_free(o);
}

ro_ocp *ro_ocp_alloc(ro_int nx, ro_int nu, ro_int np, ro_int ny, ro_int nlinend)
{
  ro_ocp *o = ro_calloc(1, sizeof *o);
  if (!o) return NULL;
  o->nx = nx, o->nu = nu, o->np = np, o->ny = ny, o->nlinend = nlinend;
  size_t n = (size_t)(8 * nx + 3 * nu + 3 * np + 3 * ny + 2 * nlinend + 2 * nlinend * nx);
  double *blk = ro_malloc(sizeof(double) * (n + 1));
  if (blk) carve_all(o, blk);
  o->pat_fx = ro_csc_dense_pattern(nx, nx);
  o->pat_fu = ro_csc_dense_pattern(nx, nu);
  o->pat_fp = ro_csc_dense_pattern(nx, np);
  o->pat_yx = ro_csc_dense_pattern(ny, nx);
  o->pat_yu = ro_csc_dense_pattern(ny, nu);
  o->pat_yp = ro_csc_dense_pattern(ny, np);
  o->linear_p = ro_calloc((size_t)(ny > 0 ? ny : 1), 1);
  if (!blk || !o->pat_fx || !o->pat_fu || !o->pat_fp || !o->pat_yx || !o->pat_yu ||
      !o->pat_yp || !o->linear_p) {
    if (!blk) o->x_lo = NULL;
    ro_ocp_free(o);
    return NULL;
  }
  return o;
}

ro_int ro_ocp_output_index(const ro_ocp *o, const char *name)
{
  for (ro_int k = 0; o->y_names && k < o->ny; k++)
    if (strcmp(o->y_names[k], name) == 0) return k;
  return -1;
}
