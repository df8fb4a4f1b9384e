/* A solve's outcome in brief (pipeline.h, ro_solve_outcome): what a multi-start keeps of
 * each start and a front of each point. */
#include "pipeline/pipeline_impl.h"

#include <math.h>
#include <string.h>

void ro_solve_outcome_none_(ro_solve_outcome *o)
{
  memset(o, 0, sizeof *o);
  o->status = RO_SOLVE_NOT_RUN;
  o->objective = o->objective_sim = o->qf1_sim = NAN;
}

void ro_solve_outcome_of_(ro_solve_outcome *o, const ro_design_result *r, ro_int ncoef)
{
  o->status = r->info.status;
  o->converged = r->converged;
  o->iterations = r->info.iterations;
  o->objective = r->objective;
  o->objective_sim = r->objective_sim;
  o->qf1_sim = r->sim_opt.ok ? r->sim_opt.qf1 : NAN;
  memcpy(o->A, r->A, sizeof(double) * (size_t)ncoef);
}
