/**
 * @file benchmarks.h
 * @brief Optimal control problems with known optima, to validate the transcription
 *        (docs/validation.md; the list and how to run them: problems/benchmarks/README.md,
 *        `railopt validate`).
 *
 * Each is an ro_ocp with a reference optimum from an analytic solution or the
 * literature, and a simple starting guess (not the solution).
 */
#ifndef RAILOPT_BENCHMARKS_H
#define RAILOPT_BENCHMARKS_H

#include "railopt/common.h"
#include "railopt/nlp.h"
#include "railopt/ocp.h"
#include "railopt/solver.h"
#include "railopt/transcription.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A validation problem and its reference answer. */
typedef struct ro_benchmark {
  const char *name;            /**< e.g. "bryson-denham" */
  const char *source;          /**< where the reference optimum comes from */
  double J_ref;                /**< optimal objective */
  int has_p_ref;               /**< 1 if p_ref is known */
  double p_ref;                /**< optimal parameter p[0] */
  ro_objective_kind kind;      /**< objective kind */
  ro_int obj_output;           /**< objective output */
  double h_default;            /**< a reasonable mesh width */
  /** Starting guess at s: x[nx], u[nu], p[np] (any may be NULL). */
  void (*guess)(double s, double *x, double *u, double *p);
} ro_benchmark;

/** Names of the validation problems, NULL-terminated. */
const char *const *ro_benchmark_names(void);

/** Create a validation problem by name.  *ocp owned by the caller (ro_ocp_free). */
ro_status ro_benchmark_create(const char *name, ro_ocp **ocp, ro_benchmark *info,
                              ro_error *err);

/** Outcome of solving a validation problem by collocation. */
typedef struct ro_benchmark_run {
  ro_solve_status status;  /**< solver outcome */
  int iterations;          /**< Ipopt iterations */
  double objective;        /**< objective recomputed from the outputs */
  double p0;               /**< first parameter (0 if none) */
  double error;            /**< p0 - p_ref when p_ref is known, else objective - J_ref */
  double defect;           /**< largest defect relative to the state scale */
  double kkt;              /**< recomputed KKT error */
  ro_int nvar;             /**< NLP variables */
  double wall_s;           /**< Ipopt's wall time, s */
  int deriv_checked;       /**< 1 if the derivative check ran */
  ro_deriv_check deriv;    /**< derivative check at the starting guess */
} ro_benchmark_run;

/** Solve validation problem `name` with scheme sch on a uniform mesh of width h from its
 *  starting guess (set: NULL for the defaults; check: 1 to check the derivatives at the
 *  guess first). */
ro_status ro_benchmark_solve(const char *name, ro_scheme sch, double h,
                             const ro_solver_settings *set, int check, ro_benchmark_run *out,
                             ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
