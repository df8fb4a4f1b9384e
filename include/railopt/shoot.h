/**
 * @file shoot.h
 * @brief The seed's approach on the same model and objective: shooting
 *        (docs/shooting.md), as used by `railopt shoot`.
 *
 * The unknowns are the free parameters z of the boundary-condition parametrization
 * A = A_p + N z (bc.h) only, so the boundary conditions hold exactly at every iterate;
 * every evaluation is a CVODES simulation of the whole route.  Two optimizers:
 *
 * - gradient: Ipopt (ro_solver_solve, limited-memory BFGS Hessian, no constraints) with
 *   the exact gradient of the simulated objective by CVODES forward sensitivities
 *   (sim_sens.h); one simulation per z serves both the objective and the gradient;
 * - nelder-mead: GSL's gsl_multimin_fminimizer_nmsimplex2, derivative-free (the
 *   seed-era baseline), restarted with a fresh simplex whenever the simplex collapses,
 *   converged when a restart gains less than RO_SHOOT_STALL_FACTOR x rtol.
 *
 * The result is an ro_design_result (pipeline.h) with method "shooting-gradient" or
 * "shooting-nelder-mead", so ro_design_json() and ro_design_write() report it with the
 * same keys as a collocation solve; the collocation-only fields (mesh, defects, path
 * bounds) are empty or NaN (null in JSON).  The optimum is re-simulated at the problem's
 * verify_rtol exactly as a collocation optimum is.
 */
#ifndef RAILOPT_SHOOT_H
#define RAILOPT_SHOOT_H

#include "railopt/common.h"
#include "railopt/pipeline.h"
#include "railopt/problem.h"
#include "railopt/solver.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Optimizer of a shooting solve. */
typedef enum ro_shoot_method {
  RO_SHOOT_GRADIENT = 0,  /**< Ipopt, L-BFGS, gradients by forward sensitivities */
  RO_SHOOT_NELDER_MEAD,   /**< GSL nmsimplex2, no gradients */
  RO_SHOOT_NMETHOD
} ro_shoot_method;

/** Step budget of one optimizer simulation: this many times the steps of the starting
 *  curve's simulation (at most [simulation] max_steps); a trial curve that needs more is
 *  treated as a failed evaluation, which the optimizers reject (docs/shooting.md 4). */
#define RO_SHOOT_STEP_FACTOR 50

/** Stall test of the gradient method: it stops, converged to the simulation's accuracy,
 *  when the best objective decreased by less than RO_SHOOT_STALL_FACTOR x rtol
 *  (relative) over the last RO_SHOOT_STALL_ITER accepted iterations (Ipopt's tol on the
 *  gradient is out of reach once the decrease is below the simulation's error;
 *  docs/shooting.md section 4). */
#define RO_SHOOT_STALL_ITER 5
/** See RO_SHOOT_STALL_ITER. */
#define RO_SHOOT_STALL_FACTOR 10

/** Default first simplex of Nelder-Mead: w0 + step e_i in the optimizers' variables w,
 *  whose unit is the L2(0, 1) norm of a change of the normalised curvature f = R k
 *  (z = M w, docs/shooting.md section 4; f runs from 0 to 1). */
#define RO_SHOOT_NM_STEP_DEFAULT 0.05
/** Default end of one Nelder-Mead simplex run: the simplex's characteristic size
 *  (gsl_multimin_fminimizer_size, the RMS distance of the vertices from their centre)
 *  below this, in w.  The run is then restarted from its best vertex; the solve is
 *  converged when a restart gained less than RO_SHOOT_STALL_FACTOR x rtol (relative;
 *  docs/shooting.md section 5). */
#define RO_SHOOT_NM_SIZE_TOL_DEFAULT 1e-6
/** Default limit on the simulations of a Nelder-Mead solve. */
#define RO_SHOOT_NM_MAX_EVALS_DEFAULT 4000

/** Options of a shooting solve beyond the problem file; ro_shoot_options_default(). */
typedef struct ro_shoot_options {
  ro_shoot_method method; /**< optimizer (default gradient) */
  double rtol;            /**< rtol of the optimizer's simulations (0: the problem's
                               [simulation] rtol); the optimum is verified at verify_rtol */
  int sens_errcon;        /**< 1: the sensitivities take part in CVODES's error test
                               (gradient error 9-900 times smaller, each simulation
                               2-4 times the cost; default 0: docs/shooting.md
                               section 3) */
  double nm_step;         /**< Nelder-Mead first simplex step in w (default 0.05) */
  double nm_size_tol;     /**< Nelder-Mead stop on the simplex size in w (default 1e-6) */
  long max_evals;         /**< limit on the optimizer's simulations, checked after
                               every iteration (status max_iter when reached; 0:
                               Nelder-Mead 4000, gradient none beyond [solver] max_iter) */
} ro_shoot_options;

/** Defaults (see each field). */
ro_shoot_options ro_shoot_options_default(void);

/** Name of a method ("gradient", "nelder-mead"); NULL for an invalid value. */
const char *ro_shoot_method_name(ro_shoot_method m);

/** Method from its name; -1 if unknown. */
int ro_shoot_method_from_name(const char *name);

/** Solve the design problem p by shooting.  Supported: a polynomial curve with at least
 *  one free parameter, objective mean_abs or mean_square of a model output, no path
 *  bounds ([constraints]: RO_ERR_UNSUPPORTED, the collocation enforces them).  Returns
 *  RO_OK whenever the optimizer ran (converged or not, with the best iterate and the
 *  history of accepted iterates in res->info.hist: objective against wall time);
 *  RO_ERR_* for bad input with a message.  progress: one call per iteration (NULL:
 *  none).  Release res with ro_design_result_clear(). */
ro_status ro_shoot_solve(const ro_problem *p, const ro_shoot_options *opt,
                         ro_progress_fn progress, void *progress_ctx, ro_design_result *res,
                         ro_error *err);

/** Whether shooting can solve p: the polynomial family, objective mean_abs or
 *  mean_square, no path bounds.  RO_OK, or RO_ERR_INPUT / RO_ERR_UNSUPPORTED with a
 *  message naming the file, line and key. */
ro_status ro_shoot_check(const ro_problem *p, ro_error *err);

/** Polish a collocation optimum by shooting (docs/shooting.md section 9): ro_shoot_solve
 *  on p with the starting curve replaced by the coefficients of colloc (colloc->A), so
 *  that the result is the optimum of the CVODES objective itself, free of the mesh's
 *  discretisation error.  Same return values and ownership as ro_shoot_solve. */
ro_status ro_shoot_polish(const ro_problem *p, const ro_design_result *colloc,
                          const ro_shoot_options *opt, ro_progress_fn progress,
                          void *progress_ctx, ro_design_result *res, ro_error *err);

/** What a polish changed (docs/shooting.md section 9): the largest |A_i| difference of
 *  the coefficients of pol and colloc into *dA, the relative change of the CVODES
 *  objective pol->objective_sim / colloc->objective_sim - 1 into *rel. */
void ro_shoot_polish_change(const ro_design_result *colloc, const ro_design_result *pol,
                            double *dA, double *rel);

/** Ask a running shooting solve to stop at its next iteration (async-signal-safe: for
 *  SIGINT handlers; also stops Ipopt, ro_solver_request_stop).  The solve then ends
 *  with RO_SOLVE_INTERRUPTED and its best iterate. */
void ro_shoot_request_stop(void);

#ifdef __cplusplus
}
#endif
#endif
