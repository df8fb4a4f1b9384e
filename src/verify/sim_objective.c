/* An objective's value from a simulation's figures (sim.h; docs/simulation.md
 * section 4). */
#include "railopt/sim.h"

#include <math.h>

/* kind of output from the run's figures. */
static double term_value(const ro_sim_result *r, ro_objective_kind kind, const char *output)
{
  const ro_sim_mean *y = ro_sim_find_mean(r, output);
  if (!y) return NAN;
  switch (kind) {
  case RO_OBJ_MEAN_ABS: return y->mean_abs;
  case RO_OBJ_MEAN_SQUARE: return y->mean_square;
  case RO_OBJ_MAX_ABS: return y->max_abs;
  case RO_OBJ_INTEGRAL: return y->integral;
  default: return NAN;
  }
}

double ro_sim_objective(const ro_sim_result *r, const ro_objective_spec *obj)
{
  if (obj->nterm == 0) return term_value(r, obj->kind, obj->output);
  if (obj->pct) /* P_CT by the standard's processing of the simulation (docs/comfort.md 10) */
    return obj->pct == 1 ? r->pct.standing : r->pct.seated;
  double f = 0.0; /* the weighted sum or the worst case, as the transcription's
                   * (docs/collocation.md 5.6, 5.7) */
  for (int t = 0; t < obj->nterm; t++) {
    double j = obj->term[t].weight * term_value(r, obj->term[t].kind, obj->term[t].output);
    f = obj->worst ? (t == 0 || j > f || isnan(j) ? j : f) : f + j;
  }
  return f;
}
