/**
 * @file ocp.h
 * @brief A general optimal control problem in the independent variable s.
 *
 * The collocation transcription (transcription.h) works on this interface, not on a
 * vehicle: the design problem (vehicle model on a route with free curve coefficients)
 * is one ro_ocp (ro_design_ocp_create), the validation problems with known optima
 * (Betts-Huffman parameter identification, Bryson-Denham, ...) are others.
 *
 *   minimise    objective over one output y_obj(s)          (transcription.h)
 *               + phi(x(s1), p)                             (terminal cost, optional)
 *   subject to  dx/ds = f(s, x, u, p),   s in [s0, s1]
 *               y_lo <= y(s, x, u, p) <= y_hi               at every collocation point
 *               x_lo <= x <= x_hi, u_lo <= u <= u_hi, p_lo <= p <= p_hi
 *               x0_lo <= x(s0) <= x0_hi, x1_lo <= x(s1) <= x1_hi
 *               e_lo <= E0 x(s0) + E1 x(s1) <= e_hi         (linear endpoint rows)
 *
 * f and y may be non-smooth in s only at the breakpoints, which become mesh nodes; at
 * a breakpoint the evaluation takes `side` (+1: limit from the right, -1: from the left).
 * Jacobians are dense column-major blocks with CSC patterns declared once (as model.h).
 * Outputs flagged `linear_p` depend on p only and linearly (geometry quantities of the
 * curve): the transcription imposes their bounds as linear constraints.
 *
 * Second derivatives are optional (docs/collocation.md section 7): an OCP with a `hess`
 * callback and its lower-triangle pattern `pat_hess` gets an exact Hessian of the
 * Lagrangian; without one the transcription differences the Jacobians.
 *
 * A terminal (Mayer) cost phi(x(s1), p) comes with its exact gradient and Hessian
 * (`terminal`, docs/collocation.md section 5.5).  A free final time is an OCP of its own
 * (ro_ocp_free_time_create, section 1.1): the problem in t on [t0, tf] rescaled to
 * tau in [0, 1] with tf appended to the parameters.
 */
#ifndef RAILOPT_OCP_H
#define RAILOPT_OCP_H

#include "railopt/common.h"
#include "railopt/csc.h"
#include "railopt/nlp.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Evaluation at one point; any output pointer may be NULL.  f[nx], y[ny];
 *  fx[nx*nx], fu[nx*nu], fp[nx*np], yx[ny*nx], yu[ny*nu], yp[ny*np] dense column-major.
 *  Returns 0, > 0 recoverable (non-finite), < 0 fatal. */
typedef int (*ro_ocp_eval_fn)(void *data, double s, int side, const double *x,
                              const double *u, const double *p, double *f, double *y,
                              double *fx, double *fu, double *fp, double *yx, double *yu,
                              double *yp);

/** Optional: the gradient of wf^T f + wy^T y over (x, u, p) at one point into gx[nx],
 *  gu[nu] (NULL if nu = 0) and gp[np] (NULL: not wanted).  The Hessian differences call
 *  it in place of the full Jacobians when a problem can contract them more cheaply
 *  (the design OCP skips the chain rule to p).  NULL callback: formed from eval. */
typedef int (*ro_ocp_lag_grad_fn)(void *data, double s, int side, const double *x,
                                  const double *u, const double *p, const double *wf,
                                  const double *wy, double *gx, double *gu, double *gp);

/** Optional second-order callback: the Hessian of wf^T f + wy^T y (wf[nx], wy[ny]) with
 *  respect to V = (x, u, p), nv = nx + nu + np in that order, exact up to rounding.
 *  H receives the values of the lower triangle (row >= column of V) in the order of
 *  the OCP's pat_hess (pat_hess->p[nv] entries); entries of the pattern that vanish at
 *  this point are written as zero.  with_p = 0 (p_active says f, y do not depend on p
 *  here): only the entries with row and column in (x, u) are read, the others need not
 *  be written.  Never allocates.  Returns 0, > 0 recoverable (non-finite), < 0 fatal. */
typedef int (*ro_ocp_hess_fn)(void *data, double s, int side, const double *x,
                              const double *u, const double *p, const double *wf,
                              const double *wy, int with_p, double *H);

/** 1 if f or y may depend on p at (s, side), 0 if structurally not (e.g. on the
 *  straight before the transition).  NULL callback: always 1. */
typedef int (*ro_ocp_p_active_fn)(void *data, double s, int side);

/** Optional terminal cost phi(x1, p) at x1 = x(s1) (docs/collocation.md section 5.5):
 *  its value into *phi, its gradient into gx[nx] and gp[np], and the lower triangle of
 *  its Hessian over W = (x1, p), nw = nx + np in that order, into H in the order of the
 *  OCP's pat_terminal (pat_terminal->p[nw] entries; vanishing entries written as zero).
 *  Any output may be NULL (not wanted).  data is the OCP's terminal_data.  Never
 *  allocates.  Returns 0, > 0 recoverable (non-finite), < 0 fatal. */
typedef int (*ro_ocp_terminal_fn)(void *data, const double *x1, const double *p,
                                  double *phi, double *gx, double *gp, double *H);

/** Largest number of breakpoints of one OCP. */
#define RO_OCP_MAX_BREAKS 64
/** Most weighted terms of an objective (ro_ocp obj_nterm). */
#define RO_OCP_MAX_OBJ_TERMS 8
/** Most composite rows over the objective's max_abs terms (ro_ocp obj_ncomp). */
#define RO_OCP_MAX_COMP 4

/** A composite row g(tau) = c0 + sum_t c[t] tau_t^e[t] over the bound variables tau_t of
 *  the objective's max_abs terms (docs/collocation.md section 5.8): a row lo <= g <= hi,
 *  or with obj_worst a worst-case row g - zeta <= 0 (lo, hi not used). */
typedef struct ro_ocp_comp {
  double c[RO_OCP_MAX_OBJ_TERMS]; /**< coefficient of each term's tau (0: not in the row;
                                       non-zero only on max_abs terms) */
  double e[RO_OCP_MAX_OBJ_TERMS]; /**< its exponent (> 0; 1: linear) */
  double c0;                      /**< constant */
  double lo, hi;                  /**< row bounds without obj_worst (-HUGE_VAL, HUGE_VAL: none) */
} ro_ocp_comp;
/** Largest number of linear endpoint rows. */
#define RO_OCP_MAX_LINEND 8

/** An optimal control problem.  Arrays are owned by whoever created the ro_ocp and
 *  freed by its destroy callback. */
typedef struct ro_ocp {
  const char *name;               /**< problem name */
  ro_int nx, nu, np, ny;          /**< states, controls, parameters, outputs */
  double s0, s1;                  /**< horizon */
  double s_rest;                  /**< the solution is known to stay at rest (x = x(s0),
                                       f = 0) on [s0, s_rest]: one interval there
                                       (s_rest <= s0: none) */
  ro_int nbreak;                  /**< number of interior breakpoints */
  double breaks[RO_OCP_MAX_BREAKS]; /**< sorted interior breakpoints in (s0, s1) */
  const char *const *x_names;     /**< [nx] */
  const char *const *u_names;     /**< [nu] (NULL if nu = 0) */
  const char *const *p_names;     /**< [np] */
  const char *const *y_names;     /**< [ny] */
  ro_csc *pat_fx, *pat_fu, *pat_fp; /**< patterns of f's Jacobians (owned, freed by ro_ocp_free) */
  ro_csc *pat_yx, *pat_yu, *pat_yp; /**< patterns of y's Jacobians (owned) */
  unsigned char *linear_p;        /**< [ny] 1: output depends on p only, linearly */
  double *x_lo, *x_hi;            /**< [nx] path bounds on states (+-HUGE_VAL: none) */
  double *u_lo, *u_hi;            /**< [nu] bounds on controls */
  double *p_lo, *p_hi;            /**< [np] bounds on parameters */
  double *y_lo, *y_hi;            /**< [ny] path bounds on outputs (+-HUGE_VAL: none) */
  double *x0_lo, *x0_hi;          /**< [nx] bounds on x(s0) (equal: fixed) */
  double *x1_lo, *x1_hi;          /**< [nx] bounds on x(s1) */
  ro_int nlinend;                 /**< number of linear endpoint rows */
  double *E0, *E1;                /**< [nlinend * nx] row-major endpoint coefficients */
  double *e_lo, *e_hi;            /**< [nlinend] their bounds */
  double *x_scale, *u_scale, *p_scale, *y_scale; /**< typical magnitudes (> 0) */
  double p_step;                  /**< size of a parameter change over which f and y are
                                       close to linear: the Hessian differences step
                                       cbrt(eps) p_step in p (<= 0: p_scale) */
  ro_ocp_eval_fn eval;            /**< evaluation callback */
  ro_ocp_p_active_fn p_active;    /**< parameter dependence (NULL: always) */
  ro_ocp_lag_grad_fn lag_grad;    /**< contracted gradient (NULL: from eval) */
  ro_ocp_hess_fn hess;            /**< second-order callback (NULL: none; the transcription
                                       then differences the Jacobians) */
  ro_csc *pat_hess;               /**< nv x nv lower-triangle pattern of hess, rows sorted
                                       in each column, V = (x, u, p) (owned, freed by
                                       ro_ocp_free; NULL when hess is NULL) */
  int hess_by_differences;        /**< 1: hess itself differences Jacobians (the design OCP
                                       of a model without second derivatives, through
                                       ro_model_hess_diff): `hessian = exact` then uses the
                                       transcription's own differences, which need fewer
                                       evaluations, and says so; hess stays available for
                                       checks (RO_COLLOC_HESS_OCP).  0: hess is analytic */
  ro_ocp_terminal_fn terminal;    /**< terminal cost phi(x(s1), p) added to the objective
                                       (NULL: none; docs/collocation.md section 5.5) */
  ro_csc *pat_terminal;           /**< (nx + np) x (nx + np) lower-triangle pattern of
                                       terminal's Hessian over W = (x1, p), rows sorted in
                                       each column (owned, freed by ro_ocp_free; required
                                       with terminal, zero entries allowed) */
  void *terminal_data;            /**< data passed to terminal (not freed by the OCP) */
  ro_int obj_nterm;               /**< weighted terms of the objective (0: one, the output
                                       given to the transcription, weight 1): the running
                                       objective is sum_t obj_weight[t] kind_t(y_obj_out[t])
                                       (docs/collocation.md section 5.6) */
  ro_int obj_out[RO_OCP_MAX_OBJ_TERMS];    /**< [obj_nterm] the terms' outputs */
  double obj_weight[RO_OCP_MAX_OBJ_TERMS]; /**< [obj_nterm] their weights (> 0) */
  int obj_kind[RO_OCP_MAX_OBJ_TERMS];      /**< [obj_nterm] each term's kind as its
                                                ro_objective_kind (transcription.h) + 1;
                                                0: the kind given to the transcription */
  int obj_worst;                  /**< 1: the objective is the worst case max_t w_t J_t of
                                       the terms, an epigraph variable (docs/collocation.md
                                       section 5.7); 0: their sum */
  int obj_window[RO_OCP_MAX_OBJ_TERMS];   /**< 1: max_abs term t takes the maximum over the
                                               points with s in [obj_win_lo[t], obj_win_hi[t]]
                                               only (section 5.8); 0: over the horizon */
  double obj_win_lo[RO_OCP_MAX_OBJ_TERMS]; /**< window start (with obj_window[t]) */
  double obj_win_hi[RO_OCP_MAX_OBJ_TERMS]; /**< window end (with obj_window[t]) */
  double obj_tau_lo[RO_OCP_MAX_OBJ_TERMS]; /**< > 0: lower bound of max_abs term t's tau
                                                (keeps tau^e's Hessian finite, e < 2;
                                                section 5.8); <= 0: none */
  int obj_ncomp;                  /**< composite rows (0: none): with obj_worst they replace
                                       the per-term rows w_t J_t - zeta <= 0, every term then
                                       max_abs; without, they are bound rows and max_abs terms
                                       of weight 0 are allowed (section 5.8) */
  ro_ocp_comp obj_comp[RO_OCP_MAX_COMP]; /**< [obj_ncomp] the rows */
  void (*destroy)(void *data);    /**< frees data and the arrays (NULL allowed) */
  void *data;                     /**< problem data */
} ro_ocp;

/** Free an OCP through its destroy callback, then the struct (NULL allowed). */
void ro_ocp_free(ro_ocp *ocp);

/** Allocate an OCP of the given sizes with every bound array allocated and set to
 *  "none" (+-HUGE_VAL), every scale to 1, linear_p to 0, dense Jacobian patterns and no
 *  second derivatives (hess, pat_hess NULL); the caller fills the callbacks and names
 *  and may replace the patterns.  destroy must free data
 *  only: the arrays and patterns are freed by ro_ocp_free.  NULL on failure. */
ro_ocp *ro_ocp_alloc(ro_int nx, ro_int nu, ro_int np, ro_int ny, ro_int nlinend);

/** A free-final-time OCP from `inner`, a problem in time t on [t0, tf] (t0 = inner->s0;
 *  inner->s1 is not used): the standard time
 *  scaling t = t0 + tau (tf - t0), tau in [0, 1] (docs/collocation.md section 1.1).
 *  The result has s in [0, 1], inner's states, controls, bounds, endpoint rows and
 *  scales, the parameters (p, tf) with tf the last one, bounded by
 *  tf_lo <= tf <= tf_hi (t0 < tf_lo < tf_hi, HUGE_VAL allowed for tf_hi), and
 *      f'(tau, x, u, p, tf) = (tf - t0) f(t0 + tau (tf - t0), x, u, p),
 *      y'_k = y_k (k < ny; path bounds unchanged),
 *      y'_ny = (tf - t0) y_cost, named "dt*<name of y_cost>", when cost >= 0
 *  (cost: the output of the running cost; the objective `integral` over y'_ny is then
 *  int_t0^tf y_cost dt).  Jacobians and, when inner has hess, the Hessian of the
 *  Lagrangian are exact, formed from inner's (dense patterns).  Limits: f and y must
 *  not depend on t (autonomous: d/dtf of the time argument is not formed), inner has no
 *  breakpoints, no rest piece and no terminal cost (give the result one: its p ends with
 *  tf, so phi may depend on tf, e.g. phi = tf for minimum time).  Takes ownership of
 *  inner (freed with the result, also on failure).  tf_scale > 0: tf's typical size.
 *  RO_ERR_INPUT for a violated limit or bound, RO_ERR_NOMEM. */
ro_status ro_ocp_free_time_create(ro_ocp *inner, ro_int cost, double tf_lo, double tf_hi,
                                  double tf_scale, ro_ocp **out, ro_error *err);

/** Index of an output by name, -1 if none. */
ro_int ro_ocp_output_index(const ro_ocp *ocp, const char *name);

/** Check the derivatives of an OCP at one point: (s, side), V[nv] = (x, u, p), weights
 *  wf[nx], wy[ny].  The point is seen as an NLP in V whose constraints are (f, y) with
 *  multipliers (wf, wy), and ro_nlp_check_derivatives_tol compares every Jacobian entry
 *  and, when the OCP has hess, every entry of hess (with_p = 1) against
 *  Richardson-extrapolated central differences of the Jacobians, counting difference
 *  entries outside the declared patterns (chk->jac_missing, hess_missing).  Steps follow
 *  x_scale, u_scale and p_scale.  hess_row_rel: the Hessian entries' floor
 *  relative to their row's largest (docs/collocation.md section 7.6).  Allocates. */
ro_status ro_ocp_check_point(const ro_ocp *o, double s, int side, const double *V,
                             const double *wf, const double *wy, double atol,
                             double hess_row_rel, ro_deriv_check *chk, ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
