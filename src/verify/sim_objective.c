/* An objective's value from a simulation's figures (sim.h; docs/simulation.md
 * section 4). */
#include "railopt/sim.h"

#include <math.h>

double ro_sim_objective(const ro_sim_result *r, const ro_objective_spec *obj)
{
  const ro_sim_mean *y = ro_sim_find_mean(r, obj->output);
  if (!y) return NAN;
  switch (obj->kind) {
  case RO_OBJ_MEAN_ABS: return y->mean_abs;
  case RO_OBJ_MEAN_SQUARE: return y->mean_square;
  case RO_OBJ_MAX_ABS: return y->max_abs;
  case RO_OBJ_INTEGRAL: return y->integral;
  default: return NAN;
  }
}
