/**
 * @file nlp.h
 * @brief A sparse nonlinear program as callbacks: what the Ipopt adapter solves.
 *
 *   minimise f(x)  subject to  g_l <= g(x) <= g_u,  x_l <= x <= x_u.
 *
 * Jacobian and Hessian are triplets whose structure is asked once; the values are then
 * written in the same order.  The Hessian of the Lagrangian
 * obj_factor * f + sum lambda_i g_i is stored as its LOWER triangle (row >= column).
 * Both the collocation transcription and the shooting optimiser provide one.
 * Callbacks return 0 on success, nonzero if the point cannot be evaluated.
 */
#ifndef RAILOPT_NLP_H
#define RAILOPT_NLP_H

#include "railopt/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A sparse NLP. */
typedef struct ro_nlp {
  ro_int n;         /**< number of variables */
  ro_int m;         /**< number of constraints */
  ro_int nnz_jac;   /**< Jacobian triplets */
  ro_int nnz_hess;  /**< Hessian triplets (lower triangle); 0 if no exact Hessian */
  /** Bounds and constraint bounds (+-HUGE_VAL: none). */
  int (*bounds)(void *d, double *x_l, double *x_u, double *g_l, double *g_u);
  /** Objective. */
  int (*eval_f)(void *d, const double *x, int new_x, double *f);
  /** Objective gradient [n]. */
  int (*eval_grad_f)(void *d, const double *x, int new_x, double *grad);
  /** Constraints [m]. */
  int (*eval_g)(void *d, const double *x, int new_x, double *g);
  /** Jacobian triplet structure (0-based). */
  int (*jac_structure)(void *d, ro_int *irow, ro_int *jcol);
  /** Jacobian values in structure order. */
  int (*eval_jac)(void *d, const double *x, int new_x, double *vals);
  /** Hessian triplet structure, lower triangle (NULL: no exact Hessian). */
  int (*hess_structure)(void *d, ro_int *irow, ro_int *jcol);
  /** Hessian values of obj_factor f + lambda^T g in structure order. */
  int (*eval_hess)(void *d, const double *x, int new_x, double obj_factor,
                   const double *lambda, int new_lambda, double *vals);
  /** Scaling (NULL: none): objective factor, x_scale[n], g_scale[m]; Ipopt solves the
   *  problem in scaled quantities obj*f, x_scale*x, g_scale*g. */
  int (*scaling)(void *d, double *obj_scale, double *x_scale, double *g_scale);
  void *data;       /**< passed to every callback */
} ro_nlp;

/** The elastic form of an NLP (docs/collocation.md section 15): every row r with
 *  group[r] = b >= 0 relaxed by two slacks of its group, g_r + s_lo_b >= lo_r and
 *  g_r - s_hi_b <= hi_r with s_lo_b, s_hi_b >= 0, minimising sum_b weight_b (s_lo_b +
 *  s_hi_b); the base objective is dropped, every other row and bound kept.  Opaque. */
typedef struct ro_elastic ro_elastic;

/** The elastic form of base (borrowed: must outlive it) with ngroup groups: group[m]
 *  (-1: row kept), weight[ngroup] (> 0).  Its variables are base's, then s_lo[ngroup],
 *  then s_hi[ngroup]; its rows base's, then the upper sides of the grouped rows.
 *  *out owned by the caller (ro_elastic_free). */
ro_status ro_elastic_create(const ro_nlp *base, ro_int ngroup, const ro_int *group,
                            const double *weight, ro_elastic **out, ro_error *err);

/** The NLP view, for ro_solver_solve (borrowed). */
const ro_nlp *ro_elastic_nlp(const ro_elastic *e);

/** Starting point x[n + 2 ngroup] from base's point x0[n]: the slacks 0. */
void ro_elastic_start(const ro_elastic *e, const double *x0, double *x);

/** Free (NULL allowed). */
void ro_elastic_free(ro_elastic *e);

/** Entries kept in a check's lists of worst entries. */
#define RO_DERIV_TOP 5
/** Longest name of an NLP row or column (ro_colloc_var_name, ro_colloc_con_name). */
#define RO_DERIV_NAME_LEN 96

/** One compared entry of a derivative check. */
typedef struct ro_deriv_entry {
  ro_int row, col;             /**< position: constraint row (Hessian: variable) and
                                    variable column */
  double analytic, fd;         /**< the analytic value and the central difference */
  double rel;                  /**< relative error |a - d| / max(|a|, |d|) */
  char row_name[RO_DERIV_NAME_LEN]; /**< what the row is ("" unless the caller names it:
                                    ro_design_solve does, through the transcription) */
  char col_name[RO_DERIV_NAME_LEN]; /**< what the column is ("" unless named) */
} ro_deriv_entry;

/** Result of a central-difference check of an NLP's derivatives. */
typedef struct ro_deriv_check {
  double jac_worst;            /**< worst relative error of a Jacobian entry */
  ro_int jac_row, jac_col;     /**< its position (-1 if none) */
  double jac_analytic, jac_fd; /**< its two values */
  ro_int jac_checked;          /**< entries compared */
  ro_int jac_missing;          /**< difference entries above atol outside the pattern */
  double hess_worst;           /**< worst relative error of a Hessian entry */
  ro_int hess_row, hess_col;   /**< its position (-1 if none or no exact Hessian) */
  double hess_analytic, hess_fd; /**< its two values */
  ro_int hess_checked;         /**< entries compared */
  ro_int hess_missing;         /**< difference entries above atol outside the pattern */
  ro_int ncols;                /**< columns (variables) differenced */
  ro_int ngroups;              /**< sets of evaluations: groups of columns differenced
                                    together (ro_deriv_options.group; else ncols) */
  ro_int n;                    /**< columns of the NLP */
  ro_int jac_failed;           /**< Jacobian entries whose error exceeds RO_DERIV_JAC_TOL */
  ro_int hess_failed;          /**< Hessian entries whose error exceeds RO_DERIV_HESS_TOL */
  int njac_top, nhess_top;     /**< entries in jac_top and hess_top */
  ro_deriv_entry jac_top[RO_DERIV_TOP];  /**< worst Jacobian entries, worst first */
  ro_deriv_entry hess_top[RO_DERIV_TOP]; /**< worst Hessian entries, worst first */
} ro_deriv_check;

/** Progress of a derivative check: done of total columns differenced, elapsed wall
 *  seconds.  Called after every column. */
typedef void (*ro_deriv_progress_fn)(void *ctx, ro_int done, ro_int total, double elapsed_s);

/** Options of ro_nlp_check_derivatives_opt. */
typedef struct ro_deriv_options {
  double atol;                 /**< absolute floor of a compared difference */
  double hess_row_rel;         /**< Hessian entries' row-relative floor (<= 0: 1e-6) */
  const ro_int *cols;          /**< the columns to difference, each in full (NULL: all) */
  ro_int ncols;                /**< their number */
  int group;                   /**< 1: difference structurally independent columns together
                                    (no shared row in the Jacobian's pattern nor in the
                                    Hessian's): one set of evaluations per group instead
                                    of per column; a wrong entry outside a pattern may
                                    then show in another column of its group (still a
                                    failure).  0: each column alone */
  ro_deriv_progress_fn progress; /**< NULL: none */
  void *progress_ctx;          /**< passed to progress */
} ro_deriv_options;

/** Check the Jacobian (every entry) and, when the NLP has one, the Hessian of the
 *  Lagrangian with multipliers lambda (NULL: pseudo-random in [-1, 1]) and objective
 *  factor 1, by central differences of eval_g and of the Lagrangian gradient at x.
 *  Relative error of an entry: |a - d| / max(|a|, |d|), counted when |a - d| exceeds
 *  atol, the rounding noise of the difference quotient 1e3 eps max(|F(x+h)|,
 *  |F(x-h)|) / (2h) for that row, and a fraction of the largest entry of the row: 1e-8
 *  for the Jacobian, 1e-6 for the Hessian (a Hessian obtained by differencing Jacobians
 *  has that rounding floor).  The differences are Richardson-extrapolated central
 *  differences (truncation error O(h^4)).
 *  Cost: 2n evaluations of g, grad f and the Jacobian: for small problems. */
ro_status ro_nlp_check_derivatives(const ro_nlp *nlp, const double *x, const double *lambda,
                                   double atol, ro_deriv_check *chk, ro_error *err);

/** ro_nlp_check_derivatives with the Hessian entries' row-relative floor given:
 *  hess_row_rel instead of 1e-6.  An analytic Hessian is compared down to a smaller
 *  floor (1e-9 in the tests: the Richardson-extrapolated differences' own accuracy;
 *  docs/collocation.md section 7.6). */
ro_status ro_nlp_check_derivatives_tol(const ro_nlp *nlp, const double *x,
                                       const double *lambda, double atol,
                                       double hess_row_rel, ro_deriv_check *chk,
                                       ro_error *err);

/** ro_nlp_check_derivatives_tol on the columns opt->cols only (every row of each: a
 *  sample of the entries, ro_design_options.deriv_columns), with progress; lists the
 *  worst entries (jac_top, hess_top).  Cost: 4 evaluations of g and 4 of the Lagrangian
 *  gradient per group of columns (ngroups; opt->group). */
ro_status ro_nlp_check_derivatives_opt(const ro_nlp *nlp, const double *x,
                                       const double *lambda, const ro_deriv_options *opt,
                                       ro_deriv_check *chk, ro_error *err);

/** Acceptance thresholds of a derivative check (docs/collocation.md section 6): worst
 *  relative error of a Jacobian entry, and of a Hessian entry (a differenced Hessian). */
#define RO_DERIV_JAC_TOL 1e-6
#define RO_DERIV_HESS_TOL 1e-4

/** 1 if chk passed: worst errors within RO_DERIV_JAC_TOL and RO_DERIV_HESS_TOL and no
 *  difference entry outside the declared patterns. */
int ro_deriv_check_passed(const ro_deriv_check *chk);

#ifdef __cplusplus
}
#endif
#endif
