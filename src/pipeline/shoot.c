/* `railopt shoot` as a library call (shoot.h; docs/shooting.md): starting curve ->
 * CVODES simulations of z inside an optimizer (Ipopt with sensitivity gradients, or
 * Nelder-Mead) -> re-simulation of the optimum at verify_rtol, reported as an
 * ro_design_result. */
#include "shoot_impl.h"
#include "pipeline/pipeline_impl.h"
#include "railopt/alloc.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>

static const char *const method_names[RO_SHOOT_NMETHOD] = {"gradient", "nelder-mead"};

ro_shoot_options ro_shoot_options_default(void)
{
  ro_shoot_options o;
  memset(&o, 0, sizeof o);
  o.method = RO_SHOOT_GRADIENT;
  o.rtol = 0.0;
  o.sens_errcon = 0;
  o.nm_step = RO_SHOOT_NM_STEP_DEFAULT;
  o.nm_size_tol = RO_SHOOT_NM_SIZE_TOL_DEFAULT;
  o.max_evals = 0;
  return o;
}

const char *ro_shoot_method_name(ro_shoot_method m)
{
  return (m >= 0 && m < RO_SHOOT_NMETHOD) ? method_names[m] : NULL;
}

int ro_shoot_method_from_name(const char *name)
{
  for (int k = 0; name && k < RO_SHOOT_NMETHOD; k++)
    if (strcmp(name, method_names[k]) == 0) return k;
  return -1;
}

ro_status ro_shoot_check(const ro_problem *p, ro_error *err)
{
  if (!ro_curve_has_coeffs(&p->route.curve))
    return ro_error_set(err, RO_ERR_INPUT, "%s: [curve] family = %s: shooting optimises the "
                        "coefficients of the polynomial or spline family (allowed: polynomial, "
                        "spline)", p->path,
                        ro_family_name(p->route.curve.family));
  if (p->length_free)
    return ro_error_set(err, RO_ERR_UNSUPPORTED, "%s: [route] length = free: not supported by "
                        "shooting (allowed: a number or rule; `railopt solve` frees l0)", p->path);
  char key[RO_NAME_LEN + 16];
  int line = ro_objective_site_(p, key, sizeof key);
  if (p->objective.nterm > 0)
    return ro_error_set(err, RO_ERR_UNSUPPORTED, "%s:%d: %s: a %s of %d objective terms: not "
                        "supported by shooting (allowed: one output, or one objective scenario "
                        "of weight 1; `railopt solve` takes the %s)", p->path, line, key,
                        p->objective.worst ? "worst case" : "weighted sum", p->objective.nterm,
                        p->objective.worst ? "worst case" : "sum");
  if (p->nbounds > 0)
    return ro_error_set(err, RO_ERR_UNSUPPORTED, "%s:%d: [constraints] %s: path bounds are not "
                        "supported by shooting (%d bounds; `railopt solve` enforces them)",
                        p->path, p->bounds[0].line, p->bounds[0].name, (int)p->nbounds);
  ro_objective_kind k = p->objective.kind;
  if (k != RO_OBJ_MEAN_ABS && k != RO_OBJ_MEAN_SQUARE)
    return ro_error_set(err, RO_ERR_UNSUPPORTED, "%s:%d: [objective] kind = %s: not supported by "
                        "shooting (allowed mean_abs, mean_square)", p->path, p->objective_line,
                        ro_objective_name(k));
  return RO_OK;
}

/* The starting curve projected onto the boundary conditions (as ro_design_solve). */
static ro_status start_curve(shoot_ctx *c, ro_design_result *res, ro_error *err)
{
  const ro_problem *p = c->p;
  int n = p->route.curve.degree, poly = p->route.curve.family == RO_FAM_POLY;
  ro_status st = RO_OK;
  c->route = p->route; /* a spline starts from the reader's curve (its ramp f = x) */
  if (poly && p->initial == RO_INIT_STANDARD) st = ro_curve_standard(n, &c->route.curve, err);
  if (poly && p->initial == RO_INIT_PARABOLA) st = ro_curve_parabola(n, &c->route.curve, err);
  if (st == RO_OK)
    st = ro_bc_setup_curve(p->bc, p->nbc, &c->route.curve, p->route.R, p->route.l0, &c->bc, err);
  if (st != RO_OK) return st;
  c->nA = res->ncoef = c->route.curve.ncoef;
  c->nz = res->nz = c->bc->nfree;
  if (c->nz < 1)
    return ro_error_set(err, RO_ERR_INPUT, "%s: [boundary]: the conditions fix all %d "
                        "coefficients: nothing to optimise", p->path, (int)c->nA);
  ro_bc_project(c->bc, c->route.curve.A, res->z);
  ro_bc_coeffs(c->bc, res->z, c->route.curve.A);
  memcpy(res->A0, c->route.curve.A, sizeof(double) * (size_t)c->nA);
  return RO_OK;
}

static ro_status setup(shoot_ctx *c, ro_design_result *res, ro_int *out, ro_error *err)
{
  const ro_problem *p = c->p;
  ro_status st = ro_shoot_check(p, err);
  if (st == RO_OK)
    st = ro_problem_model(p, &c->model, err);
  if (st == RO_OK) st = ro_problem_check_objective(p, c->model, err);
  if (st != RO_OK) return st;
  *out = ro_model_output_index(c->model, p->objective.output);
  return start_curve(c, res, err);
}

/* The starting curve by the plain simulation (reported as the initial objective). */
static ro_status initial_sim(shoot_ctx *c, ro_design_result *res, ro_error *err)
{
  return ro_design_start_sim_(c->p, c->model, &c->route, 0.0, res, err);
}

/* The optimizer's simulations: sensitivity workspace, step budget, variables w. */
static ro_status create_sens(shoot_ctx *c, const ro_design_result *res, ro_int out,
                             ro_error *err)
{
  ro_sim_settings s = c->p->sim;
  if (c->opt.rtol > 0) s.rtol = c->opt.rtol;
  c->rtol = s.rtol;
  /* a trial curve far off the valley costs up to 1e6 tiny steps: fail it early */
  double cap = RO_SHOOT_STEP_FACTOR * (double)res->sim_init.steps;
  if (cap < (double)s.max_steps) s.max_steps = (long)cap;
  if (ro_shoot_metric(c))
    return ro_error_set(err, RO_ERR_NUMERIC, "%s: shooting: the Gram matrix of the curvature "
                        "shapes is not positive definite", c->p->path);
  ro_sim_sens_spec sp = ro_sim_sens_spec_default(c->model);
  sp.out = out;
  sp.square = c->p->objective.kind == RO_OBJ_MEAN_SQUARE;
  sp.np = c->nz;
  sp.T = c->bc->N;  /* dA/dz = N (bc.h) */
  sp.errcon = c->opt.sens_errcon;
  return ro_sim_sens_create(c->model, &c->route, &s, &sp, &c->sens, err);
}

static ro_status optimize(shoot_ctx *c, ro_design_result *res, ro_progress_fn progress,
                          void *pctx, ro_error *err)
{
  double w[RO_MAX_COEF];
  ro_status st;
  c->best_f = HUGE_VAL;
  c->t0 = ro_shoot_now();
  ro_shoot_w_of_z(c, res->z, w);
  if (c->opt.method == RO_SHOOT_NELDER_MEAD) {
    st = ro_shoot_nelder_mead(c, w, progress, pctx, &res->info, err);
  } else {
    if (ro_shoot_eval(c, w, 1))
      return ro_error_set(err, RO_ERR_NUMERIC, "%s: the starting curve cannot be simulated: %s",
                          c->p->path, c->last.message);
    st = ro_shoot_ipopt(c, w, progress, pctx, &res->info, err);
  }
  /* the result is the best simulated point: Ipopt's watchdog may end on a trial iterate
   * above it (docs/shooting.md section 4) */
  if (st == RO_OK && (ro_shoot_eval(c, w, 0) || c->best_f < c->last.value))
    memcpy(w, c->best_w, sizeof w);
  ro_shoot_z_of_w(c, w, res->z);
  memcpy(c->wfinal, w, sizeof w);
  return st;
}

/* Names of the states and outputs for simulation.csv (ro_design_write). */
static ro_status keep_names(const ro_model *m, ro_colloc_traj *t, ro_error *err)
{
  t->nx = m->nx, t->ny = m->ny;
  t->x_names = ro_calloc((size_t)m->nx + 1, sizeof(char *));
  t->y_names = ro_calloc((size_t)m->ny + 1, sizeof(char *));
  if (!t->x_names || !t->y_names) return ro_error_set(err, RO_ERR_NOMEM, "shoot: out of memory");
  for (ro_int k = 0; k < m->nx; k++)
    if (!(t->x_names[k] = ro_strdup(m->state_names[k])))
      return ro_error_set(err, RO_ERR_NOMEM, "shoot: out of memory");
  for (ro_int k = 0; k < m->ny; k++)
    if (!(t->y_names[k] = ro_strdup(m->output_names[k])))
      return ro_error_set(err, RO_ERR_NOMEM, "shoot: out of memory");
  return RO_OK;
}

/* The final curve: its objective at the optimizer's rtol and by the re-simulation at
 * verify_rtol (with the trajectory), exactly as for a collocation optimum. */
static ro_status verify(shoot_ctx *c, ro_design_result *res, ro_error *err)
{
  const ro_problem *p = c->p;
  ro_bc_coeffs(c->bc, res->z, res->A);
  ro_design_result_bc(res, c->bc);
  res->objective = ro_shoot_eval(c, c->wfinal, 0) ? NAN : c->last.value;
  ro_route r = c->route;
  memcpy(r.curve.A, res->A, sizeof(double) * (size_t)c->nA);
  ro_sim_settings s = ro_design_sim_settings(p, c->model, p->verify_rtol);
  ro_status st = ro_sim_run(c->model, &r, &s, &res->sim_opt, err);
  if (st == RO_OK) st = keep_names(c->model, &res->traj, err);
  if (st != RO_OK) return st;
  res->objective_sim = res->sim_opt.ok ? ro_sim_objective(&res->sim_opt, &p->objective) : NAN;
  res->objective_rel_diff = fabs(res->objective - res->objective_sim) / fabs(res->objective_sim);
  return RO_OK;
}

static void result_init(ro_design_result *res, const ro_shoot_options *o)
{
  memset(res, 0, sizeof *res);
  snprintf(res->method, sizeof res->method, "shooting-%s", ro_shoot_method_name(o->method));
  res->objective = res->objective_sim = res->objective_rel_diff = NAN;
  res->objective_init_sim = NAN;
  ro_colloc_check *k = &res->check;  /* collocation residuals: not applicable */
  k->defect_max = k->bound_viol = k->var_bound_viol = k->endpoint_viol = NAN;
  k->objective = k->objective_nlp = NAN;
}

static void finish(shoot_ctx *c, ro_design_result *res, double t0)
{
  res->t_total = ro_shoot_now() - t0;
  res->sizes.nvar = c->nz;
  res->n_sim = (res->sim_init.steps > 0) + c->n_eval + (res->sim_opt.steps > 0);
  res->n_sim_sens = c->n_eval_sens;
  res->t_sim = res->sim_init.wall_s + c->t_eval + res->sim_opt.wall_s;
  ro_design_result_verdict(res);
  struct rusage ru;
  if (getrusage(RUSAGE_SELF, &ru) == 0) res->peak_rss_kb = ru.ru_maxrss;
  ro_sim_sens_free(c->sens);
  ro_bc_free(c->bc);
  ro_model_free(c->model);
}

ro_status ro_shoot_solve(const ro_problem *p, const ro_shoot_options *opt,
                         ro_progress_fn progress, void *progress_ctx, ro_design_result *res,
                         ro_error *err)
{
  ro_shoot_options dflt = ro_shoot_options_default();
  shoot_ctx c;
  memset(&c, 0, sizeof c);
  c.p = p, c.opt = opt ? *opt : dflt;
  result_init(res, &c.opt);
  double t0 = ro_shoot_now(), t = t0;
  ro_int out = 0;
  ro_status st = setup(&c, res, &out, err);
  res->t_setup = ro_shoot_now() - t, t = ro_shoot_now();
  if (st == RO_OK) st = initial_sim(&c, res, err);
  res->t_guess = ro_shoot_now() - t, t = ro_shoot_now();
  if (st == RO_OK) st = create_sens(&c, res, out, err);
  res->t_transcription = ro_shoot_now() - t, t = ro_shoot_now();
  if (st == RO_OK) st = optimize(&c, res, progress, progress_ctx, err);
  res->t_solve = ro_shoot_now() - t, t = ro_shoot_now();
  if (st == RO_OK) st = verify(&c, res, err);
  res->t_verify = ro_shoot_now() - t;
  finish(&c, res, t0);
  return st;
}
