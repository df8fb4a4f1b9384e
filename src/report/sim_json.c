/* The summary of one simulation as JSON (report.h, ro_sim_json; `railopt simulate
 * --json`, read back by the sweep). */
#include "railopt/report.h"
#include "report/json_util.h"
#include "railopt/alloc.h"

#include <math.h>
#include <string.h>

/* The figures of a completed run: NaN for a failed one (they cover part of the route). */
static void json_figures(cJSON *o, const ro_sim_result *r)
{
  ro_json_add_num_(o, "qf1", r->ok ? r->qf1 : NAN);
  ro_json_add_num_(o, "qf1_at", r->ok ? r->qf1_at : NAN);
  ro_json_add_num_(o, "ms_ab", r->ok ? r->ms_ab : NAN);
  ro_json_add_num_(o, "max_abs_ab", r->max_abs_ab);
  ro_json_add_num_(o, "max_abs_jerk", r->max_abs_jerk);
  ro_json_add_num_(o, "max_abs_u", r->max_abs_u);
  ro_json_add_num_(o, "min_wheel_load", r->min_wheel_load);
  ro_json_add_num_(o, "max_yq", r->max_yq);
  ro_json_add_num_(o, "s_fail", r->ok ? NAN : r->s_fail);
  ro_json_add_pct_(o, &r->pct);
}

/* The scenarios' own runs sc[p->nscen] combined into *c (a copy of the stacked run r
 * for the rest): weighted sums over the objective scenarios, the worst of the extremes,
 * not ok if one failed (report.h, ro_sim_json). */
static void combine(const ro_problem *p, const ro_sim_result *r, const ro_sim_result *sc,
                    ro_sim_result *c)
{
  *c = *r;
  c->qf1 = c->qf1_at = c->ms_ab = 0.0;
  c->max_abs_ab = c->max_abs_jerk = c->max_abs_u = c->max_yq = 0.0;
  c->min_wheel_load = INFINITY;
  for (ro_int i = p->nscen - 1; i >= 0; i--) { /* the first failed run's message last */
    const ro_sim_result *s = &sc[i];
    double w = p->scen[i].role == RO_ROLE_OBJECTIVE ? p->scen[i].weight : 0.0;
    c->qf1 += w * s->qf1, c->qf1_at += w * s->qf1_at, c->ms_ab += w * s->ms_ab;
    c->max_abs_ab = fmax(c->max_abs_ab, s->max_abs_ab);
    c->max_abs_jerk = fmax(c->max_abs_jerk, s->max_abs_jerk);
    c->max_abs_u = fmax(c->max_abs_u, s->max_abs_u), c->max_yq = fmax(c->max_yq, s->max_yq);
    c->min_wheel_load = fmin(c->min_wheel_load, s->min_wheel_load);
    if (!s->ok) c->ok = 0, c->s_fail = s->s_fail, memcpy(c->message, s->message, sizeof c->message);
  }
}

/* "scenarios": each one's own run sc[i] (report.h, ro_sim_json). */
static void json_scenarios(cJSON *root, const ro_problem *p, const ro_sim_result *sc)
{
  cJSON *a = cJSON_AddArrayToObject(root, "scenarios");
  for (ro_int i = 0; a && i < p->nscen; i++) {
    const ro_scenario *c = &p->scen[i];
    cJSON *o = cJSON_CreateObject();
    if (!o || !cJSON_AddItemToArray(a, o)) {
      cJSON_Delete(o);
      return;
    }
    cJSON_AddStringToObject(o, "name", c->name);
    ro_json_add_num_(o, "speed", c->v);
    ro_json_add_num_(o, "weight", c->weight);
    cJSON_AddStringToObject(o, "role", c->role == RO_ROLE_OBJECTIVE ? "objective" : "constraint");
    ro_json_add_num_(o, "a_unb", ro_problem_a_unb_at(p, c->v));
    cJSON_AddStringToObject(o, "status", sc[i].ok ? "completed" : "failed");
    cJSON_AddStringToObject(o, "message", sc[i].message);
    json_figures(o, &sc[i]);
    cJSON_AddNumberToObject(o, "steps", (double)sc[i].steps);
    ro_json_add_num_(o, "wall_s", sc[i].wall_s);
  }
}

char *ro_sim_json(const ro_problem *p, const char *curve, const ro_sim_result *r0,
                  const ro_sim_result *scen, const char *trajectory)
{
  ro_sim_result all;
  const ro_sim_result *r = r0;
  if (p->nscen && scen) combine(p, r0, scen, &all), r = &all;
  cJSON *o = cJSON_CreateObject();
  if (!o) return NULL;
  cJSON_AddStringToObject(o, "status", r->ok ? "completed" : "failed");
  cJSON_AddStringToObject(o, "message", r->message);
  cJSON_AddStringToObject(o, "problem", p->name);
  cJSON_AddStringToObject(o, "curve", curve);
  ro_json_add_num_(o, "speed", p->v);
  ro_json_add_num_(o, "rtol", p->sim.rtol);
  cJSON_AddStringToObject(o, "objective_kind", ro_objective_name(p->objective.kind));
  cJSON_AddStringToObject(o, "objective_output", p->objective.output);
  ro_json_add_num_(o, "objective", r0->ok ? ro_sim_objective(r0, &p->objective) : NAN);
  json_figures(o, r);
  cJSON_AddNumberToObject(o, "steps", (double)r->steps);
  cJSON_AddNumberToObject(o, "rhs", (double)r->nrhs);
  cJSON_AddNumberToObject(o, "jacobians", (double)r->njac);
  ro_json_add_num_(o, "wall_s", r->wall_s);
  cJSON_AddStringToObject(o, "trajectory", trajectory);
  if (p->nscen && scen) json_scenarios(o, p, scen);
  return ro_json_text_(o);
}
