/* Report of a multi-start (report.h, ro_multistart_json; docs/cli.md, "--multistart"):
 * the best converged optimum's summary with each start's figures under "multistart". */
#include "railopt/report.h"
#include "report/json_util.h"
#include "railopt/alloc.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <string.h>

/* One start's figures. */
static cJSON *start_item(const ro_problem *p, const ro_multistart *ms, int k)
{
  const ro_multistart_start *s = &ms->start[k];
  cJSON *o = cJSON_CreateObject();
  if (!o) return NULL;
  int qf1 = p->objective.kind == RO_OBJ_MEAN_ABS && strcmp(p->objective.output, "a_b") == 0;
  cJSON_AddNumberToObject(o, "start", k + 1);
  cJSON_AddStringToObject(o, "kind", s->kind_name);
  cJSON_AddNumberToObject(o, "draws", s->draws);
  ro_json_add_num_(o, "rho", s->kind == RO_START_RANDOM ? s->rho : NAN);
  cJSON_AddBoolToObject(o, "converged", s->outcome.converged);
  cJSON_AddStringToObject(o, "status", ro_solve_status_name(s->outcome.status));
  if (s->error != RO_OK) cJSON_AddStringToObject(o, "error", s->message);
  else cJSON_AddNullToObject(o, "error");
  cJSON_AddNumberToObject(o, "iterations", s->outcome.iterations);
  ro_json_add_num_(o, "objective", s->outcome.objective);
  ro_json_add_num_(o, "objective_simulated", s->outcome.objective_sim);
  ro_json_add_num_(o, "qf1", qf1 ? s->outcome.objective : NAN);
  ro_json_add_num_(o, "qf1_simulated", s->outcome.qf1_sim);
  if (s->cluster) cJSON_AddNumberToObject(o, "cluster", s->cluster);
  else cJSON_AddNullToObject(o, "cluster");
  cJSON_AddBoolToObject(o, "best", k == ms->best);
  ro_json_add_num_(o, "wall_s", s->wall_s);
  ro_json_add_coeffs_(o, "initial_coefficients", s->A0, ms->ncoef);
  if (s->error == RO_OK) ro_json_add_coeffs_(o, "coefficients", s->outcome.A, ms->ncoef);
  return o;
}

/* root["multistart"] = [each start]; root["multistart_info"] = the settings and the
 * clusters. */
static int add_starts(cJSON *root, const ro_problem *p, const ro_multistart *ms)
{
  cJSON *a = cJSON_AddArrayToObject(root, "multistart");
  cJSON *info = cJSON_AddObjectToObject(root, "multistart_info");
  if (!a || !info) return 0;
  for (int k = 0; k < ms->nstarts; k++) {
    cJSON *o = start_item(p, ms, k);
    if (!o || !cJSON_AddItemToArray(a, o)) return cJSON_Delete(o), 0;
  }
  cJSON_AddNumberToObject(info, "starts", ms->nstarts);
  cJSON_AddNumberToObject(info, "seed", (double)ms->seed);
  cJSON_AddNumberToObject(info, "clusters", ms->nclusters);
  if (ms->best >= 0) cJSON_AddNumberToObject(info, "best_start", ms->best + 1);
  else cJSON_AddNullToObject(info, "best_start");
  cJSON_AddNumberToObject(info, "objective_rtol", RO_MULTISTART_OBJ_RTOL);
  cJSON_AddNumberToObject(info, "coefficient_rtol", RO_MULTISTART_COEF_RTOL);
  ro_json_add_num_(info, "wall_s", ms->t_total);
  return 1;
}

char *ro_multistart_json(const ro_problem *p, const ro_multistart *ms)
{
  cJSON *root = ro_design_tree_(p, &ms->result);
  if (root && !add_starts(root, p, ms)) {
    cJSON_Delete(root);
    return NULL;
  }
  return ro_json_text_(root);
}

ro_status ro_multistart_write_summary(const char *dir, const ro_problem *p,
                                      const ro_multistart *ms, ro_error *err)
{
  char *json = ro_multistart_json(p, ms);
  if (!json) return ro_error_set(err, RO_ERR_NOMEM, "report: out of memory");
  ro_status st = ro_write_text_(dir, "summary.json", json, err);
  ro_free(json);
  return st;
}
