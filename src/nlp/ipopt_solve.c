/* The Ipopt adapter: an ro_nlp solved through Ipopt's C interface (solver.h;
 * docs/collocation.md section 9).  Ipopt's enums stay in this file. */
#include "railopt/solver.h"
#include "railopt/alloc.h"
#include "nlp/snapshot_impl.h"

#include <IpStdCInterface.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define IPOPT_INF 1e20 /* Ipopt's "no bound" is any |bound| >= 1e19 */

/* Atomic (lock-free, so async-signal-safe): set from a SIGINT handler of another thread
 * while the solve runs in a worker (docs/collocation.md 9.2). */
static atomic_int stop_requested = 0;

void ro_solver_request_stop(void) { stop_requested = 1; }

/* Context passed through Ipopt to every callback. */
typedef struct ctx {
  const ro_nlp *nlp;
  const ro_solver_settings *set;
  ro_solve_info *info;
  ro_progress_fn progress;
  void *progress_ctx;
  double t0;         /* start of the solve */
  int stop_reason;   /* 0 none, 1 interrupted, 2 time limit, 3 divergence guard */
  int in_callback;   /* 1: the stop was found in an evaluation callback */
  int next_iter;     /* the iteration an accepted point follows (the snapshot's iter) */
  char why[96];      /* what stopped it (the guard's rule) */
} ctx;

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The test hook RAILOPT_TEST_STALL=SECONDS (docs/testing.md): the gradient callback
 * after iteration RO_STALL_ITER of the process's first solve that gets there sleeps until
 * SECONDS after that solve's start, ignoring the stop flag and signals, as a long MUMPS
 * factorisation does. */
#define RO_STALL_ITER 1
static double stall_s = -1.0; /* -1: not read yet; 0: no stall (or done) */

static void stall_read(void)
{
  if (stall_s >= 0) return;
  const char *e = getenv("RAILOPT_TEST_STALL");
  stall_s = e ? fmax(0.0, atof(e)) : 0.0;
}

static void stall(const ctx *c)
{
  if (!(stall_s > 0) || c->next_iter < RO_STALL_ITER) return;
  double d = fmax(0.0, stall_s - (now() - c->t0));
  struct timespec t = {(time_t)d, (long)(1e9 * (d - floor(d)))}, left;
  stall_s = 0.0;
  while (nanosleep(&t, &left) != 0 && errno == EINTR) t = left;
}

/* 1 if the solve must stop now (a Ctrl-C or the time limit), found in a callback: the
 * callback then fails, so that Ipopt returns (docs/collocation.md 9.2). */
static int stop_now(ctx *c)
{
  if (c->stop_reason == 1 || c->stop_reason == 2) return 1;
  if (stop_requested) c->stop_reason = 1;
  else if (c->set->time_limit > 0 && now() - c->t0 > c->set->time_limit) c->stop_reason = 2;
  c->in_callback = c->stop_reason != 0;
  return c->in_callback;
}

static Bool cb_f(Index n, Number *x, Bool new_x, Number *f, UserDataPtr u)
{
  ctx *c = u;
  double t = now();
  (void)n;
  if (stop_now(c)) return FALSE;
  int r = c->nlp->eval_f(c->nlp->data, x, new_x, f);
  c->info->n_f++;
  c->info->t_callbacks += now() - t;
  return r == 0;
}

static Bool cb_grad(Index n, Number *x, Bool new_x, Number *g, UserDataPtr u)
{
  ctx *c = u;
  double t = now();
  ro_snapshot_point_(x, n, c->next_iter); /* Ipopt asks for gradients at accepted points */
  stall(c);
  if (stop_now(c)) return FALSE;
  int r = c->nlp->eval_grad_f(c->nlp->data, x, new_x, g);
  c->info->n_grad++;
  c->info->t_callbacks += now() - t;
  return r == 0;
}

static Bool cb_g(Index n, Number *x, Bool new_x, Index m, Number *g, UserDataPtr u)
{
  ctx *c = u;
  double t = now();
  (void)n, (void)m;
  if (stop_now(c)) return FALSE;
  int r = c->nlp->eval_g(c->nlp->data, x, new_x, g);
  c->info->n_g++;
  c->info->t_callbacks += now() - t;
  return r == 0;
}

static Bool cb_jac(Index n, Number *x, Bool new_x, Index m, Index nele, Index *irow,
                   Index *jcol, Number *val, UserDataPtr u)
{
  ctx *c = u;
  double t = now();
  (void)n, (void)m, (void)nele;
  if (val && stop_now(c)) return FALSE;
  int r = val ? c->nlp->eval_jac(c->nlp->data, x, new_x, val)
              : c->nlp->jac_structure(c->nlp->data, irow, jcol);
  if (val) c->info->n_jac++;
  c->info->t_callbacks += now() - t;
  return r == 0;
}

static Bool cb_hess(Index n, Number *x, Bool new_x, Number obj_factor, Index m, Number *lam,
                    Bool new_lam, Index nele, Index *irow, Index *jcol, Number *val,
                    UserDataPtr u)
{
  ctx *c = u;
  double t = now();
  (void)n, (void)m, (void)nele;
  if (!c->nlp->eval_hess || (val && stop_now(c))) return FALSE;
  int r = val ? c->nlp->eval_hess(c->nlp->data, x, new_x, obj_factor, lam, new_lam, val)
              : c->nlp->hess_structure(c->nlp->data, irow, jcol);
  double dt = now() - t;
  if (val) c->info->n_hess++, c->info->t_hess += dt;
  c->info->t_callbacks += dt;
  return r == 0;
}

static Bool cb_iter(Index alg_mod, Index iter, Number obj, Number inf_pr, Number inf_du,
                    Number mu, Number d_norm, Number reg, Number alpha_du, Number alpha_pr,
                    Index ls, UserDataPtr u)
{
  ctx *c = u;
  (void)reg, (void)ls;
  ro_iter it = {iter, alg_mod == 1, obj, inf_pr, inf_du, mu, d_norm, alpha_pr, alpha_du,
                now() - c->t0};
  ro_solve_info *info = c->info;
  int kept = info->hist && info->nhist < RO_SOLVER_HISTORY; /* the guard reads the history */
  if (kept) info->hist[info->nhist++] = it;
  info->iterations = iter;
  c->next_iter = iter + 1;
  ro_snapshot_iter_(iter);
  info->inf_pr = inf_pr;
  info->inf_du = inf_du;
  if (c->progress) c->progress(c->progress_ctx, &it);
  if (stop_requested) c->stop_reason = 1;
  else if (c->set->time_limit > 0 && it.wall_s > c->set->time_limit) c->stop_reason = 2;
  else if (kept && ro_solver_diverging(info->hist, info->nhist, c->why, sizeof c->why))
    c->stop_reason = 3;
  return c->stop_reason == 0;
}

/* One pass-through option: integer, number or string, whichever Ipopt accepts. */
static int add_option(IpoptProblem p, const ro_ipopt_option *o)
{
  char *end;
  long iv = strtol(o->value, &end, 10);
  if (end != o->value && *end == '\0' && AddIpoptIntOption(p, (char *)o->key, (Int)iv)) return 1;
  double dv = strtod(o->value, &end);
  if (end != o->value && *end == '\0' && AddIpoptNumOption(p, (char *)o->key, dv)) return 1;
  return AddIpoptStrOption(p, (char *)o->key, (char *)o->value);
}

/* A warm start: the point and every multiplier passed in, the barrier parameter small,
 * and a point on a bound pushed inside by a little only (docs/collocation.md 14). */
static int warm_options(IpoptProblem p, double mu)
{
  static const char *const push[] = {"warm_start_bound_push", "warm_start_bound_frac",
                                      "warm_start_slack_bound_push",
                                      "warm_start_slack_bound_frac",
                                      "warm_start_mult_bound_push"};
  int ok = AddIpoptStrOption(p, "warm_start_init_point", "yes");
  ok &= AddIpoptNumOption(p, "mu_init", mu);
  for (int k = 0; k < 5; k++) ok &= AddIpoptNumOption(p, (char *)push[k], RO_SOLVER_WARM_PUSH);
  return ok;
}

static ro_status set_options(IpoptProblem p, const ro_nlp *nlp, const ro_solver_settings *s,
                             ro_error *err)
{
  int ok = 1;
  ok &= AddIpoptStrOption(p, "option_file_name", (char *)s->option_file);
  ok &= AddIpoptNumOption(p, "tol", s->tol);
  ok &= AddIpoptNumOption(p, "constr_viol_tol", s->tol);
  ok &= AddIpoptNumOption(p, "dual_inf_tol", s->tol);
  ok &= AddIpoptNumOption(p, "compl_inf_tol", s->tol);
  ok &= AddIpoptIntOption(p, "acceptable_iter", 0);
  ok &= AddIpoptStrOption(p, "mu_strategy", "adaptive");
  ok &= AddIpoptIntOption(p, "max_iter", s->max_iter);
  ok &= AddIpoptIntOption(p, "print_level", s->print_level);
  ok &= AddIpoptStrOption(p, "sb", "yes");
  ok &= AddIpoptNumOption(p, "bound_relax_factor", 0.0);
  /* AMD ordering: twice as fast as MUMPS's automatic choice on the collocation KKT
   * systems (docs/collocation.md section 9, measured) */
  ok &= AddIpoptIntOption(p, "mumps_pivot_order", 0);
  /* MUMPS workspace 200 % of its estimate (Ipopt's default 1000 % costs page faults on
   * every factorisation; Ipopt raises it by itself when MUMPS asks) */
  ok &= AddIpoptIntOption(p, "mumps_mem_percent", 200);
  /* no MUMPS scaling: its default (77, automatic) made Radau IIA's KKT factorisations 3x
   * slower, case 2 take 83 iterations instead of 37 and case 14 fail at 500 (docs/
   * collocation.md section 9, measured) */
  ok &= AddIpoptIntOption(p, "mumps_scaling", 0);
  /* no weighted matching (MUMPS's ICNTL(6); Ipopt's default 7): with the usual ordering
   * and no scaling MUMPS does not use it, and it took 80 % of coach4's analyses (5.9 of
   * 6.5 s; docs/collocation.md section 9.3, measured) */
  ok &= AddIpoptIntOption(p, "mumps_permuting_scaling", 0);
  int lm = s->hessian == RO_HESSIAN_LIMITED_MEMORY || !nlp->eval_hess || nlp->nnz_hess == 0;
  ok &= AddIpoptStrOption(p, "hessian_approximation", lm ? "limited-memory" : "exact");
  if (nlp->scaling) ok &= AddIpoptStrOption(p, "nlp_scaling_method", "user-scaling");
  if (s->warm_start) ok &= warm_options(p, s->warm_mu);
  if (!ok) return ro_error_set(err, RO_ERR_INTERNAL, "ipopt: a built-in option was rejected");
  for (ro_int k = 0; k < s->nopt; k++)
    if (!add_option(p, &s->opt[k]))
      return ro_error_set(err, RO_ERR_INPUT,
                          "[ipopt] %s = %s (line %d): rejected by Ipopt (unknown option or "
                          "value out of its range; see Ipopt's list of options)",
                          s->opt[k].key, s->opt[k].value, s->opt[k].line);
  return RO_OK;
}

static ro_solve_status map_status(int st, int stop_reason)
{
  if ((stop_reason == 1 || stop_reason == 2) && st != 0 && st != 1) /* not converged */
    return stop_reason == 2 ? RO_SOLVE_TIME_LIMIT : RO_SOLVE_INTERRUPTED;
  switch (st) {
  case 0: return RO_SOLVE_CONVERGED;
  case 1: return RO_SOLVE_ACCEPTABLE;
  case 2: return RO_SOLVE_INFEASIBLE;
  case 3: return RO_SOLVE_SMALL_STEP;
  case 4: return RO_SOLVE_DIVERGING;
  case 5:
    return stop_reason == 3 ? RO_SOLVE_DIVERGING
           : stop_reason == 2 ? RO_SOLVE_TIME_LIMIT : RO_SOLVE_INTERRUPTED;
  case -1: return RO_SOLVE_MAX_ITER;
  case -2: return RO_SOLVE_RESTORATION_FAILED;
  case -4: return RO_SOLVE_TIME_LIMIT;
  case -13: return RO_SOLVE_EVAL_ERROR;
  default: return RO_SOLVE_ERROR;
  }
}

/* What a callback found (ctx.stop_reason 1 or 2), for the status name. */
static const char *stop_words(int reason)
{
  return reason == 2 ? "time limit, found in a callback" : "interrupted, found in a callback";
}

static const char *ipopt_status_name(int st)
{
  switch (st) {
  case 0: return "Solve_Succeeded";
  case 1: return "Solved_To_Acceptable_Level";
  case 2: return "Infeasible_Problem_Detected";
  case 3: return "Search_Direction_Becomes_Too_Small";
  case 4: return "Diverging_Iterates";
  case 5: return "User_Requested_Stop";
  case 6: return "Feasible_Point_Found";
  case -1: return "Maximum_Iterations_Exceeded";
  case -2: return "Restoration_Failed";
  case -3: return "Error_In_Step_Computation";
  case -4: return "Maximum_CpuTime_Exceeded";
  case -10: return "Not_Enough_Degrees_Of_Freedom";
  case -11: return "Invalid_Problem_Definition";
  case -12: return "Invalid_Option";
  case -13: return "Invalid_Number_Detected";
  case -100: return "Unrecoverable_Exception";
  case -101: return "NonIpopt_Exception_Thrown";
  case -102: return "Insufficient_Memory";
  default: return "Internal_Error";
  }
}

/* Bounds for Ipopt: infinite ones as +-1e20. */
static void clamp(double *a, ro_int n)
{
  for (ro_int k = 0; k < n; k++) a[k] = fmax(-IPOPT_INF, fmin(IPOPT_INF, a[k]));
}

static ro_status create_problem(const ro_nlp *nlp, double *w, IpoptProblem *out,
                                ro_error *err)
{
  ro_int n = nlp->n, m = nlp->m;
  double *xl = w, *xu = w + n, *gl = w + 2 * n, *gu = w + 2 * n + m;
  if (nlp->bounds(nlp->data, xl, xu, gl, gu))
    return ro_error_set(err, RO_ERR_INTERNAL, "ipopt: bounds callback failed");
  clamp(w, 2 * n + 2 * m);
  int nh = (nlp->eval_hess && nlp->hess_structure) ? nlp->nnz_hess : 0;
  *out = CreateIpoptProblem(n, xl, xu, m, gl, gu, nlp->nnz_jac, nh, 0, cb_f, cb_g, cb_grad,
                            cb_jac, cb_hess);
  if (!*out) return ro_error_set(err, RO_ERR_SOLVER, "ipopt: could not create the problem");
  return RO_OK;
}

/* Ipopt's gradient-based rule on top of the NLP's own scaling (docs/collocation.md
 * section 8.1): the factor <= 1 that brings the largest component of the scaled
 * objective gradient at the starting point x down to RO_SOLVER_MAX_GRADIENT; fixed
 * variables (parameters) do not count.  w: n numbers of workspace. */
static double gradient_factor(const ro_nlp *nlp, const double *x, const double *xl,
                              const double *xu, double obj, const double *xs, double *w)
{
  double gmax = 0.0;
  if (nlp->eval_grad_f(nlp->data, x, 1, w)) return 1.0; /* Ipopt will say so itself */
  for (ro_int j = 0; j < nlp->n; j++)
    if (xl[j] < xu[j]) gmax = fmax(gmax, obj * fabs(w[j]) / xs[j]);
  return gmax > RO_SOLVER_MAX_GRADIENT ? RO_SOLVER_MAX_GRADIENT / gmax : 1.0;
}

/* The NLP's scaling, the objective's reduced by gradient_factor; w: the solve's
 * workspace (ro_solver_solve), the bounds as create_problem left them first. */
static ro_status set_scaling(IpoptProblem p, const ro_nlp *nlp, const double *x, double *w,
                             ro_solve_info *info, ro_error *err)
{
  ro_int n = nlp->n, m = nlp->m;
  double obj = 1.0, *xs = w + 4 * n + 4 * m, *gs = xs + n;
  info->obj_scaling = 1.0;
  if (!nlp->scaling) return RO_OK;
  if (nlp->scaling(nlp->data, &obj, xs, gs))
    return ro_error_set(err, RO_ERR_INTERNAL, "ipopt: scaling failed");
  info->obj_scaling = obj * gradient_factor(nlp, x, w, w + n, obj, xs, gs + m);
  if (!SetIpoptProblemScaling(p, info->obj_scaling, xs, gs))
    return ro_error_set(err, RO_ERR_INTERNAL, "ipopt: scaling failed");
  return RO_OK;
}

/* Recompute the KKT figures into info. */
static void finish_info(const ro_nlp *nlp, const double *x, const double *mg,
                        const double *ml, const double *mu, ro_solve_info *info)
{
  ro_error e;
  if (ro_nlp_kkt(nlp, x, mg, ml, mu, &info->kkt_primal, &info->kkt_dual, &info->kkt_compl, &e) != RO_OK)
    info->kkt_primal = info->kkt_dual = info->kkt_compl = NAN;
  info->kkt_error = fmax(info->kkt_primal, fmax(info->kkt_dual, info->kkt_compl));
}

ro_status ro_solver_solve(const ro_nlp *nlp, const ro_solver_settings *set, double *x,
                          double *mult_g, double *mult_xl, double *mult_xu,
                          ro_progress_fn progress, void *progress_ctx, ro_solve_info *info,
                          ro_error *err)
{
  memset(info, 0, sizeof *info);
  info->status = RO_SOLVE_NOT_RUN;
  info->obj_scaling = NAN; /* until set_scaling */
  ro_int n = nlp->n, m = nlp->m;
  /* w: bounds (2n + 2m), g (m), local multipliers (m, n, n), the scaling's workspace
   * (2n + m) */
  double *w = ro_malloc(sizeof(double) * (size_t)(6 * n + 5 * m + 1));
  info->hist = ro_malloc(sizeof(ro_iter) * RO_SOLVER_HISTORY);
  if (!w || !info->hist) {
    ro_free(w);
    ro_solve_info_clear(info);
    return ro_error_set(err, RO_ERR_NOMEM, "ipopt: out of memory (%d variables)", n);
  }
  double *g = w + 2 * n + 2 * m;
  double *mg = mult_g ? mult_g : g + m;
  double *ml = mult_xl ? mult_xl : g + 2 * m;
  double *mu = mult_xu ? mult_xu : g + 2 * m + n;
  IpoptProblem p = NULL;
  ro_status st = create_problem(nlp, w, &p, err);
  if (st == RO_OK) st = set_options(p, nlp, set, err);
  if (st == RO_OK) st = set_scaling(p, nlp, x, w, info, err);
  ctx c = {nlp, set, info, progress, progress_ctx, now(), 0, 0, 0, ""};
  if (st == RO_OK) st = ro_snapshot_begin_(x, n, c.t0, set->time_limit, err);
  if (st == RO_OK) {
    stop_requested = 0;
    stall_read();
    SetIntermediateCallback(p, cb_iter);
    double obj = NAN;
    int ist = IpoptSolve(p, x, g, &obj, mg, ml, mu, &c);
    info->t_total = now() - c.t0;
    info->t_solver = info->t_total - info->t_callbacks;
    info->ipopt_status = ist;
    snprintf(info->ipopt_status_name, sizeof info->ipopt_status_name, "%s%s%s%s",
             ipopt_status_name(ist), c.stop_reason == 3 || c.in_callback ? " (" : "",
             c.stop_reason == 3 ? c.why : c.in_callback ? stop_words(c.stop_reason) : "",
             c.stop_reason == 3 || c.in_callback ? ")" : "");
    info->status = map_status(ist, c.stop_reason);
    ro_snapshot_end_(info->iterations);
    info->obj = obj;
    finish_info(nlp, x, mg, ml, mu, info);
  }
  if (p) FreeIpoptProblem(p);
  ro_free(w);
  return st;
}
