/* Mesh studies of the validation problems: the error on halved meshes and the observed
 * order of convergence (benchmarks.h; docs/validation.md). */
#include "railopt/benchmarks.h"

#include <math.h>

double ro_observed_order(double e_coarse, double e_fine)
{
  double a = fabs(e_coarse), b = fabs(e_fine);
  if (!isfinite(a) || !isfinite(b) || a <= RO_ORDER_FLOOR || b <= RO_ORDER_FLOOR) return NAN;
  return log2(a / b);  /* e ~ C h^q: e(h) / e(h/2) = 2^q */
}

ro_status ro_benchmark_study(const char *name, ro_scheme sch, double h, int nlev, int check,
                             ro_benchmark_level *lev, ro_error *err)
{
  if (nlev < 1 || nlev > 16)
    return ro_error_set(err, RO_ERR_INPUT, "validate: %d mesh levels (allowed 1 to 16)", nlev);
  ro_ocp *o;
  ro_benchmark b;
  ro_status st = ro_benchmark_create(name, &o, &b, err);
  if (st != RO_OK) return st;
  ro_ocp_free(o);
  double h0 = h > 0 ? h : b.h_default;
  for (int m = 0; m < nlev && st == RO_OK; m++) {
    lev[m].h = ldexp(h0, -m);
    st = ro_benchmark_solve(name, sch, lev[m].h, NULL, check, &lev[m].run, err);
    lev[m].order = m && st == RO_OK ? ro_observed_order(lev[m - 1].run.error, lev[m].run.error)
                                    : NAN;
  }
  return st;
}
