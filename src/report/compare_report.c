/* The comparison of one problem's curves as JSON (report.h; docs/shooting.md section 6,
 * docs/cli.md "compare"). */
#include "railopt/report.h"
#include "report/json_util.h"
#include "railopt/alloc.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>

static void add_curve(cJSON *list, const ro_compare_curve *c)
{
  cJSON *o = cJSON_CreateObject();
  if (!o) return;
  cJSON_AddStringToObject(o, "name", c->name);
  ro_json_add_num_(o, "qf1", c->qf1);
  ro_json_add_num_(o, "objective", c->objective);
  ro_json_add_num_(o, "objective_method", c->objective_method);
  ro_json_add_num_(o, "max_abs_ab", c->max_abs_ab);
  ro_json_add_num_(o, "max_abs_jerk", c->max_abs_jerk);
  ro_json_add_num_(o, "max_abs_u", c->max_abs_u);
  ro_json_add_num_(o, "min_wheel_load", c->min_wheel_load);
  ro_json_add_num_(o, "wall_s", c->wall_s);
  cJSON_AddNumberToObject(o, "iterations", c->iterations);
  cJSON_AddNumberToObject(o, "simulations", (double)c->simulations);
  cJSON_AddBoolToObject(o, "simulation_ok", c->sim_ok);
  cJSON_AddBoolToObject(o, "converged", c->converged);
  if (c->status[0]) cJSON_AddStringToObject(o, "status", c->status);
  ro_json_add_coeffs_(o, "coefficients", c->A, c->ncoef);
  cJSON_AddItemToArray(list, o);
}

static void add_agreement(cJSON *root, const ro_compare_result *r, ro_int ncoef)
{
  cJSON *d = cJSON_AddObjectToObject(root, "difference");
  if (d) {
    ro_json_add_num_(d, "objective", r->obj_diff);
    ro_json_add_num_(d, "objective_relative", r->obj_rel_diff);
    ro_json_add_num_(d, "coefficients_max_abs", r->coef_diff_max);
    ro_json_add_coeffs_(d, "coefficients", r->coef_diff, ncoef);
  }
  cJSON *a = cJSON_AddObjectToObject(root, "agreement");
  if (!a) return;
  cJSON_AddStringToObject(a, "rule", "|J_c - J_s| <= 2 e_h + 2 e_sim; max|A_c - A_s| <= "
                          "2 max|A(h) - A(h/2)| (docs/shooting.md section 6)");
  ro_json_add_num_(a, "discretisation_error", r->disc_error);
  ro_json_add_num_(a, "simulation_error", r->sim_error);
  ro_json_add_num_(a, "objective_tolerance", r->obj_tol);
  cJSON_AddBoolToObject(a, "objective_agree", r->obj_agree);
  cJSON_AddBoolToObject(a, "mesh_check", r->mesh_checked);
  if (r->mesh_checked) {
    ro_json_add_num_(a, "h_fine", r->h_fine);
    cJSON_AddBoolToObject(a, "fine_converged", r->fine_converged);
    ro_json_add_num_(a, "objective_fine", r->obj_fine);
    ro_json_add_coeffs_(a, "coefficients_fine", r->A_fine, ncoef);
    ro_json_add_num_(a, "coefficient_tolerance", r->coef_tol);
    cJSON_AddBoolToObject(a, "coefficients_agree", r->coef_agree > 0);
  }
}

char *ro_compare_json(const ro_problem *p, const ro_compare_result *r)
{
  cJSON *root = cJSON_CreateObject(), *list;
  if (!root) return NULL;
  cJSON_AddStringToObject(root, "problem", p->name);
  ro_json_add_path_(root, "file", p->path);
  if (p->case_number) cJSON_AddNumberToObject(root, "case", p->case_number);
  ro_json_add_vehicle_(root, p);
  cJSON_AddStringToObject(root, "objective_kind", ro_objective_name(p->objective.kind));
  cJSON_AddStringToObject(root, "objective_output", p->objective.output);
  cJSON_AddNumberToObject(root, "verify_rtol", p->verify_rtol);
  if ((list = cJSON_AddArrayToObject(root, "curves")))
    for (int k = 0; k < RO_CMP_N; k++) add_curve(list, &r->curve[k]);
  ro_json_add_num_(root, "ratio_opt_parabola", r->ratio_opt_parabola);
  ro_json_add_num_(root, "ratio_opt_standard", r->ratio_opt_standard);
  ro_json_add_num_(root, "ratio_shoot_parabola", r->ratio_shoot_parabola);
  ro_json_add_num_(root, "ratio_shoot_standard", r->ratio_shoot_standard);
  add_agreement(root, r, r->curve[RO_CMP_COLLOCATION].ncoef);
  cJSON_AddBoolToObject(root, "agree", r->agree);
  cJSON_AddStringToObject(root, "verdict", r->verdict);
  return ro_json_text_(root);
}
