/* `railopt solve` as a library call (pipeline.h; docs/collocation.md): starting curve ->
 * CVODES simulation (initial guess) -> design OCP -> collocation NLP -> Ipopt ->
 * independent verification. */
#include "pipeline/pipeline_impl.h"
#include "solve_impl.h"
#include "railopt/alloc.h"
#include "railopt/benchmarks.h"
#include "railopt/design.h"
#include "railopt/model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The starting curve of a polynomial problem and its boundary conditions; the start is
 * projected onto the conditions (z0 = N^T (A0 - A_p)). */
static ro_status start_curve(solve_ctx *c, ro_design_result *res, ro_error *err)
{
  const ro_problem *p = c->p;
  c->route = p->route;
  if (!ro_curve_has_coeffs(&p->route.curve)) return RO_OK;
  int n = p->route.curve.degree, poly = p->route.curve.family == RO_FAM_POLY;
  ro_status st = RO_OK; /* a spline starts from the reader's curve (its ramp f = x) */
  if (poly && p->initial == RO_INIT_STANDARD) st = ro_curve_standard(n, &c->route.curve, err);
  if (poly && p->initial == RO_INIT_PARABOLA) st = ro_curve_parabola(n, &c->route.curve, err);
  if (st != RO_OK) return st;
  if (c->warm && c->warm->ncoef != c->route.curve.ncoef)
    return ro_error_set(err, RO_ERR_INPUT, "%s: the warm start's curve has %d coefficients, this "
                        "problem's %d", p->path, c->warm->ncoef, c->route.curve.ncoef);
  if (c->warm) memcpy(c->route.curve.A, c->warm->A, sizeof(double) * (size_t)c->warm->ncoef);
  st = ro_bc_setup_curve(p->bc, p->nbc, &c->route.curve, p->route.R, p->route.l0, &c->bc, err);
  if (st != RO_OK) return st;
  res->ncoef = c->route.curve.ncoef;
  res->nz = c->bc->nfree;
  ro_bc_project(c->bc, c->route.curve.A, res->z);
  ro_bc_coeffs(c->bc, res->z, c->route.curve.A);
  memcpy(res->A0, c->route.curve.A, sizeof(double) * (size_t)res->ncoef);
  return RO_OK;
}

/* A free length needs conditions that do not depend on l0: k^(j) = 0 for j >= 1 (the
 * shape-unit right-hand side k^(j) R l0^j then stays 0). */
static ro_status length_free_bc(const ro_problem *p, ro_error *err)
{
  for (ro_int i = 0; i < p->nbc; i++)
    if (p->bc[i].order >= 1 && p->bc[i].value != 0.0)
      return ro_error_set(err, RO_ERR_INPUT, "%s:%d: [boundary]: a condition k^(%d) = %g "
                          "depends on l0 (allowed with length = free: k^(j) = 0 for j >= 1)",
                          p->path, p->bc_line[i], p->bc[i].order, p->bc[i].value);
  return RO_OK;
}

ro_status ro_solve_setup(solve_ctx *c, ro_design_result *res, ro_error *err)
{
  const ro_problem *p = c->p;
  ro_status st = ro_problem_model(p, &c->model, err);
  if (st == RO_OK && p->length_free) st = length_free_bc(p, err);
  if (st == RO_OK) st = start_curve(c, res, err);
  res->length_free = p->length_free, res->l0 = p->route.l0;
  if (p->length_free) res->z[res->nz] = p->route.l0; /* the start of l0 */
  return st;
}

/* The objective integrand's power of S' (design.h, ro_design_length). */
static double length_power(ro_objective_kind k)
{
  return k == RO_OBJ_MEAN_SQUARE ? 0.5 : k == RO_OBJ_MAX_ABS ? 0.0 : 1.0;
}

ro_status ro_solve_design_ocp(solve_ctx *c, ro_error *err)
{
  const ro_problem *p = c->p;
  if (!p->length_free) return ro_design_ocp_create(&c->route, c->model, c->bc, &c->ocp, err);
  ro_design_length L = {p->l0_min, p->l0_max, p->length_cost, -1, length_power(p->objective.kind)};
  for (ro_int k = 0; k < c->model->ny; k++)
    if (strcmp(c->model->output_names[k], p->objective.output) == 0) L.objective = k;
  if (L.objective < 0 && L.power > 0)
    return ro_error_set(err, RO_ERR_INPUT, "%s: [objective] output %s: with length = free the "
                        "objective integrates a model output (allowed: a model output)",
                        p->path, p->objective.output);
  ro_status st = ro_design_ocp_create_length(&c->route, c->model, c->bc, &L, &c->ocp, err);
  if (st == RO_ERR_INPUT && err) { /* name the file and the keys */
    char m[RO_ERROR_LEN];
    snprintf(m, sizeof m, "%s", err->msg);
    ro_error_set(err, st, "%s: [route] length = free (length_min, length_max, arc): %s", p->path, m);
  }
  return st;
}

/* CVODES run of the starting curve, densely sampled for the interpolation. */
static ro_status guess_sim(solve_ctx *c, ro_design_result *res, ro_error *err)
{
  double ds = c->p->sim.ds_out > 0 ? c->p->sim.ds_out : 0.1;
  return ro_design_start_sim_(c->p, c->model, &c->route, fmin(ds, 0.25 * c->p->mesh.h_min),
                              res, err);
}

/* Output scales: the largest magnitude along the starting simulation (1 if zero). */
static void output_scales(solve_ctx *c, const ro_traj *t)
{
  ro_ocp *o = c->ocp;
  ro_int nym = c->model->ny;
  for (ro_int k = 0; k < o->ny; k++) o->y_scale[k] = 0.0;
  for (ro_int i = 0; i < t->n; i++) {
    double gv[RO_DG_N];
    ro_design_geom_values(&t->geom[i], gv);
    for (ro_int k = 0; k < nym; k++) o->y_scale[k] = fmax(o->y_scale[k], fabs(t->y[i * t->ny + k]));
    for (int k = 0; k < RO_DG_N; k++) o->y_scale[nym + k] = fmax(o->y_scale[nym + k], fabs(gv[k]));
  }
  if (o->ny > nym + RO_DG_N) /* free length: ds*NAME, the objective's integrand */
    o->y_scale[o->ny - 1] = o->y_scale[ro_ocp_output_index(o, c->p->objective.output)];
  for (ro_int k = 0; k < o->ny; k++)
    if (!(o->y_scale[k] > 0)) o->y_scale[k] = 1.0;
}

/* Value of OCP output k at the last point of trajectory t (model outputs, then the
 * geometry fields, ro_design_geom_values). */
static double end_value(const solve_ctx *c, const ro_traj *t, ro_int k)
{
  ro_int nym = c->model->ny;
  double gv[RO_DG_N];
  ro_design_geom_values(&t->geom[t->n - 1], gv);
  return k < nym ? t->y[(t->n - 1) * t->ny + k] : gv[k - nym];
}

/* A bound that the starting curve violates at the end of the route, on the arc: there the
 * vehicle settles to a state the transition does not change, so the bound is most likely
 * infeasible (docs/collocation.md section 12).  Only a hint: the end is steady only
 * approximately. */
static void bound_hint(const solve_ctx *c, ro_design_result *res)
{
  const ro_problem *p = c->p;
  const ro_traj *t = &res->sim_init.traj;
  res->hint[0] = '\0';
  for (ro_int b = 0; t->n > 0 && b < p->nbounds; b++) {
    const ro_bound_spec *B = &p->bounds[b];
    ro_int k = ro_ocp_output_index(c->ocp, B->name);
    if (k < 0 || k >= c->model->ny + RO_DG_N) continue;
    double y = end_value(c, t, k);
    if (y >= B->lo && y <= B->hi) continue;
    snprintf(res->hint, sizeof res->hint,
             "%.200s:%d: [constraints] %s: the starting curve gives %.6g at the end of the route "
             "(s = %.2f m, on the arc), outside [%g, %g]; the state on the arc does not depend "
             "on the transition, so this bound is probably infeasible: not solved", p->path, B->line,
             B->name, y, t->s[t->n - 1], B->lo, B->hi);
    return;
  }
}

/* A bound that cannot hold on the arc (bound_hint): no solve, the starting point is
 * reported as the last iterate, status infeasible (docs/collocation.md section 12). */
/* Ipopt not run: why, and no KKT figures (nothing was solved). */
static void not_run(ro_design_result *res, ro_solve_status status, const char *why)
{
  res->info.status = status;
  snprintf(res->info.ipopt_status_name, sizeof res->info.ipopt_status_name, "not run: %s", why);
  res->info.kkt_primal = res->info.kkt_dual = res->info.kkt_compl = res->info.kkt_error = NAN;
  res->info.inf_pr = res->info.inf_du = res->info.obj_scaling = NAN;
}

static void not_solved(ro_design_result *res)
{
  not_run(res, RO_SOLVE_INFEASIBLE, "a bound cannot hold on the arc");
}

ro_status ro_solve_alloc_point(solve_ctx *c, ro_error *err)
{
  const ro_nlp *nlp = ro_colloc_nlp(c->col);
  ro_free(c->v);
  c->v = ro_calloc((size_t)(3 * nlp->n + nlp->m + 1), sizeof(double));
  if (!c->v) return ro_error_set(err, RO_ERR_NOMEM, "solve: out of memory (%d variables)", nlp->n);
  c->ml = c->v + nlp->n;
  c->mu = c->ml + nlp->n;
  c->mg = c->mu + nlp->n;
  return RO_OK;
}

/* The first NLP from the starting curve: |y| by slacks (docs/collocation.md 5.3), the
 * point interpolated from the starting curve's simulation. */
static ro_status first_nlp(solve_ctx *c, ro_design_result *res, ro_error *err)
{
  c->ms = ro_solve_first_mesh(&c->p->mesh);
  c->ms.abs_quad = ro_solve_first_abs(c->p);
  c->ms.scheme = ro_solve_first_scheme(c->p);
  ro_status st = ro_colloc_create(c->ocp, &c->ms, c->kind, c->obj, &c->col, err);
  if (st == RO_OK) st = ro_solve_set_hessian(c, err);
  if (st == RO_OK) st = ro_solve_alloc_point(c, err);
  if (st != RO_OK) return st;
  const ro_traj *t = &res->sim_init.traj;
  return ro_colloc_guess(c->col, res->z, t->n, t->s, t->x, NULL, c->v, err);
}

/* The weighted terms of the objective into the OCP (ocp.h obj_nterm). */
static ro_status objective_terms(solve_ctx *c, ro_error *err)
{
  const ro_objective_spec *o = &c->p->objective;
  if (o->nterm == 0) return RO_OK;
  char key[RO_NAME_LEN + 16];
  int line = ro_objective_site_(c->p, key, sizeof key);
  if (c->p->length_free) /* named where the sum is written */
    return ro_error_set(err, RO_ERR_UNSUPPORTED, "%s:%d: %s: a %s of %d objective terms is not "
                        "implemented with [route] length = free (allowed: one objective term, "
                        "or a fixed length)", c->p->path, line, key,
                        o->worst ? "worst case" : "weighted sum", o->nterm);
  c->ocp->obj_nterm = o->nterm;
  c->ocp->obj_worst = o->worst;
  for (int t = 0; t < o->nterm; t++)
    c->ocp->obj_out[t] = ro_ocp_output_index(c->ocp, o->term[t].output),
    c->ocp->obj_weight[t] = o->term[t].weight,
    c->ocp->obj_kind[t] = (int)o->term[t].kind + 1;
  ro_solve_pct_rows(c->ocp, c->p);
  return RO_OK;
}

static ro_status transcribe(solve_ctx *c, ro_design_result *res, ro_error *err)
{
  const ro_problem *p = c->p;
  ro_status st = ro_solve_design_ocp(c, err);
  if (st == RO_OK) st = ro_design_set_bounds(c->ocp, p->bounds, p->nbounds, p->path, err);
  if (st != RO_OK) return st;
  if ((st = ro_problem_check_objective(p, c->model, err)) != RO_OK) return st;
  ro_int obj = ro_ocp_output_index(c->ocp, p->objective.output);
  if (p->length_free && length_power(p->objective.kind) > 0) obj = c->ocp->ny - 1; /* ds*NAME */
  if ((st = objective_terms(c, err)) != RO_OK) return st;
  output_scales(c, &res->sim_init.traj);
  bound_hint(c, res);
  c->obj = obj;
  if (c->warm) st = ro_solve_warm_setup(c, c->warm, c->warm_mesh, res, err);
  else st = first_nlp(c, res, err);
  if (st == RO_OK) /* say which Hessian, the fallback included (docs/collocation.md 7.5) */
    snprintf(res->hessian_used, sizeof res->hessian_used, "%s",
             p->solver.hessian == RO_HESSIAN_LIMITED_MEMORY ? "limited-memory"
                                                           : ro_colloc_hessian_method(c->col));
  if (st == RO_OK) ro_colloc_get_sizes(c->col, &res->sizes);
  return st;
}

/* The collocation solution point by point, for the report. */
static ro_status keep_traj(solve_ctx *c, ro_design_result *res, ro_error *err)
{
  ro_colloc_traj *t = &res->traj;
  const ro_ocp *o = c->ocp;
  t->n = res->sizes.npoints, t->nx = o->nx, t->ny = o->ny;
  t->s = ro_malloc(sizeof(double) * (size_t)(t->n * (1 + t->nx + t->ny) + 1));
  t->side = ro_malloc(sizeof(int) * (size_t)(t->n + 1));
  t->y_names = ro_calloc((size_t)t->ny + 1, sizeof(char *));
  t->x_names = ro_calloc((size_t)t->nx + 1, sizeof(char *));
  if (!t->s || !t->side || !t->y_names || !t->x_names)
    return ro_error_set(err, RO_ERR_NOMEM, "solve: out of memory");
  t->x = t->s + t->n;
  t->y = t->x + t->n * t->nx;
  for (ro_int k = 0; k < t->nx; k++)
    if (!(t->x_names[k] = ro_strdup(o->x_names[k]))) return ro_error_set(err, RO_ERR_NOMEM, "solve: out of memory");
  for (ro_int k = 0; k < t->ny; k++)
    if (!(t->y_names[k] = ro_strdup(o->y_names[k]))) return ro_error_set(err, RO_ERR_NOMEM, "solve: out of memory");
  for (ro_int k = 0; k < t->n; k++)
    if (ro_colloc_get_point(c->col, c->v, k, &t->s[k], &t->side[k], t->x + k * t->nx, NULL,
                            t->y + k * t->ny))
      return ro_error_set(err, RO_ERR_NUMERIC, "solve: the solution cannot be evaluated at point %d", k);
  for (ro_int k = 0; k < t->n; k++) /* the route position (free length: S(sigma, l0)) */
    t->s[k] = ro_design_position(o, c->v, t->s[k], t->side[k]);
  return RO_OK;
}

/* Boundary-condition residuals at the final coefficients. */
static ro_status verify(solve_ctx *c, ro_design_result *res, ro_error *err)
{
  const ro_problem *p = c->p;
  memcpy(res->z, c->v, sizeof(double) * (size_t)c->ocp->np);
  ro_design_coeffs(c->ocp, res->z, res->A);
  res->l0 = p->length_free ? res->z[res->nz] : p->route.l0;
  ro_design_result_bc(res, c->bc);
  ro_status st = ro_colloc_verify(c->col, c->v, &res->check, err);
  if (st == RO_OK) st = keep_traj(c, res, err);
  if (st != RO_OK) return st;
  res->length_cost = p->length_free ? p->length_cost * res->l0 : 0.0;
  res->objective = res->check.objective - res->length_cost; /* QF1 alone */
  ro_route r;
  ro_design_route(c->ocp, res->z, &r);
  ro_sim_settings s = ro_design_sim_settings(p, c->model, p->verify_rtol);
  st = ro_sim_run(c->model, &r, &s, &res->sim_opt, err);
  if (st != RO_OK) return st;
  res->objective_sim = res->sim_opt.ok ? ro_sim_objective(&res->sim_opt, &p->objective) : NAN;
  res->objective_rel_diff = fabs(res->objective - res->objective_sim) / fabs(res->objective_sim);
  return p->nscen > 0 ? ro_solve_scenarios_(p, &r, res, err) : RO_OK;
}

/* 1 if the feasibility phase ends the solve before the optimisation: a conflict of the
 * bounds (status infeasible) or an interrupt during the phase.  The last iterate is then
 * the starting point (docs/collocation.md 15). */
static int feasibility_stop(ro_design_result *res)
{
  const ro_feasibility *F = &res->feas;
  if (!F->conflict && F->status != RO_SOLVE_INTERRUPTED && F->status != RO_SOLVE_TIME_LIMIT)
    return 0;
  not_run(res, F->conflict ? RO_SOLVE_INFEASIBLE : F->status,
          F->conflict ? "the feasibility phase found the bounds cannot hold together"
                      : "the feasibility phase was stopped");
  return 1;
}

static void ctx_free(solve_ctx *c)
{
  ro_free(c->v);
  ro_colloc_free(c->col);
  ro_ocp_free(c->ocp);
  ro_bc_free(c->bc);
  ro_model_free(c->model);
}

/* What a free length does not support yet (docs/problem-file.md, "Free length"). */
static ro_status length_free_options(const ro_problem *p, const ro_design_options *opt,
                                     ro_error *err)
{
  const char *what = opt && opt->warm ? "--warm-start" : opt && opt->nsens > 0 ? "--sensitivity" : NULL;
  if (!what) return RO_OK;
  return ro_error_set(err, RO_ERR_UNSUPPORTED, "%s: [route] length = free: %s is not supported "
                      "with a free length (allowed: a number or rule)", p->path, what);
}

ro_status ro_design_solve(const ro_problem *p, const ro_design_options *opt,
                          ro_progress_fn progress, void *progress_ctx, ro_design_result *res,
                          ro_error *err)
{
  memset(res, 0, sizeof *res);
  snprintf(res->method, sizeof res->method, "collocation");
  res->objective_sim = res->objective_rel_diff = NAN;
  solve_ctx c;
  memset(&c, 0, sizeof c);
  c.p = p;
  c.mesh = &p->mesh, c.solver = &p->solver, c.kind = ro_objective_first_kind(&p->objective);
  c.warm = opt ? opt->warm : NULL, c.warm_mesh = opt ? opt->warm_mesh : 0;
  double t0 = now(), t = t0;
  ro_status st = p->length_free ? length_free_options(p, opt, err) : RO_OK;
  if (st != RO_OK) return st;
  st = ro_solve_setup(&c, res, err);
  res->t_setup = now() - t, t = now();
  if (st == RO_OK) st = guess_sim(&c, res, err);
  res->t_guess = now() - t, t = now();
  if (st == RO_OK) st = transcribe(&c, res, err);
  if (st == RO_OK) st = ro_solve_check_derivs(&c, opt, res, err);
  res->t_transcription = now() - t, t = now();
  if (st == RO_OK && opt && opt->no_solve) {
    ctx_free(&c);
    return RO_OK;
  }
  c.progress = progress, c.progress_ctx = progress_ctx;
  if (st == RO_OK && res->hint[0]) not_solved(res);
  else if (st == RO_OK) st = ro_solve_feasibility(&c, res, err);
  if (st == RO_OK && !res->hint[0] && !feasibility_stop(res))
    st = ro_solve_mesh(&c, c.warm != NULL, res, err);
  res->t_solve = now() - t, t = now();
  if (st == RO_OK) {
    res->converged = res->info.status == RO_SOLVE_CONVERGED;
    st = verify(&c, res, err);
    ro_design_result_verdict(res);
  }
  res->t_verify = now() - t;
  if (st == RO_OK) st = ro_solve_sensitivity(&c, opt, res, err);
  res->t_total = now() - t0;
  res->n_sim = (res->sim_init.steps > 0) + (res->sim_opt.steps > 0);
  res->t_sim = res->sim_init.wall_s + res->sim_opt.wall_s;
  struct rusage ru;
  if (getrusage(RUSAGE_SELF, &ru) == 0) res->peak_rss_kb = ru.ru_maxrss;
  ctx_free(&c);
  return st;
}

void ro_design_result_bc(ro_design_result *res, const ro_bc *bc)
{
  if (!bc) return;
  res->nbc = bc->ncond;
  ro_bc_residuals(bc, res->A, res->bc_res);
  for (ro_int k = 0; k < res->nbc; k++)
    ro_bc_cond_name(&bc->cond[k], res->bc_name[k], sizeof res->bc_name[k]);
}

void ro_design_result_clear(ro_design_result *r)
{
  if (!r) return;
  ro_solve_info_clear(&r->info);
  ro_sim_result_clear(&r->sim_init);
  ro_sim_result_clear(&r->sim_opt);
  for (ro_int k = 0; r->traj.y_names && k < r->traj.ny; k++) ro_free(r->traj.y_names[k]);
  for (ro_int k = 0; r->traj.x_names && k < r->traj.nx; k++) ro_free(r->traj.x_names[k]);
  ro_free(r->traj.y_names);
  ro_free(r->traj.x_names);
  ro_free(r->traj.s);
  ro_free(r->traj.side);
  memset(&r->traj, 0, sizeof r->traj);
  ro_free(r->final_nodes);
  r->final_nodes = NULL;
  ro_warm_start_free(r->warm);
  r->warm = NULL;
}

ro_status ro_design_mesh_study(const ro_problem *p, int nlev, ro_mesh_level *lev,
                               ro_error *err)
{
  ro_warm_start *prev = NULL; /* each level from the last one's solution */
  for (int k = 0; k < nlev; k++) {
    ro_problem q = *p;
    double f = ldexp(1.0, -k);
    q.mesh.h_max = p->mesh.h_max * f;
    q.mesh.h_min = p->mesh.h_min * f;
    q.mesh.tol = 0.0; /* uniform meshes: no refinement */
    q.solver.progress = 0;
    ro_design_result r;
    ro_design_options opt = {.warm = prev};
    ro_status st = ro_design_solve(&q, &opt, NULL, NULL, &r, err);
    ro_warm_start_free(prev);
    prev = r.warm, r.warm = NULL;
    ro_mesh_level *L = &lev[k];
    L->h_max = q.mesh.h_max, L->h_min = q.mesh.h_min;
    L->status = r.info.status, L->iterations = r.info.iterations;
    L->objective = r.objective, L->objective_sim = r.objective_sim;
    memcpy(L->A, r.A, sizeof L->A);
    L->nvar = r.sizes.nvar, L->wall_s = r.t_total;
    L->order = L->order_sim = NAN;
    if (k >= 2) {
      L->order = ro_observed_order(lev[k - 2].objective - lev[k - 1].objective,
                                   lev[k - 1].objective - L->objective);
      L->order_sim = ro_observed_order(lev[k - 2].objective_sim - lev[k - 1].objective_sim,
                                       lev[k - 1].objective_sim - L->objective_sim);
    }
    ro_design_result_clear(&r);
    if (st != RO_OK) {
      ro_warm_start_free(prev);
      return st;
    }
  }
  ro_warm_start_free(prev);
  return RO_OK;
}
