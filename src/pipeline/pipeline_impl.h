/* Private pieces the collocation solve (solve.c) and the shooting solve (shoot.c) share
 * (pipeline.h, shoot.h). */
#ifndef RAILOPT_PIPELINE_IMPL_H
#define RAILOPT_PIPELINE_IMPL_H

#include "railopt/pipeline.h"

/* Simulate the starting curve (route r) of problem p with model m and output spacing
 * ds_out into res->sim_init, and its objective into res->objective_init_sim.
 * RO_ERR_NUMERIC naming the problem when the run does not complete. */
ro_status ro_design_start_sim_(const ro_problem *p, const ro_model *m, const ro_route *r,
                               double ds_out, ro_design_result *res, ro_error *err);

#endif
