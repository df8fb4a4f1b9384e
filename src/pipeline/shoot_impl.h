/* Private parts of the shooting optimizer (shoot.h; docs/shooting.md). */
#ifndef RAILOPT_SHOOT_IMPL_H
#define RAILOPT_SHOOT_IMPL_H

#include "railopt/bc.h"
#include "railopt/model.h"
#include "railopt/nlp.h"
#include "railopt/shoot.h"
#include "railopt/sim_sens.h"

/* One shooting solve: the model, the parametrization, the simulation workspace and the
 * cache of the last evaluation (one simulation per z serves f and its gradient). */
typedef struct shoot_ctx {
  const ro_problem *p;
  ro_shoot_options opt;
  ro_model *model;
  ro_bc *bc;
  ro_route route;            /* starting curve */
  ro_sim_sens *sens;
  ro_int nz, nA;
  double L[RO_MAX_COEF * RO_MAX_COEF]; /* Cholesky factor of the shape Gram matrix */
  double M[RO_MAX_COEF * RO_MAX_COEF]; /* z = M w, M = L^-T (shoot_metric.c) */
  double w[RO_MAX_COEF];     /* cache key: the optimizer's variables */
  double gw[RO_MAX_COEF];    /* gradient in w of the cached point */
  int have;                  /* cache holds z */
  int have_grad;             /* ... with the gradient */
  ro_sim_sens_result last;   /* its simulation */
  long n_eval, n_eval_sens;  /* simulations by the optimizer */
  double t_eval;             /* their wall time, s */
  double t0;                 /* start of the optimizer */
  double best_f;             /* best objective seen, and its w */
  double best_w[RO_MAX_COEF];
  double wfinal[RO_MAX_COEF]; /* w of the final iterate */
  double rtol;               /* of the optimizer's simulations */
  double start_f;            /* objective of the starting curve (Nelder-Mead) */
  ro_progress_fn progress;   /* the caller's progress callback, and its context */
  void *pctx;
  double hist_f[RO_SHOOT_STALL_ITER + 1]; /* best objective of the last iterations */
  int n_hist;
  int stalled;               /* the stall test stopped Ipopt */
  int evals_hit;             /* the simulation limit opt.max_evals stopped Ipopt */
  double stall_dec;          /* relative decrease over the window */
} shoot_ctx;

/* Objective at w (and its gradient c->gw when want_grad); 0 on success, 1 if the
 * simulation failed (the message is in c->last.message).  Cached. */
int ro_shoot_eval(shoot_ctx *c, const double *w, int want_grad);

/* The variables w of the optimizers (shoot_metric.c): M and L from the Gram matrix of
 * the curvature shapes; 1 if it is not positive definite. */
int ro_shoot_metric(shoot_ctx *c);
/* z = M w. */
void ro_shoot_z_of_w(const shoot_ctx *c, const double *w, double *z);
/* w = M^-1 z = L^T z. */
void ro_shoot_w_of_z(const shoot_ctx *c, const double *z, double *w);
/* dJ/dw = M^T dJ/dz. */
void ro_shoot_grad_w(const shoot_ctx *c, const double *gz, double *gw);

/* The unconstrained NLP in z for Ipopt (data = c). */
ro_nlp ro_shoot_nlp(shoot_ctx *c);

/* Gradient shooting: Ipopt from w (in: start, out: last iterate). */
ro_status ro_shoot_ipopt(shoot_ctx *c, double *w, ro_progress_fn progress, void *pctx,
                         ro_solve_info *info, ro_error *err);

/* Derivative-free shooting: Nelder-Mead from w (in: start, out: best vertex). */
ro_status ro_shoot_nelder_mead(shoot_ctx *c, double *w, ro_progress_fn progress, void *pctx,
                               ro_solve_info *info, ro_error *err);

/* Wall-clock time, s. */
double ro_shoot_now(void);

#endif
