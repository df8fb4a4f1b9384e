/**
 * @file compare.h
 * @brief One problem, four curves: the 3rd-degree parabola of the same length, the
 *        standard curve, the collocation optimum and the shooting optimum, all
 *        re-simulated by CVODES at verify_rtol (docs/shooting.md section 6), as used by
 *        `railopt compare`.
 *
 * Besides the figures of every curve, the comparison gives the seed's ratios
 * (optimum / parabola, optimum / standard) and decides whether the two optima agree to
 * the collocation's discretisation error:
 *
 * - objective: |J_c - J_s| <= 2 e_h + 2 e_sim, where J_c, J_s are the CVODES objectives
 *   of the collocation and shooting optima, e_h = |J_colloc(z_c) - J_c| is the
 *   collocation's own error at its optimum and e_sim = RO_COMPARE_SIM_FACTOR x
 *   verify_rtol x J_s the simulation's;
 * - coefficients (with the mesh check): max_i |A_c,i - A_s,i| <= 2 max_i |A_i(h) -
 *   A_i(h/2)|, the difference to a collocation solve on the mesh halved.
 *
 * The comparison as JSON: ro_compare_json (report.h).
 */
#ifndef RAILOPT_COMPARE_H
#define RAILOPT_COMPARE_H

#include "railopt/common.h"
#include "railopt/geometry.h"
#include "railopt/problem.h"
#include "railopt/shoot.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The curves of a comparison, in this order. */
enum ro_compare_curve_id {
  RO_CMP_PARABOLA = 0,   /**< "parabola": A_3 = 1/6 */
  RO_CMP_STANDARD,       /**< "standard": standard curve of the problem's degree */
  RO_CMP_COLLOCATION,    /**< "collocation": ro_design_solve */
  RO_CMP_SHOOTING,       /**< "shooting": ro_shoot_solve */
  RO_CMP_N
};

/** Simulation error allowed for by the agreement test, per verify_rtol (relative):
 *  QF1 changes by 1.4e-8 relative between rtol 1e-10 and 1e-11 (docs/simulation.md 5). */
#define RO_COMPARE_SIM_FACTOR 1e3

/** One curve, re-simulated at verify_rtol. */
typedef struct ro_compare_curve {
  char name[16];            /**< "parabola", "standard", "collocation", "shooting" */
  int sim_ok;               /**< 1 if the re-simulation completed */
  int converged;            /**< optima: the optimizer converged; fixed curves: 1 */
  char status[48];          /**< optimizer status ("" for fixed curves) */
  double objective;         /**< the problem's objective by CVODES (QF1 for the seed's) */
  double qf1;               /**< QF1 = (1/Lc) int |a_b| ds, m/s^2 */
  double max_abs_ab;        /**< max |a_b|, m/s^2 */
  double max_abs_jerk;      /**< max |d a_b/dt|, m/s^3 */
  double max_abs_u;         /**< max |u_j|, m */
  double min_wheel_load;    /**< min N, N */
  double objective_method;  /**< optima: the objective as the method saw it (collocation
                                 quadrature, shooting at its rtol); NaN otherwise */
  ro_int ncoef;             /**< coefficients A_3..A_n */
  double A[RO_MAX_COEF];    /**< the coefficients */
  int iterations;           /**< optimizer iterations (0 for fixed curves) */
  long simulations;         /**< CVODES simulations used */
  double wall_s;            /**< wall time of the method (simulation for fixed curves), s */
} ro_compare_curve;

/** Options; ro_compare_options_default(). */
typedef struct ro_compare_options {
  ro_shoot_options shoot;   /**< the shooting solve's options */
  int mesh_check;           /**< 1 (default): collocation also on the mesh halved, for the
                                 coefficient rule; 0: objective rule only */
} ro_compare_options;

/** Defaults: gradient shooting, mesh check on. */
ro_compare_options ro_compare_options_default(void);

/** Everything a comparison produced. */
typedef struct ro_compare_result {
  ro_compare_curve curve[RO_CMP_N]; /**< enum ro_compare_curve_id order */
  double ratio_opt_parabola;   /**< J(collocation optimum) / J(parabola), CVODES */
  double ratio_opt_standard;   /**< J(collocation optimum) / J(standard) */
  double ratio_shoot_parabola; /**< J(shooting optimum) / J(parabola) */
  double ratio_shoot_standard; /**< J(shooting optimum) / J(standard) */
  double obj_diff;             /**< J_c - J_s (CVODES at verify_rtol) */
  double obj_rel_diff;         /**< (J_c - J_s) / J_s */
  double coef_diff[RO_MAX_COEF]; /**< A_c - A_s */
  double coef_diff_max;        /**< max |A_c - A_s| */
  double disc_error;           /**< e_h = |J_colloc(z_c) - J_c| */
  double sim_error;            /**< e_sim */
  double obj_tol;              /**< 2 e_h + 2 e_sim */
  int obj_agree;               /**< |J_c - J_s| <= obj_tol */
  int mesh_checked;            /**< 1 if the mesh check ran */
  double h_fine;               /**< its h_max, m */
  int fine_converged;          /**< it converged */
  double A_fine[RO_MAX_COEF];  /**< its coefficients */
  double obj_fine;             /**< its CVODES objective */
  double coef_tol;             /**< 2 max |A(h) - A(h/2)| */
  int coef_agree;              /**< max |A_c - A_s| <= coef_tol (-1: not checked) */
  int agree;                   /**< both converged, objective and (if checked)
                                    coefficients agree */
  char verdict[512];           /**< one sentence: agree, or why not */
} ro_compare_result;

/** Run the comparison on problem p (a polynomial curve of odd degree, an objective
 *  shooting supports, one vehicle: RO_ERR_UNSUPPORTED with [scenario NAME] sections).  Returns RO_OK when every curve could be computed (the verdict
 *  tells whether the optima agree); RO_ERR_* with a message otherwise. */
ro_status ro_compare_run(const ro_problem *p, const ro_compare_options *opt,
                         ro_compare_result *res, ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
