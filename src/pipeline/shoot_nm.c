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

/* Status after the loop: converged on the size, else which limit stopped it. */
static ro_solve_status nm_status(shoot_ctx *c, int gsl_rc, double size, int timed_out)
{
  if (gsl_rc != GSL_SUCCESS && gsl_rc != GSL_CONTINUE) return RO_SOLVE_ERROR;
  if (size < c->opt.nm_size_tol) return RO_SOLVE_CONVERGED;
  if (nm_stop) return RO_SOLVE_INTERRUPTED;
  return timed_out ? RO_SOLVE_TIME_LIMIT : RO_SOLVE_MAX_ITER;
}

static int nm_loop(shoot_ctx *c, nm_work *w, ro_progress_fn progress, void *pctx,
                   ro_solve_info *info, double *size, int *timed_out)
{
  long max_evals = c->opt.max_evals > 0 ? c->opt.max_evals : RO_SHOOT_NM_MAX_EVALS_DEFAULT;
  double tl = c->p->solver.time_limit, best = c->start_f;
  int rc = GSL_CONTINUE;
  record(info, 0, best, gsl_multimin_fminimizer_size(w->s), c->t0, progress, pctx);
  for (int it = 1; c->n_eval < max_evals && !nm_stop; it++) {
    rc = gsl_multimin_fminimizer_iterate(w->s);
    if (rc) break;
    *size = gsl_multimin_fminimizer_size(w->s);
    info->iterations = it;
    if (w->s->fval < best) {  /* a better best vertex: the accepted iterate */
      best = w->s->fval;
      record(info, it, best, *size, c->t0, progress, pctx);
    }
    if (*size < c->opt.nm_size_tol) break;
    if (tl > 0 && ro_shoot_now() - c->t0 > tl) {
      *timed_out = 1;
      break;
    }
  }
  return rc;
}

ro_status ro_shoot_nelder_mead(shoot_ctx *c, double *w, ro_progress_fn progress, void *pctx,
                               ro_solve_info *info, ro_error *err)
{
  memset(info, 0, sizeof *info);
  snprintf(info->ipopt_status_name, sizeof info->ipopt_status_name, "none (Nelder-Mead)");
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
  info->inf_pr = info->inf_du = NAN;
  for (ro_int k = 0; k < c->nz; k++) {
    gsl_vector_set(W.x, (size_t)k, w[k]);
    gsl_vector_set(W.step, (size_t)k, c->opt.nm_step);
  }
  gsl_multimin_function F = {nm_f, (size_t)c->nz, &d};
  gsl_error_handler_t *old = gsl_set_error_handler_off();  /* GSL's default aborts */
  double size = HUGE_VAL;
  int timed_out = 0, rc = gsl_multimin_fminimizer_set(W.s, &F, W.x, W.step);
  nm_stop = 0;
  if (rc == GSL_SUCCESS) rc = nm_loop(c, &W, progress, pctx, info, &size, &timed_out);
  gsl_set_error_handler(old);
  info->t_total = ro_shoot_now() - c->t0;  /* from the start, as the history */
  info->status = nm_status(c, rc, size, timed_out);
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
