/* The simulation settings of a solve (pipeline.h): the problem's, with the objective's
 * output integrated (docs/simulation.md section 4). */
#include "railopt/pipeline.h"

#include <stdio.h>

ro_sim_settings ro_design_sim_settings(const ro_problem *p, const ro_model *m, double rtol)
{
  ro_sim_settings s = p->sim;
  if (rtol > 0) s.rtol = rtol;
  int k = 0;
  while (k < RO_SIM_MAX_MEAN_OUT && s.mean_out[k][0]) k++;
  if (k < RO_SIM_MAX_MEAN_OUT && ro_model_output_index(m, p->objective.output) >= 0)
    snprintf(s.mean_out[k], sizeof s.mean_out[k], "%s", p->objective.output);
  return s;
}
