/**
 * @file solver.h
 * @brief Ipopt settings, solve information, and the solver handle.
 *
 * Fourth stage of the pipeline (NLP).  Settings and info are plain structs; Ipopt's own
 * enums never appear in the public API.
 */
#ifndef RAILOPT_SOLVER_H
#define RAILOPT_SOLVER_H

#include "railopt/common.h"
#include "railopt/nlp.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Default problem tolerance: Ipopt's tol, constr_viol_tol, dual_inf_tol and
 *  compl_inf_tol are all set from it. */
#define RO_SOLVER_TOL_DEFAULT 1e-9
/** Default iteration limit. */
#define RO_SOLVER_MAX_ITER_DEFAULT 500
/** Default wall-clock limit, s (0: none). */
#define RO_SOLVER_TIME_LIMIT_DEFAULT 0.0
/** Largest number of extra Ipopt options from a problem file. */
#define RO_SOLVER_MAX_OPTIONS 32

/** Hessian of the Lagrangian (docs/collocation.md section 7).  The values keep their
 *  numbers across versions; ro_hessian_name() gives the problem-file word. */
typedef enum ro_hessian {
  RO_HESSIAN_EXACT = 0,      /**< analytic second derivatives (the OCP's second-order
                                  callback, exact up to rounding); where the problem has
                                  none (a vehicle model without one) the transcription falls
                                  back to RO_HESSIAN_DIFFERENCES and the solve says so
                                  (ro_design_result.hessian_used, JSON "hessian_used") */
  RO_HESSIAN_LIMITED_MEMORY, /**< Ipopt's L-BFGS */
  RO_HESSIAN_FORWARD,        /**< forward differences of the hand-coded Jacobian (half the
                                  evaluations of central ones, error ~1e-8 relative) */
  RO_HESSIAN_DIFFERENCES,    /**< central differences of the hand-coded Jacobian, point by
                                  point (error ~1e-10 relative): the method before analytic
                                  second derivatives, kept for checks */
  RO_HESSIAN_COUNT
} ro_hessian;

/** Problem-file word of a Hessian choice ("exact", "limited-memory", "forward",
 *  "differences"); NULL for an invalid value. */
const char *ro_hessian_name(ro_hessian h);

/** One Ipopt option passed through verbatim. */
typedef struct ro_ipopt_option {
  char key[64];     /**< Ipopt option name */
  char value[128];  /**< value text; integer, number or string is decided from the text */
  int line;         /**< line in the problem file (0 if none) */
} ro_ipopt_option;

/** Solver settings; ro_solver_settings_default() gives the defaults. */
typedef struct ro_solver_settings {
  double tol;                 /**< problem tolerance (default 1e-9) */
  int max_iter;               /**< iteration limit */
  double time_limit;          /**< wall-clock limit of one Ipopt solve, s (0: none),
                                   checked as the stop flag is (ro_solver_request_stop) */
  ro_hessian hessian;         /**< Hessian choice (default exact) */
  int print_level;            /**< Ipopt print level (default 0: railopt prints its own log) */
  int progress;               /**< 1: one line per iteration on stderr */
  char option_file[256];      /**< Ipopt options file to read ("" : none, not even ./ipopt.opt) */
  ro_int nopt;                /**< number of extra options */
  ro_ipopt_option opt[RO_SOLVER_MAX_OPTIONS]; /**< extra Ipopt options, applied last */
  int warm_start;             /**< 1: start from the multipliers passed in as well as x
                                   (Ipopt's warm_start_init_point, section 14 of
                                   docs/collocation.md); 0: Ipopt's own initialisation */
  double warm_mu;             /**< barrier parameter a warm start begins with (mu_init) */
} ro_solver_settings;

/** Default barrier parameter of a warm start. */
#define RO_SOLVER_WARM_MU_DEFAULT 1e-9
/** Ipopt's warm_start_bound_push, _bound_frac, _slack_bound_push, _slack_bound_frac and
 *  _mult_bound_push in a warm start: how far a starting point on a bound is moved inside
 *  (docs/collocation.md section 14). */
#define RO_SOLVER_WARM_PUSH 1e-9

/** Defaults. */
ro_solver_settings ro_solver_settings_default(void);

/** Largest component of the scaled objective gradient at the starting point: an NLP's
 *  own objective scaling is reduced until it holds (Ipopt's nlp_scaling_max_gradient
 *  rule on top of user scaling; docs/collocation.md section 8.1). */
#define RO_SOLVER_MAX_GRADIENT 100.0

/** One Ipopt iteration, as reported to the intermediate callback (scaled problem). */
typedef struct ro_iter {
  int iter;          /**< iteration number */
  int restoration;   /**< 1 in the restoration phase */
  double obj;        /**< objective (unscaled) */
  double inf_pr;     /**< primal infeasibility */
  double inf_du;     /**< dual infeasibility */
  double mu;         /**< barrier parameter */
  double d_norm;     /**< step norm */
  double alpha_pr;   /**< primal step size */
  double alpha_du;   /**< dual step size */
  double wall_s;     /**< wall time since the start of the solve, s */
} ro_iter;

/** Progress callback: called once per iteration (NULL: none). */
typedef void (*ro_progress_fn)(void *ctx, const ro_iter *it);

/** Largest number of iterations kept in the history. */
#define RO_SOLVER_HISTORY 2000

/** What a solve did.  The KKT figures are recomputed by railopt from the final point
 *  and multipliers on the unscaled problem, not copied from Ipopt. */
typedef struct ro_solve_info {
  ro_solve_status status;     /**< railopt's status */
  int ipopt_status;           /**< Ipopt's ApplicationReturnStatus as a number */
  char ipopt_status_name[128]; /**< its name, e.g. "Solve_Succeeded", or what stopped it */
  int iterations;             /**< Ipopt iterations */
  double obj;                 /**< final objective */
  double inf_pr;              /**< final primal infeasibility (Ipopt, scaled) */
  double inf_du;              /**< final dual infeasibility (Ipopt, scaled) */
  double obj_scaling;         /**< objective scaling factor Ipopt ran with: the NLP's,
                                   reduced by the gradient rule (RO_SOLVER_MAX_GRADIENT);
                                   1 for an NLP without scaling (Ipopt then applies its
                                   own gradient-based scaling); NaN when not run */
  double kkt_primal;          /**< recomputed max constraint/bound violation (unscaled) */
  double kkt_dual;            /**< recomputed max |grad L| (unscaled) */
  double kkt_compl;           /**< recomputed max complementarity (unscaled) */
  double kkt_error;           /**< max of the three recomputed figures */
  long n_f, n_grad, n_g, n_jac, n_hess; /**< callback counts */
  double t_total;             /**< wall time of the solve, s */
  double t_callbacks;         /**< of which in our callbacks, s */
  double t_hess;              /**< of which in the Hessian callback, s */
  double t_solver;            /**< t_total - t_callbacks: Ipopt and its linear solver, s */
  int nhist;                  /**< iterations in the history */
  ro_iter *hist;              /**< [nhist] per-iteration history, owned (ro_solve_info_clear) */
} ro_solve_info;

/** Free the history (NULL allowed). */
void ro_solve_info_clear(ro_solve_info *info);

/** Divergence guard (docs/collocation.md section 9.1): a solve stops, status
 *  RO_SOLVE_DIVERGING with the last iterate kept, when Ipopt's (scaled) inf_du exceeds
 *  RO_GUARD_DU and grew in each of the last RO_GUARD_GROWTH iterations, or when one
 *  iteration took more than RO_GUARD_SLOW_S seconds and RO_GUARD_SLOW times the median
 *  of the RO_GUARD_WINDOW before it (at least RO_GUARD_MIN_ITER of them). */
#define RO_GUARD_DU 1e8
#define RO_GUARD_GROWTH 4
#define RO_GUARD_SLOW 50.0
#define RO_GUARD_SLOW_S 30.0
#define RO_GUARD_WINDOW 64
#define RO_GUARD_MIN_ITER 5

/** 1 if the guard's rules stop a solve whose history is h[n] (the last entry the
 *  iteration just done); then why[len] says which rule, with its figures. */
int ro_solver_diverging(const ro_iter *h, int n, char *why, size_t len);

/** Solve an NLP with Ipopt.  x: in, the starting point; out, the last iterate (also when
 *  the solve fails).  mult_g[m], mult_xl[n], mult_xu[n]: final multipliers (may be NULL).
 *  Returns RO_OK whenever Ipopt ran (the outcome is info->status); RO_ERR_* if it could
 *  not be set up (bad option: message names it). */
ro_status ro_solver_solve(const ro_nlp *nlp, const ro_solver_settings *set, double *x,
                          double *mult_g, double *mult_xl, double *mult_xu,
                          ro_progress_fn progress, void *progress_ctx, ro_solve_info *info,
                          ro_error *err);

/** Ask a running solve to stop (async-signal-safe: for SIGINT handlers).  The flag, and
 *  the time limit, are checked in the intermediate callback (after each iteration) and at
 *  the start of every evaluation callback (f, g, their derivatives, the Hessian), which
 *  then fail so that Ipopt returns at once; the solve ends with RO_SOLVE_INTERRUPTED
 *  (RO_SOLVE_TIME_LIMIT), never an evaluation error (docs/collocation.md section 9.2).
 *  Time spent inside the linear solver (MUMPS), where no callback runs, still delays the
 *  stop: ro_solver_snapshot_get lets another thread act without waiting for it. */
void ro_solver_request_stop(void);

/** The latest iterate of the running (or last) solve of the process: what
 *  ro_solver_snapshot_get copies out (docs/collocation.md section 9.2). */
typedef struct ro_solver_snapshot {
  long solves;       /**< ro_solver_solve calls started so far (0: no iterate yet) */
  int running;       /**< 1 between the start of a solve and its return */
  ro_int n;          /**< variables of the NLP the iterate belongs to */
  int iter;          /**< the iterate follows this iteration of its solve (0: its
                          starting point) */
  int iterations;    /**< Ipopt iterations done by all solves of the process so far (the
                          running one's: the last reported or the last iterate's number,
                          whichever is larger) */
  double elapsed;    /**< wall time since the start of the running (or last) solve, s */
  double time_limit; /**< that solve's time limit, s (0: none) */
} ro_solver_snapshot;

/** Copy the snapshot into *s and the first min(nx, s->n) variables of its iterate into x
 *  (may be NULL), under a mutex: safe from any thread while another solves.  The iterate
 *  is the starting point, then the x of the last gradient evaluation, which Ipopt makes
 *  at each point it accepts (so in the restoration phase it stays at the point before
 *  it).  One snapshot per process: with solves running in several threads at once it is
 *  that of whichever recorded last. */
void ro_solver_snapshot_get(ro_solver_snapshot *s, double *x, ro_int nx);

/** Recompute the KKT residuals of a point (unscaled): primal = max violation of
 *  constraints and bounds, dual = max |grad f + J^T mult_g - mult_xl + mult_xu|,
 *  compl = max of |mult * slack| over bounds and inequalities. */
ro_status ro_nlp_kkt(const ro_nlp *nlp, const double *x, const double *mult_g,
                     const double *mult_xl, const double *mult_xu, double *primal,
                     double *dual, double *compl_, ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
