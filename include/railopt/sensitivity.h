/**
 * @file sensitivity.h
 * @brief Post-optimal sensitivity (docs/sensitivity.md): derivatives of an NLP's
 *        solution with respect to a parameter p from the KKT system at the solution.
 *
 * With the active set held fixed, x*(p) and the multipliers solve F(x, lambda; p) = 0,
 * the stationarity rows of the free variables and the active constraint rows, so
 *
 *   K [dx; dlambda] = -[d grad L / dp; d g_A / dp - d b_A / dp],
 *   K = [H_FF  J_AF^T; J_AF  0],
 *
 * with H the Hessian of the Lagrangian, J_A the Jacobian's active rows, F the variables
 * not fixed and not at an active bound (their dx = the bound's derivative).  K is
 * factored once by KLU and solved for every parameter.
 */
#ifndef RAILOPT_SENSITIVITY_H
#define RAILOPT_SENSITIVITY_H

#include "railopt/common.h"
#include "railopt/geometry.h"
#include "railopt/nlp.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Parameter derivatives of an NLP's functions at a fixed point (x, multipliers). */
typedef struct ro_nlp_dp {
  double *dgrad_l;   /**< [n] d/dp (grad f + J^T mult_g) */
  double *dg;        /**< [m] dg/dp */
  double *dxl, *dxu; /**< [n] derivatives of the variable bounds (0 where infinite) */
  double *dgl, *dgu; /**< [m] derivatives of the constraint bounds */
  double df;         /**< df/dp at fixed x */
  double dl;         /**< dL/dp at fixed x and multipliers, L = f + mult_g^T (g - b) -
                          mult_xl^T (x - x_l) + mult_xu^T (x - x_u), b the bound each
                          row's multiplier presses on: the optimal value's derivative */
} ro_nlp_dp;

/** Allocate the arrays of d for an NLP of n variables and m rows (ro_nlp_dp_free). */
ro_status ro_nlp_dp_alloc(ro_nlp_dp *d, ro_int n, ro_int m, ro_error *err);

/** Free the arrays of d (NULL arrays allowed). */
void ro_nlp_dp_free(ro_nlp_dp *d);

/** Central differences (F(p + h) - F(p - h)) / (2 h) of the callbacks of two NLPs of
 *  the same structure, built at p + h (plus) and p - h (minus), at the fixed point x with
 *  multipliers mg[m], ml[n], mu[n] (Ipopt's signs) into *d (allocated). */
ro_status ro_nlp_param_diff(const ro_nlp *plus, const ro_nlp *minus, const double *x,
                            const double *mg, const double *ml, const double *mu, double h,
                            ro_nlp_dp *d, ro_error *err);

/** What the KKT solve of ro_nlp_sensitivity found. */
typedef struct ro_nlp_sens_info {
  ro_int n_free;        /**< variables in the system (not fixed, at no active bound) */
  ro_int n_fixed;       /**< fixed variables (x_l = x_u) */
  ro_int n_at_bound;    /**< variables at an active bound */
  ro_int n_rows_eq;     /**< equality rows */
  ro_int n_rows_active; /**< active inequality rows */
  ro_int n_weak;        /**< inequality sides within RO_SENS_WEAK_SLACK of their bound with
                             a multiplier below RO_SENS_WEAK_MULT: weakly active, where the
                             fixed active set may not hold (docs/sensitivity.md) */
  ro_int dim;           /**< order of K */
  ro_int nnz;           /**< its entries */
  double rcond;         /**< KLU's reciprocal condition estimate (klu_rcond) */
  double resid;         /**< max over parameters of |K dxi - r| / |r| (infinity norms) */
  double wall_s;        /**< wall time of assembly, factorisation and solves, s */
} ro_nlp_sens_info;

/** Weak activity: slack below this times (1 + |bound|) with |multiplier| below
 *  RO_SENS_WEAK_MULT times (1 + the largest |multiplier| of the rows). */
#define RO_SENS_WEAK_SLACK 1e-6
#define RO_SENS_WEAK_MULT 1e-6

/** Solution derivatives dx[np * n] (parameter k's in dx + k n) of the NLP at the
 *  solution x with multipliers mg, ml, mu, for the np parameters whose derivatives
 *  are dp[np].  Active set: an inequality side is active when its multiplier (of the
 *  right sign) is at least its slack (the split of strict complementarity at
 *  sqrt(mu)); equalities always.  One KLU factorisation of K, np solves.  RO_ERR_NUMERIC
 *  when K is singular (a degenerate active set, no second-order sufficiency). */
ro_status ro_nlp_sensitivity(const ro_nlp *nlp, const double *x, const double *mg,
                             const double *ml, const double *mu, ro_int np,
                             const ro_nlp_dp *dp, double *dx, ro_nlp_sens_info *info,
                             ro_error *err);

/* ---------------------------------------------------------------------------------
 * Sensitivity of a design solve (ro_design_solve with ro_design_options.sens_names)
 * ------------------------------------------------------------------------------- */

/** Largest number of parameters of one solve. */
#define RO_SENS_MAX_PARAMS 16
/** Longest parameter or constraint name. */
#define RO_SENS_NAME_LEN 64
/** Largest number of shadow prices (each side of each bound of [constraints]). */
#define RO_SENS_MAX_SHADOW 64
/** Relative step of the parameter differences: h = RO_SENS_STEP |p| (|p| = 0:
 *  h = RO_SENS_STEP); about eps^(1/3), where truncation (h^2) and rounding
 *  (eps / h) errors of a central difference balance (docs/sensitivity.md 3). */
#define RO_SENS_STEP 1e-5

/** Derivatives of the optimum with respect to one parameter. */
typedef struct ro_sens_param {
  char name[RO_SENS_NAME_LEN]; /**< `section.key`, e.g. "vehicle.speed" */
  double value;                /**< the parameter's value */
  double h;                    /**< the difference step */
  double qf1;                  /**< dQF1/dp: the objective as reported ("qf1", the exact
                                    |y| of the collocation outputs) along the tangent */
  double objective_nlp;        /**< d(f at the optimum)/dp of the NLP's objective along the tangent */
  double dl;                   /**< dL/dp at the fixed solution: equals objective_nlp at a
                                    regular optimum (the check) */
  double coef[RO_MAX_COEF];    /**< dA_i/dp, i = 3 ... */
  double l0;                   /**< dl0/dp: the transition length's (0 unless the length
                                    follows the rule) */
} ro_sens_param;

/** The shadow price of one side of a bound of [constraints]: the derivative of the
 *  optimal NLP objective with respect to the bound's value, -sum of the multipliers of
 *  its active rows (docs/sensitivity.md 5). */
typedef struct ro_shadow_price {
  char name[RO_SENS_NAME_LEN]; /**< the bounded quantity */
  int line;                    /**< its line in the problem file (0: none) */
  int upper;                   /**< 1: the upper bound, 0: the lower */
  double bound;                /**< the bound's value */
  double price;                /**< d f* / d bound */
  ro_int nactive;              /**< active rows (points) of that side */
} ro_shadow_price;

/** Sensitivity figures of a solve. */
typedef struct ro_sens_result {
  int computed;                /**< 1 if the derivatives were computed */
  char message[512];           /**< why not ("" when computed or not asked for) */
  ro_int np;                   /**< parameters */
  ro_sens_param p[RO_SENS_MAX_PARAMS]; /**< each one's derivatives */
  ro_nlp_sens_info kkt;        /**< the KKT solve */
  ro_int nshadow;              /**< shadow prices (active bound sides) */
  ro_shadow_price shadow[RO_SENS_MAX_SHADOW]; /**< each of them */
  double wall_s;               /**< wall time of the sensitivity step, s */
} ro_sens_result;

#ifdef __cplusplus
}
#endif
#endif
