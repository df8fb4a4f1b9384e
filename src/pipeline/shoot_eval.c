/* Shooting evaluations: the objective of z by one CVODES run (with the gradient by
 * forward sensitivities), cached, and the small unconstrained NLP in z that Ipopt
 * solves (docs/shooting.md sections 1-4). */
#include "shoot_impl.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

double ro_shoot_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Same point: Ipopt recomputes a trial point x + alpha d in more than one way, which
 * may differ in the last bits. */
static int same_point(const double *a, const double *b, ro_int n)
{
  for (ro_int k = 0; k < n; k++)
    if (fabs(a[k] - b[k]) > 4 * DBL_EPSILON * fmax(1.0, fabs(a[k]))) return 0;
  return 1;
}

int ro_shoot_eval(shoot_ctx *c, const double *w, int want_grad)
{
  size_t nb = sizeof(double) * (size_t)c->nz;
  if (c->have && same_point(w, c->w, c->nz) && (c->have_grad || !want_grad))
    return c->last.ok ? 0 : 1;
  double z[RO_MAX_COEF], A[RO_MAX_COEF];
  ro_shoot_z_of_w(c, w, z);
  ro_bc_coeffs(c->bc, z, A);  /* A = A_p + N z: the conditions hold exactly (bc.h) */
  ro_error err;
  double t = ro_shoot_now();
  ro_status st = ro_sim_sens_run(c->sens, A, want_grad, &c->last, &err);
  c->t_eval += ro_shoot_now() - t;
  c->n_eval++;
  c->n_eval_sens += want_grad != 0;
  memcpy(c->w, w, nb);
  c->have = 1, c->have_grad = want_grad;
  if (st != RO_OK) c->last.ok = 0;
  if (!c->last.ok) return 1;
  if (want_grad) ro_shoot_grad_w(c, c->last.grad, c->gw);
  if (c->last.value < c->best_f) {
    c->best_f = c->last.value;
    memcpy(c->best_w, w, nb);
  }
  return 0;
}

static int nlp_bounds(void *d, double *x_l, double *x_u, double *g_l, double *g_u)
{
  shoot_ctx *c = d;
  (void)g_l, (void)g_u;
  for (ro_int k = 0; k < c->nz; k++) x_l[k] = -HUGE_VAL, x_u[k] = HUGE_VAL;
  return 0;
}

/* f and its gradient come from the same simulation: the gradient is computed with the
 * first request for a new z (Ipopt asks for it at every accepted point). */
static int nlp_f(void *d, const double *x, int new_x, double *f)
{
  shoot_ctx *c = d;
  (void)new_x;
  if (ro_shoot_eval(c, x, 1)) return 1;
  *f = c->last.value;
  return 0;
}

static int nlp_grad(void *d, const double *x, int new_x, double *g)
{
  shoot_ctx *c = d;
  (void)new_x;
  if (ro_shoot_eval(c, x, 1)) return 1;
  memcpy(g, c->gw, sizeof(double) * (size_t)c->nz);
  return 0;
}

static int nlp_g(void *d, const double *x, int new_x, double *g)
{
  (void)d, (void)x, (void)new_x, (void)g;
  return 0;
}

static int nlp_jac_structure(void *d, ro_int *irow, ro_int *jcol)
{
  (void)d, (void)irow, (void)jcol;
  return 0;
}

static int nlp_jac(void *d, const double *x, int new_x, double *vals)
{
  (void)d, (void)x, (void)new_x, (void)vals;
  return 0;
}

ro_nlp ro_shoot_nlp(shoot_ctx *c)
{
  ro_nlp n;
  memset(&n, 0, sizeof n);
  n.n = c->nz, n.m = 0, n.nnz_jac = 0, n.nnz_hess = 0;
  n.bounds = nlp_bounds;
  n.eval_f = nlp_f;
  n.eval_grad_f = nlp_grad;
  n.eval_g = nlp_g;
  n.jac_structure = nlp_jac_structure;
  n.eval_jac = nlp_jac;
  n.data = c;
  return n;
}

/* The accepted iterates pass through here: the user's progress, the simulation limit
 * opt.max_evals (checked per iteration) and the stall test (docs/shooting.md section 4):
 * the best objective decreased by less than RO_SHOOT_STALL_FACTOR x rtol (relative)
 * over the last RO_SHOOT_STALL_ITER iterations, i.e. below what the simulation
 * resolves. */
static void on_iter(void *d, const ro_iter *it)
{
  shoot_ctx *c = d;
  if (c->opt.max_evals > 0 && c->n_eval >= c->opt.max_evals) {
    c->evals_hit = 1;
    ro_solver_request_stop();
  }
  const int K = RO_SHOOT_STALL_ITER;
  double best = c->n_hist ? fmin(it->obj, c->hist_f[c->n_hist - 1]) : it->obj;
  if (c->n_hist == K + 1) {  /* window of the last K + 1 best values */
    memmove(c->hist_f, c->hist_f + 1, sizeof(double) * (size_t)K);
    c->n_hist--;
  }
  c->hist_f[c->n_hist++] = best;
  if (c->n_hist == K + 1) {
    c->stall_dec = (c->hist_f[0] - best) / fabs(c->hist_f[0]);
    if (c->stall_dec < RO_SHOOT_STALL_FACTOR * c->rtol) {
      c->stalled = 1;
      ro_solver_request_stop();
    }
  }
  if (c->progress) c->progress(c->pctx, it);
}

ro_status ro_shoot_ipopt(shoot_ctx *c, double *w, ro_progress_fn progress, void *pctx,
                         ro_solve_info *info, ro_error *err)
{
  ro_nlp nlp = ro_shoot_nlp(c);
  ro_solver_settings set = c->p->solver;
  set.hessian = RO_HESSIAN_LIMITED_MEMORY;
  c->progress = progress, c->pctx = pctx;
  c->n_hist = 0, c->stalled = 0, c->evals_hit = 0;
  ro_status st = ro_solver_solve(&nlp, &set, w, NULL, NULL, NULL, on_iter, c, info, err);
  if (st == RO_OK && c->evals_hit && info->status == RO_SOLVE_INTERRUPTED) {
    info->status = RO_SOLVE_MAX_ITER;  /* a limit, as Nelder-Mead's (shoot_nm.c) */
    snprintf(info->ipopt_status_name, sizeof info->ipopt_status_name,
             "simulation limit: %ld >= %ld", c->n_eval, c->opt.max_evals);
  } else if (st == RO_OK && c->stalled && info->status == RO_SOLVE_INTERRUPTED) {
    info->status = RO_SOLVE_CONVERGED;
    snprintf(info->ipopt_status_name, sizeof info->ipopt_status_name,
             "interrupted by the stall test: relative decrease %.1e over %d iterations < %g "
             "rtol, the simulation's accuracy", c->stall_dec, RO_SHOOT_STALL_ITER,
             (double)RO_SHOOT_STALL_FACTOR);
  }
  return st;
}
