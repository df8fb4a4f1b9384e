/**
 * @file pareto.h
 * @brief Pareto fronts and parameter studies (`railopt pareto`, docs/cli.md;
 *        docs/collocation.md section 17): one design solve per point of a range, each
 *        warm-started from its neighbour's optimum.
 *
 * Two kinds of front: over a problem parameter (`section.key`, as the sensitivity names
 * of ro_problem_param_get: `vehicle.speed`, `route.radius`, `wagon2.KEY`, ...), and
 * between the objective and a second quantity by the epsilon constraint: the objective
 * minimised subject to max |q| <= eps on the whole route (the path bound -eps <= q <= eps
 * of [constraints], replacing the file's bound on q if it has one), eps swept over the
 * range.  The table and the figure are written by the report stage (report.h:
 * ro_pareto_write; plot.h: ro_plot_pareto).
 */
#ifndef RAILOPT_PARETO_H
#define RAILOPT_PARETO_H

#include "railopt/common.h"
#include "railopt/pipeline.h"
#include "railopt/problem.h"
#include "railopt/solver.h"
#include "railopt/transcription.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Most points of a front. */
#define RO_PARETO_MAX 64

/** Barrier parameter a warm point of a front starts from (Ipopt's mu_init and the
 *  central-path bound multipliers of the transfer), in place of the solver's warm_mu
 *  (1e-9, tuned for a re-solve of the same problem on another mesh): the neighbour's
 *  optimum is not near-central for the new problem (docs/collocation.md section 17.2). */
#define RO_PARETO_WARM_MU 1e-4

/** What a front sweeps. */
typedef enum ro_pareto_mode {
  RO_PARETO_PARAM = 0,  /**< a problem parameter (ro_problem_param_set) */
  RO_PARETO_EPSILON     /**< eps of the bound max |q| <= eps on a quantity q */
} ro_pareto_mode;

/** A front's range and how it is solved. */
typedef struct ro_pareto_spec {
  ro_pareto_mode mode;      /**< what is swept */
  char name[RO_NAME_LEN];   /**< the parameter (`vehicle.speed`) or the quantity (`dh`,
                                 a model output, a state) */
  double from, to, step;    /**< the values from, from + step, ... up to to (included
                                 within 1e-6 step) */
  int cold;                 /**< 1: every point from the problem's own starting curve
                                 (for comparison); 0: each from the previous converged
                                 point's optimum */
  int predictor;            /**< 1: a warm point's starting curve the secant through the
                                 last two converged points' curves; 0: its neighbour's
                                 (docs/collocation.md section 17.4) */
} ro_pareto_spec;

/** Parse `NAME=FROM:TO:STEP` (`--param`, `--epsilon` of `railopt pareto`) into s (mode
 *  and cold left as they are).  RO_ERR_INPUT with a message naming what is wrong and
 *  what is allowed: no `=`, an empty or too long name, a value that is not a finite
 *  number, step 0, a step leading away from TO, more than RO_PARETO_MAX points, and
 *  for RO_PARETO_EPSILON a bound <= 0. */
ro_status ro_pareto_spec_parse(const char *text, ro_pareto_spec *s, ro_error *err);

/** The number of points of s's range (0 if the range is not valid). */
int ro_pareto_npoints(const ro_pareto_spec *s);

/** One point of a front and its solve. */
typedef struct ro_pareto_point {
  double value;              /**< the parameter's value, or eps */
  ro_status error;           /**< RO_OK, or why the point could not be solved (message) */
  char message[RO_ERROR_LEN]; /**< "" or the error */
  ro_solve_outcome outcome;  /**< what its solve gave (status RO_SOLVE_NOT_RUN after an
                                  error) */
  int warm;                  /**< 1: warm-started from the previous converged point */
  int predicted;             /**< 1: its starting curve the secant predictor's (section 17.4) */
  double max_abs;            /**< epsilon: max |q| over the collocation solution's points
                                  (NaN: param mode, or q not among its outputs and states) */
  double l0;                 /**< transition length of the point, m */
  double wall_s;             /**< wall time of the point, s */
} ro_pareto_point;

/** A front. */
typedef struct ro_pareto {
  ro_pareto_spec spec;       /**< what was swept */
  ro_int ncoef;              /**< coefficients A_3.. */
  int npoints;               /**< points run (a stopped front has fewer than its range) */
  ro_pareto_point pt[RO_PARETO_MAX]; /**< each point, in range order */
  double t_total;            /**< wall time of all points, s */
} ro_pareto;

/** Progress of a front: called after point k (0-based) of f. */
typedef void (*ro_pareto_fn)(void *ctx, const ro_pareto *f, int k);

/** Solve p at every point of spec's range, in order (docs/collocation.md section 17):
 *  the parameter set (ro_problem_param_set), or the bound -eps <= q <= eps put in place
 *  of the problem's bound on q (appended if it has none); each solve warm-started from
 *  the last converged point's optimum (ro_design_options.warm, on the problem's own
 *  first mesh) unless spec->cold.  A point that fails is recorded and the front goes on;
 *  Ctrl-C (ro_solver_request_stop) stops it after the running point.  Returns RO_OK
 *  when the first point's solve ran (whatever the outcomes); RO_ERR_INPUT for a bad
 *  range, an unknown parameter, or the first point's input error (an unknown quantity:
 *  the message of ro_design_set_bounds); on_point after each point (NULL: none). */
ro_status ro_pareto_run(const ro_problem *p, const ro_pareto_spec *spec, ro_pareto_fn on_point,
                        void *ctx, ro_pareto *f, ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
