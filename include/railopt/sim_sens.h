/**
 * @file sim_sens.h
 * @brief Simulation with forward sensitivities: an objective of the run and its exact
 *        gradient with respect to parameters of the transition coefficients
 *        (docs/shooting.md, sections 2-3).
 *
 * Verification stage (the engine of `railopt shoot`).  The coefficients are
 * A = A_0 + T p for a fixed matrix T (the null space N of the boundary conditions,
 * bc.h); the objective is J = (1/Lc) int |y| ds (QF1 when y = a_b) or
 * J = (1/Lc) int y^2 ds for one model output y.  CVODES integrates the model as
 * ro_sim_run() does (same breakpoints, sides, relative samples, tolerances), plus the
 * state sensitivities S = dx/dp (CVodeSensInit1: S' = f_x S + f_g (dg/dA) T) and the
 * quadrature sensitivities (CVodeQuadSensInit).  For |y| the integral is split at the
 * zeros of y located by root finding; dJ/dp = (1/Lc) sum over sign-constant pieces of
 * sign(piece) d(piece)/dp (the moving zeros add nothing: y = 0 there).
 *
 * The workspace is created once (all allocation happens there) and then run any number
 * of times with new coefficients, with or without the gradient; a run allocates
 * nothing, so it may be called from inside an optimizer's callbacks.
 */
#ifndef RAILOPT_SIM_SENS_H
#define RAILOPT_SIM_SENS_H

#include "railopt/common.h"
#include "railopt/geometry.h"
#include "railopt/model.h"
#include "railopt/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/** How CVODES corrects the sensitivities (CV_SIMULTANEOUS or CV_STAGGERED). */
typedef enum ro_sens_method {
  RO_SENS_STAGGERED = 0,  /**< after the states converged, one corrector per step (default) */
  RO_SENS_SIMULTANEOUS    /**< states and sensitivities in one Newton system */
} ro_sens_method;

/** What a sensitivity run computes; ro_sim_sens_spec_default() gives the defaults. */
typedef struct ro_sim_sens_spec {
  ro_int out;             /**< model output y of the objective (default: the model's a_b) */
  int square;             /**< 0: J = (1/Lc) int |y| ds (default); 1: (1/Lc) int y^2 ds */
  ro_int np;              /**< number of parameters p, 1..RO_MAX_COEF */
  const double *T;        /**< [ncoef * np] column-major dA/dp, copied at creation
                               (e.g. ro_bc.N) */
  int errcon;             /**< 1: state and quadrature sensitivities take part in CVODES's
                               local error test (default 1; docs/shooting.md section 3) */
  ro_sens_method method;  /**< sensitivity corrector (default staggered) */
} ro_sim_sens_spec;

/** Defaults for model m (output a_b, |y|, errcon 1, staggered); np and T must be set. */
ro_sim_sens_spec ro_sim_sens_spec_default(const ro_model *m);

/** Outcome of one run. */
typedef struct ro_sim_sens_result {
  int ok;                  /**< 1 if the route was completed */
  char message[256];       /**< failure message (names s and the cause), "" if ok */
  double s_fail;           /**< where it stopped, m (Lc when ok) */
  double value;            /**< J, in the output's unit (m/s^2 for QF1) */
  int has_grad;            /**< 1 if grad was computed */
  double grad[RO_MAX_COEF];/**< [np] dJ/dp */
  ro_int n_zero;           /**< zeros of y located (|y| only) */
  long steps;              /**< CVODES steps */
  long nrhs;               /**< right-hand-side evaluations */
  long nrhs_sens;          /**< sensitivity right-hand-side evaluations (one per parameter
                                and call) */
  long njac;               /**< Jacobian evaluations */
  long nsegments;          /**< integration segments */
  double wall_s;           /**< wall-clock time, s */
} ro_sim_sens_result;

/** Opaque workspace. */
typedef struct ro_sim_sens ro_sim_sens;

/** Create the workspace for model m on route r (polynomial family; its coefficients
 *  are replaced at every run) with the simulation settings set (rtol, atol, max_order,
 *  max_steps, s_end; the linear solver is always dense and ds_out is ignored: no
 *  trajectory).  m must outlive the workspace; r, set and spec are copied.
 *  RO_ERR_INPUT with a message for a bad route, settings or spec; *out owned by the
 *  caller (ro_sim_sens_free). */
ro_status ro_sim_sens_create(const ro_model *m, const ro_route *r, const ro_sim_settings *set,
                             const ro_sim_sens_spec *spec, ro_sim_sens **out, ro_error *err);

/** Free (NULL allowed). */
void ro_sim_sens_free(ro_sim_sens *S);

/** Run with coefficients A[ncoef]; want_grad 0 skips the sensitivities (J only; the
 *  integration is ro_sim_run's except for its extremum root functions, so J agrees
 *  with ro_sim_run's to the tolerance, not to the bit).  A failed integration returns RO_OK
 *  with res->ok = 0 and a message; RO_ERR_SOLVER only if CVODES cannot be
 *  re-initialised.  No allocation. */
ro_status ro_sim_sens_run(ro_sim_sens *S, const double *A, int want_grad,
                          ro_sim_sens_result *res, ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
