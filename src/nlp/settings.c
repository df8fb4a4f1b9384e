/* Solver settings defaults and the solve-info lifetime (solver.h). */
#include "railopt/solver.h"
#include "railopt/alloc.h"

#include <string.h>

ro_solver_settings ro_solver_settings_default(void)
{
  ro_solver_settings s;
  memset(&s, 0, sizeof s);
  s.tol = RO_SOLVER_TOL_DEFAULT;
  s.max_iter = RO_SOLVER_MAX_ITER_DEFAULT;
  s.time_limit = RO_SOLVER_TIME_LIMIT_DEFAULT;
  s.hessian = RO_HESSIAN_EXACT;
  s.print_level = 0;
  s.progress = 1;
  s.warm_start = 0;
  s.warm_mu = RO_SOLVER_WARM_MU_DEFAULT;
  return s;
}

const char *ro_hessian_name(ro_hessian h)
{
  static const char *const names[RO_HESSIAN_COUNT] = {"exact", "limited-memory", "forward",
                                                      "differences"};
  return h >= 0 && h < RO_HESSIAN_COUNT ? names[h] : NULL;
}

void ro_solve_info_clear(ro_solve_info *info)
{
  if (!info) return;
  ro_free(info->hist);
  info->hist = NULL;
  info->nhist = 0;
}
