/* `railopt compare` as a library call (compare.h; docs/shooting.md section 6): the
 * parabola, the standard curve, the collocation and the shooting optimum of one
 * problem, all re-simulated at verify_rtol, and the agreement of the two optima. */
#include "railopt/compare.h"
#include "railopt/alloc.h"
#include "railopt/model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

ro_compare_options ro_compare_options_default(void)
{
  ro_compare_options o;
  o.shoot = ro_shoot_options_default();
  o.mesh_check = 1;
  return o;
}

static void fill_sim(ro_compare_curve *c, const ro_sim_result *s, const ro_objective_spec *o)
{
  c->sim_ok = s->ok;
  c->objective = s->ok ? ro_sim_objective(s, o) : NAN;
  c->qf1 = s->ok ? s->qf1 : NAN;
  c->max_abs_ab = s->max_abs_ab;
  c->max_abs_jerk = s->max_abs_jerk;
  c->max_abs_u = s->max_abs_u;
  c->min_wheel_load = s->min_wheel_load;
}

/* A fixed curve (parabola or standard of the problem's degree and length). */
static ro_status fixed_curve(const ro_problem *p, const ro_model *m, int standard,
                             ro_compare_curve *c, ro_error *err)
{
  ro_route r = p->route;
  int n = p->route.curve.degree;
  ro_status st = standard ? ro_curve_standard(n, &r.curve, err) : ro_curve_parabola(n, &r.curve, err);
  if (st != RO_OK) return st;
  ro_sim_settings s = ro_design_sim_settings(p, m, p->verify_rtol);
  ro_sim_result sr;
  st = ro_sim_run(m, &r, &s, &sr, err);
  if (st != RO_OK) return st;
  snprintf(c->name, sizeof c->name, "%s", standard ? "standard" : "parabola");
  fill_sim(c, &sr, &p->objective);
  c->converged = 1;
  c->objective_method = NAN;
  c->ncoef = r.curve.ncoef;
  memcpy(c->A, r.curve.A, sizeof c->A);
  c->simulations = 1;
  c->wall_s = sr.wall_s;
  ro_sim_result_clear(&sr);
  return RO_OK;
}

static void fill_optimum(ro_compare_curve *c, const char *name, const ro_design_result *r,
                         const ro_objective_spec *o)
{
  snprintf(c->name, sizeof c->name, "%s", name);
  fill_sim(c, &r->sim_opt, o);
  c->converged = r->converged;
  snprintf(c->status, sizeof c->status, "%s", r->converged ? "converged"
                                                           : ro_solve_status_name(r->info.status));
  c->objective = r->objective_sim;
  c->objective_method = r->objective;
  c->ncoef = r->ncoef;
  memcpy(c->A, r->A, sizeof c->A);
  c->iterations = r->info.iterations;
  c->simulations = r->n_sim;
  c->wall_s = r->t_total;
}

/* Collocation on the problem's mesh (and, for the mesh check, on the mesh halved). */
static ro_status collocation(const ro_problem *p, ro_compare_result *res, ro_error *err)
{
  ro_problem q = *p;
  q.solver.progress = 0;
  ro_design_result r;
  ro_status st = ro_design_solve(&q, NULL, NULL, NULL, &r, err);
  if (st == RO_OK) {
    fill_optimum(&res->curve[RO_CMP_COLLOCATION], "collocation", &r, &p->objective);
    res->disc_error = fabs(r.objective - r.objective_sim);  /* e_h (compare.h) */
  }
  ro_design_result_clear(&r);
  return st;
}

static ro_status mesh_check(const ro_problem *p, ro_compare_result *res, ro_error *err)
{
  ro_problem q = *p;
  q.solver.progress = 0;
  q.mesh.h_max *= 0.5, q.mesh.h_min *= 0.5;
  ro_design_result r;
  ro_status st = ro_design_solve(&q, NULL, NULL, NULL, &r, err);
  if (st == RO_OK) {
    res->mesh_checked = 1;
    res->h_fine = q.mesh.h_max;
    res->fine_converged = r.converged;
    res->obj_fine = r.objective_sim;
    memcpy(res->A_fine, r.A, sizeof res->A_fine);
  }
  ro_design_result_clear(&r);
  return st;
}

static ro_status shooting(const ro_problem *p, const ro_shoot_options *o, ro_compare_result *res,
                          ro_error *err)
{
  ro_design_result r;
  ro_status st = ro_shoot_solve(p, o, NULL, NULL, &r, err);
  if (st == RO_OK) fill_optimum(&res->curve[RO_CMP_SHOOTING], "shooting", &r, &p->objective);
  ro_design_result_clear(&r);
  return st;
}

/* Ratios, differences and the agreement rules of compare.h. */
static void judge(const ro_problem *p, ro_compare_result *res)
{
  const ro_compare_curve *par = &res->curve[RO_CMP_PARABOLA], *std = &res->curve[RO_CMP_STANDARD];
  const ro_compare_curve *c = &res->curve[RO_CMP_COLLOCATION], *s = &res->curve[RO_CMP_SHOOTING];
  res->ratio_opt_parabola = c->objective / par->objective;
  res->ratio_opt_standard = c->objective / std->objective;
  res->ratio_shoot_parabola = s->objective / par->objective;
  res->ratio_shoot_standard = s->objective / std->objective;
  res->obj_diff = c->objective - s->objective;
  res->obj_rel_diff = res->obj_diff / s->objective;
  res->coef_diff_max = 0.0;
  double dmesh = 0.0;
  for (ro_int i = 0; i < c->ncoef; i++) {
    res->coef_diff[i] = c->A[i] - s->A[i];
    res->coef_diff_max = fmax(res->coef_diff_max, fabs(res->coef_diff[i]));
    dmesh = fmax(dmesh, fabs(c->A[i] - res->A_fine[i]));
  }
  res->sim_error = RO_COMPARE_SIM_FACTOR * p->verify_rtol * fabs(s->objective);
  res->obj_tol = 2.0 * res->disc_error + 2.0 * res->sim_error;
  res->obj_agree = fabs(res->obj_diff) <= res->obj_tol;
  res->coef_tol = res->mesh_checked ? 2.0 * dmesh : NAN;
  res->coef_agree = res->mesh_checked ? res->coef_diff_max <= res->coef_tol : -1;
}

static void verdict(ro_compare_result *res)
{
  const ro_compare_curve *c = &res->curve[RO_CMP_COLLOCATION], *s = &res->curve[RO_CMP_SHOOTING];
  int conv = c->converged && s->converged && (!res->mesh_checked || res->fine_converged);
  res->agree = conv && res->obj_agree && res->coef_agree != 0;
  char *v = res->verdict;
  size_t n = sizeof res->verdict;
  if (!conv)
    snprintf(v, n, "not comparable: %s did not converge (collocation %s, shooting %s%s)",
             !c->converged ? "the collocation" : !s->converged ? "the shooting" : "the mesh check",
             c->status, s->status, res->mesh_checked && !res->fine_converged ? ", mesh check failed" : "");
  else if (!res->obj_agree)
    snprintf(v, n, "the optima DISAGREE: objectives differ by %.3e (%.2e relative), more than "
             "2 e_h + 2 e_sim = %.3e", res->obj_diff, res->obj_rel_diff, res->obj_tol);
  else if (res->coef_agree == 0)
    snprintf(v, n, "the objectives agree (difference %.3e <= %.3e) but the coefficients DISAGREE: "
             "max difference %.4g > 2 x mesh difference %.4g", res->obj_diff, res->obj_tol,
             res->coef_diff_max, res->coef_tol);
  else
    snprintf(v, n, "the optima agree to the discretisation error: objectives differ by %.3e "
             "<= %.3e%s", res->obj_diff, res->obj_tol,
             res->coef_agree > 0 ? ", coefficients within 2 x the mesh difference" :
                                   " (coefficients not checked: no mesh check)");
}

ro_status ro_compare_run(const ro_problem *p, const ro_compare_options *opt,
                         ro_compare_result *res, ro_error *err)
{
  ro_compare_options dflt = ro_compare_options_default();
  if (!opt) opt = &dflt;
  memset(res, 0, sizeof *res);
  if (p->nscen > 0) /* its table holds one vehicle's figures */
    return ro_error_set(err, RO_ERR_UNSUPPORTED, "%s:%d: [scenario %s]: compare is for one "
                        "vehicle, not %d scenarios (allowed: a problem with [vehicle]; "
                        "`railopt solve` and `railopt simulate --coefficients` report each "
                        "scenario)", p->path, p->scen[0].line, p->scen[0].name, (int)p->nscen);
  if (p->route.curve.family != RO_FAM_POLY) /* the standard curve of the degree */
    return ro_error_set(err, RO_ERR_INPUT, "%s: [curve] family = %s: compare needs the "
                        "polynomial family (allowed: polynomial)", p->path,
                        ro_family_name(p->route.curve.family));
  ro_model *m = NULL;
  ro_status st = ro_problem_model(p, &m, err);
  if (st == RO_OK) st = fixed_curve(p, m, 0, &res->curve[RO_CMP_PARABOLA], err);
  if (st == RO_OK) st = fixed_curve(p, m, 1, &res->curve[RO_CMP_STANDARD], err);
  ro_model_free(m);
  /* shooting first: it rejects what it cannot solve at once */
  if (st == RO_OK) st = shooting(p, &opt->shoot, res, err);
  if (st == RO_OK) st = collocation(p, res, err);
  if (st == RO_OK && opt->mesh_check) st = mesh_check(p, res, err);
  if (st != RO_OK) return st;
  judge(p, res);
  verdict(res);
  return RO_OK;
}
