/* Report of a solve: JSON summary and CSV files, written atomically (report.h;
 * docs/cli.md, "Output folders"). */
#include "railopt/report.h"
#include "report/json_util.h"
#include "railopt/alloc.h"
#include "railopt/fileio.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* The objective is QF1: mean |a_b| (with scenarios: of the objective scenarios, weighted). */
static int is_qf1(const ro_problem *p)
{
  const char *dot = strchr(p->objective.output, '.'), *o = dot && p->nscen ? dot + 1 : p->objective.output;
  if (p->objective.nterm > 0 && p->nscen == 0) return 0; /* [objective] terms: a sum */
  return p->objective.kind == RO_OBJ_MEAN_ABS && strcmp(o, "a_b") == 0;
}

/* "scenarios": each one's name, speed, a_unb, weight, role, qf1 and qf1_simulated
 * (docs/cli.md). */
static void json_scenarios(cJSON *root, const ro_problem *p, const ro_design_result *r)
{
  cJSON *a = p->nscen ? cJSON_AddArrayToObject(root, "scenarios") : NULL;
  for (ro_int i = 0; a && i < p->nscen && i < r->nscen; i++) {
    cJSON *o = cJSON_CreateObject();
    if (!o || !cJSON_AddItemToArray(a, o)) {
      cJSON_Delete(o);
      return;
    }
    cJSON_AddStringToObject(o, "name", p->scen[i].name);
    cJSON_AddNumberToObject(o, "speed", p->scen[i].v);
    ro_json_add_num_(o, "a_unb", ro_problem_a_unb_at(p, p->scen[i].v));
    cJSON_AddNumberToObject(o, "weight", p->scen[i].weight);
    cJSON_AddStringToObject(o, "role", p->scen[i].role == RO_ROLE_OBJECTIVE ? "objective" : "constraint");
    ro_json_add_num_(o, "qf1", r->scen[i].qf1);
    ro_json_add_num_(o, "qf1_simulated", r->scen[i].qf1_sim);
  }
}

/* sum_i w_i QF1_i of the objective scenarios' own CVODES runs (the weighted sum), or
 * max_i w_i QF1_i (combine = worst). */
static double scenarios_sum(const ro_problem *p, const ro_design_result *r)
{
  double f = p->objective.worst ? -HUGE_VAL : 0.0;
  for (ro_int i = 0; i < p->nscen && i < r->nscen; i++) {
    if (p->scen[i].role != RO_ROLE_OBJECTIVE) continue;
    double j = p->scen[i].weight * r->scen[i].qf1_sim;
    f = p->objective.worst ? fmax(f, j) : f + j;
  }
  return r->nscen ? f : NAN;
}

/* "qf1" and "qf1_simulated": the combined objective (the objective scenario's, or the
 * weighted sum of several) with scenarios. */
static void json_qf1(cJSON *root, const ro_problem *p, const ro_design_result *r)
{
  double w = p->nscen && !p->objective.nterm ? p->scen[p->scen_obj].weight : 1.0;
  double sim = p->nscen ? (r->nscen ? r->scen[p->scen_obj].qf1_sim : NAN)
                        : (r->sim_opt.ok ? r->sim_opt.qf1 : NAN);
  if (p->nscen && p->objective.nterm) /* the weighted sum of the scenarios' own runs */
    sim = scenarios_sum(p, r);
  ro_json_add_num_(root, "qf1", is_qf1(p) ? w * r->objective : NAN); /* QF1 only if it is the objective */
  ro_json_add_num_(root, "qf1_simulated", w * sim);
  json_scenarios(root, p, r);
}

static void json_verification(cJSON *root, const ro_design_result *r)
{
  cJSON *v = cJSON_AddObjectToObject(root, "verification");
  if (!v) return;
  ro_json_add_num_(v, "defect_max", r->check.defect_max);
  ro_json_add_num_(v, "path_bound_violation", r->check.bound_viol);
  ro_json_add_num_(v, "variable_bound_violation", r->check.var_bound_viol);
  ro_json_add_num_(v, "objective_recomputed", r->check.objective);
  ro_json_add_num_(v, "objective_nlp", r->check.objective_nlp);
  ro_json_add_num_(v, "objective_simulated", r->objective_sim);
  ro_json_add_num_(v, "objective_relative_difference", r->objective_rel_diff);
  cJSON_AddBoolToObject(v, "simulation_ok", r->sim_opt.ok);
  if (!r->sim_opt.ok) cJSON_AddStringToObject(v, "simulation_message", r->sim_opt.message);
  ro_json_add_num_(v, "max_abs_ab", r->sim_opt.max_abs_ab);
  ro_json_add_num_(v, "max_abs_u", r->sim_opt.max_abs_u);
  ro_json_add_num_(v, "min_wheel_load", r->sim_opt.min_wheel_load);
  ro_json_add_num_(v, "max_yq", r->sim_opt.max_yq);
  ro_json_add_num_(v, "kkt_primal", r->info.kkt_primal);
  ro_json_add_num_(v, "kkt_dual", r->info.kkt_dual);
  ro_json_add_num_(v, "kkt_complementarity", r->info.kkt_compl);
}

static const char *const form_names[] = {"slacks", "band", "exact"}; /* ro_mesh_form */

static cJSON *mesh_item(const ro_mesh_record *m)
{
  cJSON *o = cJSON_CreateObject();
  if (!o) return NULL;
  cJSON_AddNumberToObject(o, "intervals", m->nintervals);
  cJSON_AddNumberToObject(o, "variables", m->nvar);
  cJSON_AddStringToObject(o, "abs_form", form_names[m->form]);
  cJSON_AddBoolToObject(o, "warm_start", m->warm);
  cJSON_AddStringToObject(o, "status", ro_solve_status_name(m->status));
  cJSON_AddNumberToObject(o, "iterations", m->iterations);
  ro_json_add_num_(o, "objective", m->objective);
  ro_json_add_num_(o, "objective_error_estimate", m->err_objective);
  ro_json_add_num_(o, "state_error_estimate", m->err_state);
  ro_json_add_num_(o, "wall_s", m->wall_s);
  return o;
}

/* The error estimates beside the true errors, and every NLP of the solve
 * (docs/cli.md, "railopt solve"). */
static void json_mesh(cJSON *root, const ro_design_result *r)
{
  ro_json_add_num_(root, "objective_error_estimate", r->err_objective);
  ro_json_add_num_(root, "objective_error_true", r->objective_rel_diff);
  ro_json_add_num_(root, "objective_estimated_exact",
                   isfinite(r->err_objective) ? r->estimate.objective + r->estimate.error : NAN);
  ro_json_add_num_(root, "state_error_estimate", r->err_state);
  cJSON *m = cJSON_AddObjectToObject(root, "mesh_refinement");
  if (!m) return;
  cJSON_AddNumberToObject(m, "mesh_tol", r->mesh_tol);
  cJSON_AddBoolToObject(m, "reached", r->mesh_reached);
  cJSON_AddNumberToObject(m, "final_intervals", r->sizes.nintervals);
  cJSON *a = cJSON_AddArrayToObject(m, "nlps");
  for (int k = 0; a && k < r->nmesh; k++) cJSON_AddItemToArray(a, mesh_item(&r->mesh[k]));
}

static void json_times(cJSON *root, const ro_design_result *r)
{
  cJSON *t = cJSON_AddObjectToObject(root, "timings_s");
  if (!t) return;
  ro_json_add_num_(t, "setup", r->t_setup);
  ro_json_add_num_(t, "initial_simulation", r->t_guess);
  ro_json_add_num_(t, "transcription", r->t_transcription);
  ro_json_add_num_(t, "ipopt", r->t_solve);
  ro_json_add_num_(t, "ipopt_callbacks", r->info.t_callbacks);
  ro_json_add_num_(t, "ipopt_hessian", r->info.t_hess);
  ro_json_add_num_(t, "ipopt_linear_algebra_and_rest", r->info.t_solver);
  ro_json_add_num_(t, "verification", r->t_verify);
  ro_json_add_num_(t, "total", r->t_total);
}

static void json_nlp(cJSON *root, const ro_problem *p, const ro_design_result *r)
{
  cJSON *n = cJSON_AddObjectToObject(root, "nlp");
  if (!n) return;
  cJSON_AddNumberToObject(n, "variables", r->sizes.nvar);
  cJSON_AddNumberToObject(n, "constraints", r->sizes.ncon);
  cJSON_AddNumberToObject(n, "jacobian_nonzeros", r->sizes.nnz_jac);
  cJSON_AddNumberToObject(n, "hessian_nonzeros", r->sizes.nnz_hess);
  cJSON_AddNumberToObject(n, "intervals", r->sizes.nintervals);
  cJSON_AddNumberToObject(n, "points", r->sizes.npoints);
  cJSON_AddStringToObject(n, "scheme", ro_scheme_name(p->mesh.scheme));
  cJSON_AddNumberToObject(n, "h_max", p->mesh.h_max);
  cJSON_AddNumberToObject(n, "h_min", p->mesh.h_min);
  cJSON_AddStringToObject(n, "hessian", ro_hessian_name(p->solver.hessian));
  cJSON_AddStringToObject(n, "hessian_used", r->hessian_used);
}

/* The feasibility phase (docs/collocation.md 15): whether it ran, its outcome, the
 * conflict and each bound's need; null when it did not run. */
static void add_feasibility(cJSON *root, const ro_problem *p, const ro_design_result *r)
{
  const ro_feasibility *F = &r->feas;
  if (!F->ran) {
    cJSON_AddNullToObject(root, "feasibility");
    return;
  }
  cJSON *f = cJSON_AddObjectToObject(root, "feasibility");
  if (!f) return;
  cJSON_AddStringToObject(f, "status", ro_solve_status_name(F->status));
  cJSON_AddNumberToObject(f, "iterations", F->iterations);
  cJSON_AddNumberToObject(f, "wall_s", F->wall_s);
  cJSON_AddNumberToObject(f, "h", F->h);
  cJSON_AddBoolToObject(f, "conflict", F->conflict);
  if (F->message[0]) cJSON_AddStringToObject(f, "message", F->message);
  else cJSON_AddNullToObject(f, "message");
  cJSON *v = cJSON_AddObjectToObject(f, "violation");
  for (ro_int b = 0; v && b < p->nbounds; b++) {
    cJSON *o = cJSON_AddObjectToObject(v, p->bounds[b].name);
    if (o) cJSON_AddNumberToObject(o, "below_lo", F->viol_lo[b]);
    if (o) cJSON_AddNumberToObject(o, "above_hi", F->viol_hi[b]);
  }
}

/* The summary of one result as a JSON tree; NULL when out of memory. */
cJSON *ro_design_tree_(const ro_problem *p, const ro_design_result *r)
{
  cJSON *root = cJSON_CreateObject();
  if (!root) return NULL;
  cJSON_AddStringToObject(root, "problem", p->name);
  ro_json_add_path_(root, "file", p->path);
  if (p->case_number) cJSON_AddNumberToObject(root, "case", p->case_number);
  ro_json_add_vehicle_(root, p);
  cJSON_AddStringToObject(root, "method", r->method[0] ? r->method : "collocation");
  if (r->hint[0]) cJSON_AddStringToObject(root, "hint", r->hint);
  else cJSON_AddNullToObject(root, "hint");
  add_feasibility(root, p, r);
  cJSON_AddStringToObject(root, "status", r->converged ? "converged" : ro_solve_status_name(r->info.status));
  cJSON_AddBoolToObject(root, "converged", r->converged);
  cJSON_AddStringToObject(root, "ipopt_status", r->info.ipopt_status_name);
  cJSON_AddNumberToObject(root, "iterations", r->info.iterations);
  cJSON_AddStringToObject(root, "objective_kind", ro_objective_name(p->objective.kind));
  cJSON_AddStringToObject(root, "objective_output", p->objective.output);
  ro_json_add_num_(root, "objective", r->objective);
  ro_json_add_num_(root, "objective_simulated", r->objective_sim);
  ro_json_add_num_(root, "objective_initial_simulated", r->objective_init_sim);
  json_qf1(root, p, r);
  ro_json_add_num_(root, "qf1_initial_simulated", r->sim_init.ok ? r->sim_init.qf1 : NAN);
  ro_json_add_pct_(root, &r->sim_opt.pct);
  cJSON_AddStringToObject(root, "curve_family", ro_family_name(p->route.curve.family));
  ro_json_add_knots_(root, &p->route.curve);
  ro_json_add_curve_coeffs_(root, "coefficients", &p->route.curve, r->A, r->ncoef);
  ro_json_add_curve_coeffs_(root, "initial_coefficients", &p->route.curve, r->A0, r->ncoef);
  ro_json_add_num_(root, "l0", r->l0);
  cJSON *len = cJSON_AddObjectToObject(root, "length");
  if (len) { /* docs/problem-file.md, "Free length" */
    cJSON_AddBoolToObject(len, "free", r->length_free);
    ro_json_add_num_(len, "l0", r->l0);
    ro_json_add_num_(len, "min", r->length_free ? p->l0_min : r->l0);
    ro_json_add_num_(len, "max", r->length_free ? p->l0_max : r->l0);
    ro_json_add_num_(len, "cost_per_m", r->length_free ? p->length_cost : 0.0);
    ro_json_add_num_(len, "cost", r->length_cost);
    ro_json_add_num_(len, "arc", p->route.La - (r->length_free ? r->l0 - p->route.l0 : 0.0));
  }
  cJSON *bc = cJSON_AddObjectToObject(root, "bc_residuals");
  for (ro_int k = 0; bc && k < r->nbc; k++) ro_json_add_num_(bc, r->bc_name[k], r->bc_res[k]);
  ro_json_add_num_(root, "kkt_error", r->info.kkt_error);
  ro_json_add_num_(root, "ipopt_inf_pr", r->info.inf_pr);
  ro_json_add_num_(root, "ipopt_inf_du", r->info.inf_du);
  ro_json_add_num_(root, "ipopt_obj_scaling", r->info.obj_scaling);
  ro_json_add_num_(root, "wall_s", r->t_total);
  cJSON_AddNumberToObject(root, "peak_rss_kb", (double)r->peak_rss_kb);
  cJSON *sim = cJSON_AddObjectToObject(root, "simulations");
  if (sim) {
    cJSON_AddNumberToObject(sim, "total", (double)r->n_sim);
    cJSON_AddNumberToObject(sim, "with_sensitivities", (double)r->n_sim_sens);
    ro_json_add_num_(sim, "wall_s", r->t_sim);
  }
  json_mesh(root, r);
  json_nlp(root, p, r);
  json_verification(root, r);
  json_times(root, r);
  ro_json_add_sensitivity_(root, p, r);
  return root;
}

char *ro_design_json(const ro_problem *p, const ro_design_result *r,
                     const ro_design_result *polish)
{
  cJSON *root = ro_design_tree_(p, r), *pol = polish ? ro_design_tree_(p, polish) : NULL;
  int ok = root && (!polish || (pol && cJSON_AddItemToObject(root, "polish", pol)));
  if (!ok) {
    cJSON_Delete(pol);
    cJSON_Delete(root);
    return NULL;
  }
  return ro_json_text_(root);
}

/* Start writing dir/name atomically. */
static ro_status open_in(const char *dir, const char *name, ro_afile **f, ro_error *err)
{
  char path[1200];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return ro_afile_open(path, f, err);
}

ro_status ro_write_text_(const char *dir, const char *name, const char *text,
                            ro_error *err)
{
  ro_afile *f;
  ro_status st = open_in(dir, name, &f, err);
  if (st != RO_OK) return st;
  fputs(text, f->fp);
  fputc('\n', f->fp);
  return ro_afile_commit(f, err);
}

static ro_status write_solution(const char *dir, const ro_colloc_traj *t, ro_error *err)
{
  ro_afile *f;
  ro_status st = open_in(dir, "solution.csv", &f, err);
  if (st != RO_OK) return st;
  fprintf(f->fp, "s,side");
  for (ro_int k = 0; k < t->nx; k++) fprintf(f->fp, ",%s", t->x_names[k]);
  for (ro_int k = 0; k < t->ny; k++) fprintf(f->fp, ",%s", t->y_names[k]);
  fputc('\n', f->fp);
  for (ro_int i = 0; i < t->n; i++) {
    fprintf(f->fp, "%.10g,%d", t->s[i], t->side[i]);
    for (ro_int k = 0; k < t->nx; k++) fprintf(f->fp, ",%.12g", t->x[i * t->nx + k]);
    for (ro_int k = 0; k < t->ny; k++) fprintf(f->fp, ",%.12g", t->y[i * t->ny + k]);
    fputc('\n', f->fp);
  }
  return ro_afile_commit(f, err);
}

static ro_status write_history(const char *dir, const ro_solve_info *info, ro_error *err)
{
  ro_afile *f;
  ro_status st = open_in(dir, "history.csv", &f, err);
  if (st != RO_OK) return st;
  fprintf(f->fp, "iter,restoration,objective,inf_pr,inf_du,mu,d_norm,alpha_pr,alpha_du,wall_s\n");
  for (int k = 0; k < info->nhist; k++) {
    const ro_iter *it = &info->hist[k];
    fprintf(f->fp, "%d,%d,%.12g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6f\n", it->iter, it->restoration,
            it->obj, it->inf_pr, it->inf_du, it->mu, it->d_norm, it->alpha_pr, it->alpha_du,
            it->wall_s);
  }
  return ro_afile_commit(f, err);
}

/* The files of a solve folder, the commit marker first (ro_outdir_clean); polish/'s
 * marker too, since a new solve makes an earlier polish stale. */
static const char *const design_files[] = {"summary.json", "solution.csv", "simulation.csv",
                                           "history.csv", "warm_start.json",
                                           "polish/summary.json"};

ro_status ro_design_write_files(const char *dir, const ro_design_result *r, ro_error *err)
{
  ro_status st = ro_outdir_clean(dir, design_files,
                                 (int)(sizeof design_files / sizeof design_files[0]), err);
  if (st == RO_OK && r->traj.n) st = write_solution(dir, &r->traj, err);
  if (st == RO_OK) st = write_history(dir, &r->info, err);
  if (st == RO_OK && r->sim_opt.traj.n) {
    char path[1200];
    snprintf(path, sizeof path, "%s/simulation.csv", dir);
    st = ro_sim_write_csv(path, (const char *const *)r->traj.x_names,
                          (const char *const *)r->traj.y_names, &r->sim_opt, err);
  }
  return st;
}

ro_status ro_design_write_summary(const char *dir, const ro_problem *p,
                                  const ro_design_result *r, ro_error *err)
{
  char *json = ro_design_json(p, r, NULL);
  if (!json) return ro_error_set(err, RO_ERR_NOMEM, "report: out of memory");
  ro_status st = ro_write_text_(dir, "summary.json", json, err);
  ro_free(json);
  return st;
}

ro_status ro_design_write(const char *dir, const ro_problem *p, const ro_design_result *r,
                          ro_error *err)
{
  ro_status st = ro_design_write_files(dir, r, err);
  return st == RO_OK ? ro_design_write_summary(dir, p, r, err) : st; /* the marker last */
}
