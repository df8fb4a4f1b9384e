/* Derivative-free shooting: GSL's Nelder-Mead simplex (nmsimplex2) on the simulated
 * objective, the seed-era baseline (docs/shooting.md section 5). */
#include "shoot_impl.h"
#include "railopt/alloc.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

static volatile sig_atomic_t nm_stop = 0;

void ro_shoot_request_stop(void)
{
  nm_stop = 1;
  ro_solver_request_stop();
}

typedef struct nm_data {
  shoot_ctx *c;
  double penalty;   /* value of a point that cannot be simulated */
} nm_data;

/* A failed simulation (wheel lift, ...) is a finite penalty: nmsimplex2 stops with an
 * error on a non-finite value while it shrinks the simplex. */
static double nm_f(const gsl_vector *x, void *params)
{
  nm_data *d = params;
  double w[RO_MAX_COEF];
  for (ro_int k = 0; k < d->c->nz; k++) w[k] = gsl_vector_get(x, (size_t)k);
  return ro_shoot_eval(d->c, w, 0) ? d->penalty : d->c->last.value;
}

static void record(ro_solve_info *info, int iter, double f, double size, double t0,
                   ro_progress_fn progress, void *pctx)
{
  ro_iter it = {iter, 0, f, NAN, NAN, NAN, size, NAN, NAN, ro_shoot_now() - t0};
  if (info->nhist < RO_SOLVER_HISTORY) info->hist[info->nhist++] = it;
  if (progress) progress(pctx, &it);
}

typedef struct nm_work {
  gsl_multimin_fminimizer *s;
  gsl_vector *x, *step;
} nm_work;

static void work_free(nm_work *w)
{
  if (w->s) gsl_multimin_fminimizer_free(w->s);
  if (w->x) gsl_vector_free(w->x);
  if (w->step) gsl_vector_free(w->step);
}

/* Status after the restarts: converged when a restart confirmed the point, else which
 * limit stopped it. */
static ro_solve_status nm_status(int gsl_rc, int confirmed, int timed_out)
{
  if (gsl_rc != GSL_SUCCESS && gsl_rc != GSL_CONTINUE) return RO_SOLVE_ERROR;
  if (confirmed) return RO_SOLVE_CONVERGED;
  if (nm_stop) return RO_SOLVE_INTERRUPTED;
  return timed_out ? RO_SOLVE_TIME_LIMIT : RO_SOLVE_MAX_ITER;
}

/* Progress over all restarts. */
typedef struct nm_state {
  int iter;          /* iterations so far */
  double best;       /* best vertex value so far */
  int collapsed;     /* the last run ended on the simplex size */
  int timed_out;
} nm_state;

/* One simplex run until its size falls below nm_size_tol or a limit stops it. */
static int nm_loop(shoot_ctx *c, nm_work *w, ro_progress_fn progress, void *pctx,
                   ro_solve_info *info, nm_state *ns)
{
  long max_evals = c->opt.max_evals > 0 ? c->opt.max_evals : RO_SHOOT_NM_MAX_EVALS_DEFAULT;
  double tl = c->p->solver.time_limit;
  int rc = GSL_CONTINUE;
  ns->collapsed = 0;
  while (c->n_eval < max_evals && !nm_stop) {
    rc = gsl_multimin_fminimizer_iterate(w->s);
    if (rc) break;
    double size = gsl_multimin_fminimizer_size(w->s);
    info->iterations = ++ns->iter;
    if (w->s->fval < ns->best) {  /* a better best vertex: the accepted iterate */
      ns->best = w->s->fval;
      record(info, ns->iter, ns->best, size, c->t0, progress, pctx);
    }
    if (size < c->opt.nm_size_tol) {
      ns->collapsed = 1;
      break;
    }
    if (tl > 0 && ro_shoot_now() - c->t0 > tl) {
      ns->timed_out = 1;
      break;
    }
  }
  return rc;
}

/* A fresh first simplex (step nm_step) at the best vertex x. */
static int nm_start(shoot_ctx *c, nm_work *w, gsl_multimin_function *F, const gsl_vector *x)
{
  if (x != w->x) gsl_vector_memcpy(w->x, x);
  for (ro_int k = 0; k < c->nz; k++) gsl_vector_set(w->step, (size_t)k, c->opt.nm_step);
  return gsl_multimin_fminimizer_set(w->s, F, w->x, w->step);
}

/* Simplex runs from w->x until a restart at the collapsed simplex's best vertex gains
 * less than RO_SHOOT_STALL_FACTOR x rtol (relative): a collapsed simplex alone does not
 * mean a minimum (docs/shooting.md section 5).  *confirmed = 1 then. */
static int nm_restarts(shoot_ctx *c, nm_work *w, gsl_multimin_function *F, ro_progress_fn progress,
                       void *pctx, ro_solve_info *info, nm_state *ns, int *confirmed)
{
  double f_prev = HUGE_VAL;
  int rc = nm_start(c, w, F, w->x), runs = 0;
  if (rc == GSL_SUCCESS)
    record(info, 0, ns->best, gsl_multimin_fminimizer_size(w->s), c->t0, progress, pctx);
  while (rc == GSL_SUCCESS) {
    rc = nm_loop(c, w, progress, pctx, info, ns);
    if (!ns->collapsed) break;  /* a limit, Ctrl-C or a GSL error */
    double f = w->s->fval;
    if (runs++ > 0 && f_prev - f <= RO_SHOOT_STALL_FACTOR * c->rtol * fabs(f_prev)) {
      *confirmed = 1;
      break;
    }
    f_prev = f;
    rc = nm_start(c, w, F, gsl_multimin_fminimizer_x(w->s));
  }
  snprintf(info->ipopt_status_name, sizeof info->ipopt_status_name,
           "Nelder-Mead: %d simplex runs", runs + !ns->collapsed);
  return rc;
}

ro_status ro_shoot_nelder_mead(shoot_ctx *c, double *w, ro_progress_fn progress, void *pctx,
                               ro_solve_info *info, ro_error *err)
{
  memset(info, 0, sizeof *info);
  snprintf(info->ipopt_status_name, sizeof info->ipopt_status_name, "Nelder-Mead");
  info->hist = ro_malloc(sizeof(ro_iter) * RO_SOLVER_HISTORY);
  nm_data d = {c, 0.0};
  nm_work W = {gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, (size_t)c->nz),
               gsl_vector_alloc((size_t)c->nz), gsl_vector_alloc((size_t)c->nz)};
  if (!info->hist || !W.s || !W.x || !W.step) {
    work_free(&W);
    return ro_error_set(err, RO_ERR_NOMEM, "shoot: out of memory (Nelder-Mead)");
  }
  if (ro_shoot_eval(c, w, 0)) {
    work_free(&W);
    return ro_error_set(err, RO_ERR_NUMERIC, "shoot: the starting curve cannot be simulated: %s",
                        c->last.message);
  }
  c->start_f = c->last.value;
  d.penalty = 1e6 * fabs(c->last.value) + 1.0;
  info->kkt_primal = info->kkt_dual = info->kkt_compl = info->kkt_error = NAN;
  info->inf_pr = info->inf_du = info->obj_scaling = NAN;
  for (ro_int k = 0; k < c->nz; k++) gsl_vector_set(W.x, (size_t)k, w[k]);
  gsl_multimin_function F = {nm_f, (size_t)c->nz, &d};
  gsl_error_handler_t *old = gsl_set_error_handler_off();  /* GSL's default aborts */
  nm_state ns = {0, c->start_f, 0, 0};
  int confirmed = 0;
  nm_stop = 0;
  int rc = nm_restarts(c, &W, &F, progress, pctx, info, &ns, &confirmed);
  gsl_set_error_handler(old);
  info->t_total = ro_shoot_now() - c->t0;  /* from the start, as the history */
  info->status = nm_status(rc, confirmed, ns.timed_out);
  info->n_f = c->n_eval;
  info->obj = W.s->fval;
  info->ipopt_status = rc;
  for (ro_int k = 0; k < c->nz; k++) w[k] = gsl_vector_get(W.s->x, (size_t)k);
  if (rc != GSL_SUCCESS && rc != GSL_CONTINUE)
    snprintf(info->ipopt_status_name, sizeof info->ipopt_status_name, "GSL: %.40s",
             gsl_strerror(rc));
  work_free(&W);
  return RO_OK;
}
