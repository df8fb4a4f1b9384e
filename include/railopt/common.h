/**
 * @file common.h
 * @brief Types, status codes and error reporting shared by every railopt module.
 *
 * Two status enums are generated from X-macro lists (STYLE.md): ro_status is the
 * outcome of an API call, ro_solve_status the outcome of an optimisation.  The library
 * never calls exit() or abort(); every failure is returned as a status, and a
 * human-readable message goes into an ro_error supplied by the caller.
 */
#ifndef RAILOPT_COMMON_H
#define RAILOPT_COMMON_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Index type, equal to Ipopt's Index (int) so triplet buffers pass without copying. */
typedef int ro_int;

/** pi to double precision (C11 has no M_PI). */
#define RO_PI 3.14159265358979323846
/** Gravitational acceleration along +z (down), m/s^2 (MODEL.md section 1). */
#define RO_G 9.81

/** Outcome of an API call: X(name, value, message). */
#define RO_STATUS_LIST(X)                                              \
  X(RO_OK, 0, "ok")                                                    \
  X(RO_ERR_INPUT, 1, "bad input")                                      \
  X(RO_ERR_NOMEM, 2, "out of memory")                                  \
  X(RO_ERR_IO, 3, "input/output error")                                \
  X(RO_ERR_NUMERIC, 4, "numerical failure")                            \
  X(RO_ERR_SOLVER, 5, "solver failure")                                \
  X(RO_ERR_UNSUPPORTED, 6, "unsupported request")                      \
  X(RO_ERR_INTERNAL, 7, "internal error")

#define RO_STATUS_ENUM_(name, value, msg) name = value,
/** Outcome of an API call. */
typedef enum ro_status { RO_STATUS_LIST(RO_STATUS_ENUM_) } ro_status;
#undef RO_STATUS_ENUM_

/** Outcome of a solve (collocation or shooting), mapped from Ipopt's status:
 *  X(name, "json string", "message").  Only RO_SOLVE_CONVERGED means success. */
#define RO_SOLVE_STATUS_LIST(X)                                                   \
  X(RO_SOLVE_CONVERGED, "converged", "optimal solution found to the tolerance")   \
  X(RO_SOLVE_ACCEPTABLE, "acceptable", "only an acceptable level was reached")    \
  X(RO_SOLVE_MAX_ITER, "max_iter", "iteration limit reached")                     \
  X(RO_SOLVE_TIME_LIMIT, "time_limit", "time limit reached")                      \
  X(RO_SOLVE_INTERRUPTED, "interrupted", "interrupted by the user")              \
  X(RO_SOLVE_INFEASIBLE, "infeasible", "problem appears infeasible")              \
  X(RO_SOLVE_SMALL_STEP, "small_step", "search direction became too small")       \
  X(RO_SOLVE_RESTORATION_FAILED, "restoration_failed", "restoration phase failed")\
  X(RO_SOLVE_DIVERGING, "diverging", "iterates diverging")                       \
  X(RO_SOLVE_EVAL_ERROR, "eval_error", "error in a function evaluation")          \
  X(RO_SOLVE_SIM_FAILED, "simulation_failed", "a simulation failed")              \
  X(RO_SOLVE_UNVERIFIED, "unverified", "the independent check gave no finite objective") \
  X(RO_SOLVE_NOT_RUN, "not_run", "solver did not run")                            \
  X(RO_SOLVE_ERROR, "error", "solver error")

#define RO_SOLVE_ENUM_(name, str, msg) name,
/** Outcome of a solve. */
typedef enum ro_solve_status { RO_SOLVE_STATUS_LIST(RO_SOLVE_ENUM_) RO_SOLVE_NSTATUS } ro_solve_status;
#undef RO_SOLVE_ENUM_

/** Message for an API status; never NULL. */
const char *ro_status_str(ro_status s);
/** Short machine-readable name of a solve status ("converged", ...); never NULL. */
const char *ro_solve_status_name(ro_solve_status s);
/** Human-readable description of a solve status; never NULL. */
const char *ro_solve_status_str(ro_solve_status s);

/** Size of the message buffer in ro_error. */
#define RO_ERROR_LEN 1024

/** Error report filled by functions that validate input.  The message has the form
 *  `file:line: key: what is wrong (allowed ...)` for input errors. */
typedef struct ro_error {
  ro_status status;          /**< status of the failure (RO_OK when none) */
  char msg[RO_ERROR_LEN];    /**< message, NUL-terminated, empty when none */
} ro_error;

/** Clear an error report (NULL allowed). */
void ro_error_clear(ro_error *err);

/** Record a failure in err (NULL allowed: then only the status is returned).
 *  printf-style formatting; returns status so callers can `return ro_error_set(...)`. */
ro_status ro_error_set(ro_error *err, ro_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#ifdef __cplusplus
}
#endif
#endif
