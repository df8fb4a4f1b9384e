/* Private pieces the collocation solve (solve.c) and the shooting solve (shoot.c) share
 * (pipeline.h, shoot.h). */
#ifndef RAILOPT_PIPELINE_IMPL_H
#define RAILOPT_PIPELINE_IMPL_H

#include "railopt/pipeline.h"

#include <stdio.h>

/* Simulate the starting curve (route r) of problem p with model m and output spacing
 * ds_out into res->sim_init, and its objective into res->objective_init_sim.
 * RO_ERR_NUMERIC naming the problem when the run does not complete. */
/* Each scenario's QF1 at the optimum on route r, from res->traj and from its own
 * re-simulation (scenarios.c). */
ro_status ro_solve_scenarios_(const ro_problem *p, const ro_route *r, ro_design_result *res,
                              ro_error *err);
ro_status ro_design_start_sim_(const ro_problem *p, const ro_model *m, const ro_route *r,
                               double ds_out, ro_design_result *res, ro_error *err);

/* The starting coefficients A[ncoef] of start k of a multi-start of p (docs/collocation.md
 * section 16): the standard curve (k = 0), the parabola (k = 1), or a random draw around
 * the standard curve from the generator state *rng (k >= 2), projected onto the boundary
 * conditions; st->kind, kind_name, draws, rho and A0 filled.  RO_ERR_INPUT when no draw is
 * accepted or the curve cannot be built. */
ro_status ro_multistart_draw_(const ro_problem *p, int k, unsigned long long *rng,
                              ro_multistart_start *st, ro_error *err);

/* Where p writes its objective terms, for errors `file:line: KEY: ...`: the line, and
 * KEY into key[len]: "[objective] terms", or with scenarios the first objective
 * scenario's "[scenario NAME]" (its section header's line). */
static inline int ro_objective_site_(const ro_problem *p, char *key, size_t len)
{
  if (!p->nscen) return snprintf(key, len, "[objective] terms"), p->objective_line;
  snprintf(key, len, "[scenario %s]", p->scen[p->scen_obj].name);
  return p->scen[p->scen_obj].line;
}

/* An outcome before its solve (outcome.c): status RO_SOLVE_NOT_RUN, no iterations, the
 * figures NaN. */
void ro_solve_outcome_none_(ro_solve_outcome *o);

/* What the solve of result r gave (outcome.c), its first ncoef coefficients. */
void ro_solve_outcome_of_(ro_solve_outcome *o, const ro_design_result *r, ro_int ncoef);

#endif
