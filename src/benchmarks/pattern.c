/* The diagonal Hessian patterns of the validation problems and a shared second-order
 * callback (bench_impl.h). */
#include "bench_impl.h"

#include <string.h>

ro_status ro_bench_diag_hessian(ro_ocp *o, ro_ocp_hess_fn hess, const ro_int *d, ro_int n,
                                ro_error *err)
{
  ro_int nv = o->nx + o->nu + o->np;
  unsigned char mask[16 * 16];
  memset(mask, 0, sizeof mask);
  for (ro_int k = 0; k < n && nv <= 16; k++) mask[d[k] + nv * d[k]] = 1;
  o->pat_hess = nv <= 16 ? ro_csc_from_mask(nv, nv, mask) : NULL;
  if (!o->pat_hess) return ro_error_set(err, RO_ERR_NOMEM, "benchmark: out of memory");
  o->hess = hess;
  return RO_OK;
}

int ro_bench_hess_half_u2(void *d, double t, int side, const double *x, const double *u,
                          const double *p, const double *wf, const double *wy, int with_p,
                          double *H)
{
  (void)d, (void)t, (void)side, (void)x, (void)u, (void)p, (void)wf, (void)with_p;
  H[0] = wy[0];
  return 0;
}
