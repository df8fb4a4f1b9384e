/**
 * @file model.h
 * @brief The vehicle-model interface: a table of callbacks plus the model's own data.
 *
 * Second stage of the pipeline.  A model sees the route only through geometry samples
 * (enum ro_gsample in geometry.h) at each of its npos route positions s + offsets[j];
 * sample q of position j is g[j * RO_GS_N + q].  It returns dX/ds (the model is
 * integrated in the route coordinate s at constant speed v), its outputs (a_b, wheel
 * loads, ...) and the Jacobians of both with respect to the states and to the samples.
 * The chain to the curve coefficients goes through the geometry module, so a new curve
 * family needs no model change and a new model needs no geometry change.
 *
 * Jacobians are written as dense column-major blocks (fx[r + nx*c] = df_r/dx_c, and
 * likewise fg, yx, yg); each model declares once, as CSC patterns without values,
 * which entries may be nonzero.  Entries outside the pattern must be written as zero.
 *
 * Invariance: a model formulated in track-following frames depends on the headings and
 * offsets Psi, Y only through the relative placement of its positions, i.e. it is
 * unchanged when every position's samples are replaced by Psi - Psi(s) and
 * Y - Y(s) - offset * Psi(s).  The simulation (sim.h) passes samples in this relative
 * form (small numbers, no cancellation); absolute samples are equally valid input.
 *
 * Callbacks return 0 on success, > 0 for a recoverable failure (a non-finite value:
 * the caller may retry with a smaller step), < 0 for an unrecoverable one.  They never
 * allocate: all scratch space lives in the model's data, created by its constructor.
 */
#ifndef RAILOPT_MODEL_H
#define RAILOPT_MODEL_H

#include "railopt/common.h"
#include "railopt/csc.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest number of route positions a model may sample. */
#define RO_MODEL_MAX_POS 16

/** Evaluation callback.  s: route coordinate of the car-body centre (m); x[nx]: states;
 *  g[npos * RO_GS_N]: geometry samples.  Any of the outputs may be NULL:
 *  f[nx] = dX/ds; y[ny] = outputs; fx[nx*nx], fg[nx*ng], yx[ny*nx], yg[ny*ng] the dense
 *  column-major Jacobians (ng = npos * RO_GS_N). */
typedef int (*ro_model_eval_fn)(void *data, double s, const double *x, const double *g,
                                double *f, double *y, double *fx, double *fg, double *yx,
                                double *yg);

/** Second-order callback: the Hessian of the weighted sum wf^T f + wy^T y (wf[nx], wy[ny];
 *  either may be NULL, meaning zero weights) with respect to v = (x, g), nv = nx + ng,
 *  states first, exact up to rounding.  H receives the values of the lower triangle
 *  (row >= column) in the order of the model's pat_hess (pat_hess->p[nv] entries);
 *  entries of the pattern that vanish at this point are written as zero.  Returns 0,
 *  > 0 recoverable (non-finite), < 0 fatal, as the evaluation callback. */
typedef int (*ro_model_hess_fn)(void *data, double s, const double *x, const double *g,
                                const double *wf, const double *wy, double *H);

/** Optional derivative along the trajectory (the simulation's extremum search and
 *  jerk; docs/simulation.md section 3).  s, x[nx], g[ng] as for the evaluation callback;
 *  dg[ng]: the samples' s-derivatives; xd[nx]: the states' s-derivative, or NULL: the
 *  callback computes f = dX/ds at (s, x, g) first and uses it.  Writes f[nx] (when xd is
 *  NULL: the f it used; else f is ignored; may be NULL), y[ny] (may be NULL) and
 *  yd[ny] = (dy/dx) xd + (dy/dg) dg, exact up to rounding: with xd = f, dy/ds of every
 *  output.  y and f are those of the evaluation callback to the last bit.  Returns 0,
 *  > 0 recoverable (non-finite), < 0 fatal, as the evaluation callback. */
typedef int (*ro_model_dyds_fn)(void *data, double s, const double *x, const double *g,
                                const double *dg, const double *xd, double *f, double *y,
                                double *yd);

/** What an output is, for the verification and the reports of any model. */
typedef enum ro_output_kind {
  RO_OUT_OTHER = 0,   /**< no special role */
  RO_OUT_WHEEL_LOAD,  /**< a wheel's normal load Q, N: the simulation stops at Q <= 0
                           (wheel lift); the minimum is reported */
  RO_OUT_YQ,          /**< a wheel's Y/Q ratio: the maximum is reported */
  RO_OUT_SHIFT,       /**< a wheelset's lateral displacement in the track plane, m: the
                           maximum magnitude is reported */
  RO_OUT_FLANGE,      /**< a wheelset's flange proximity |u| - delta_f, m */
  RO_OUT_KIND_COUNT
} ro_output_kind;

/** A vehicle model.
 *
 *  Rest state: every model measures its states from the vehicle at rest on straight,
 *  level, uncanted track, so x = 0 with zero geometry samples is an equilibrium:
 *  f(s, 0, 0) = 0 exactly (each model's tests check it).  Simulations and the design
 *  OCP start from x(0) = 0 on the straight before the transition. */
typedef struct ro_model {
  const char *name;                 /**< model name, e.g. "wagon2" */
  ro_int nx;                        /**< number of states */
  ro_int ny;                        /**< number of outputs */
  ro_int npos;                      /**< number of sampled route positions */
  ro_int ng;                        /**< npos * RO_GS_N */
  double offsets[RO_MODEL_MAX_POS]; /**< [npos] offset of each position from s, m */
  double speed;                     /**< constant speed v, m/s */
  const char *const *state_names;   /**< [nx] names, e.g. "y_b", "dy_b" */
  const char *const *output_names;  /**< [ny] names, e.g. "a_b" */
  const char *const *output_units;  /**< [ny] SI units, e.g. "m/s^2" */
  const double *state_scale;        /**< [nx] typical magnitude of each state (tolerances, scaling) */
  const ro_csc *pat_fx;             /**< nx x nx pattern of df/dx */
  const ro_csc *pat_fg;             /**< nx x ng pattern of df/dg */
  const ro_csc *pat_yx;             /**< ny x nx pattern of dy/dx */
  const ro_csc *pat_yg;             /**< ny x ng pattern of dy/dg */
  const unsigned char *output_kind; /**< [ny] ro_output_kind of each output */
  const ro_csc *pat_hess;           /**< nv x nv lower-triangle pattern (nv = nx + ng, states
                                         first) of the Hessian of every weighted sum of f and
                                         y; NULL when hess is NULL */
  ro_model_hess_fn hess;            /**< second-order callback (NULL: none; callers then
                                         difference the Jacobians) */
  ro_model_eval_fn eval;            /**< the evaluation callback */
  ro_model_dyds_fn dyds;            /**< derivative of the outputs along the trajectory in
                                         one tangent pass (NULL: none; callers then form
                                         (dy/dx) f + (dy/dg) dg from eval's Jacobians) */
  void (*destroy)(void *data);      /**< frees data (NULL allowed) */
  void *data;                       /**< model-owned data */
} ro_model;

/** Free a model and its data (NULL allowed). */
void ro_model_free(ro_model *m);

/** Index of a state by name, -1 if none. */
ro_int ro_model_state_index(const ro_model *m, const char *name);

/** Index of an output by name, -1 if none. */
ro_int ro_model_output_index(const ro_model *m, const char *name);

/** Equilibrium of model m under constant geometry samples g[ng] at s: solves
 *  dX/ds = 0 by Newton's method with the model's Jacobian, linear systems by KLU on
 *  pat_fx (plus the diagonal), backtracking on the scaled residual.  x[nx] holds the
 *  start on entry and the equilibrium on success (steps below tol in units of
 *  state_scale).  RO_ERR_NUMERIC with a message if it does not converge in maxit
 *  iterations.  Allocates its work space (not for use inside integrator callbacks). */
ro_status ro_model_equilibrium(const ro_model *m, double s, const double *g, double *x,
                               double tol, int maxit, ro_error *err);

/** Workspace of ro_model_hess_diff (opaque): the model, the steps, scratch. */
typedef struct ro_model_hdiff ro_model_hdiff;

/** Dense lower-triangle pattern of an nv x nv symmetric matrix: column j holds rows
 *  j..nv-1, nv (nv + 1) / 2 entries.  NULL on failure; owned by the caller. */
ro_csc *ro_model_hess_dense_pattern(ro_int nv);

/** Create the workspace of ro_model_hess_diff for model m (borrowed: must outlive it).
 *  Allocates everything the differences need (its pattern and scratch), so that
 *  ro_model_hess_diff allocates nothing.  *out owned by the caller. */
ro_status ro_model_hdiff_create(const ro_model *m, ro_model_hdiff **out, ro_error *err);

/** Free (NULL allowed). */
void ro_model_hdiff_free(ro_model_hdiff *w);

/** The pattern of ro_model_hess_diff's values: ro_model_hess_dense_pattern(nx + ng)
 *  (borrowed from the workspace). */
const ro_csc *ro_model_hdiff_pattern(const ro_model_hdiff *w);

/** The second-order callback for a model without one (and for checking one): the
 *  Hessian of wf^T f + wy^T y in v = (x, g) by central differences of the model's
 *  analytic Jacobians (f_x, f_g, y_x, y_g), column k from v_k +- h_k with
 *  h_k = cbrt(eps) max(|v_k|, scale_k) (scale: state_scale for states, typical route
 *  magnitudes for samples, docs/collocation.md section 7.3), then symmetrised.  Same
 *  signature and contract as ro_model_hess_fn with data = a workspace of
 *  ro_model_hdiff_create; H in the order of ro_model_hdiff_pattern.  Costs 2 nv
 *  evaluations of the model with Jacobians; error ~1e-10 relative. */
int ro_model_hess_diff(void *work, double s, const double *x, const double *g,
                       const double *wf, const double *wy, double *H);

/** Linear stability at the model's speed on straight track (docs/vehicle-model.md 10). */
typedef struct ro_stability {
  double v;           /**< speed, m/s */
  double max_re;      /**< largest real part of the eigenvalues of v df/dx at rest, 1/s
                           (> 0: unstable) */
  double freq_hz;     /**< frequency of the least damped oscillatory mode, Hz (NaN: none) */
  double damping;     /**< its damping ratio -Re/|lambda| */
  double wavelength;  /**< its wavelength along the track v / freq, m */
} ro_stability;

/** Eigenvalues of the time-domain Jacobian v df/dx at x = 0 on straight track (GSL's
 *  nonsymmetric eigensolver), summarised in *out. */
ro_status ro_model_stability(const ro_model *m, ro_stability *out, ro_error *err);

/** Linear critical speed of a model made by ro_model_create(name, param_file, v) on
 *  straight track: as ro_vehicle_critical_speed (vehicle.h), for any model. */
ro_status ro_model_critical_speed(const char *name, const char *param_file, double vlo,
                                  double vhi, int nscan, double *vcrit, ro_error *err);

/** The stacked model of n scenarios (docs/model.md, "Scenarios"): the states and outputs
 *  of models[0..n-1] one after the other, named "NAME.state" and "NAME.output" with NAME
 *  = names[i]; the models' sample positions merged (equal offsets shared, at most
 *  RO_MODEL_MAX_POS in all), so all scenarios see the same route.  Jacobians and the
 *  Hessian are block-diagonal in the states and outputs and summed where the scenarios
 *  share samples; hess and dyds exist when every model has them.  Each model keeps its
 *  own speed; the stack's speed is models[0]'s.  Takes ownership of the models (freed
 *  with the stack, also on failure; the array entries are set to NULL).  *out owned by
 *  the caller (ro_model_free). */
ro_status ro_model_stack(ro_model **models, ro_int n, const char *const *names,
                         ro_model **out, ro_error *err);

/** Settings of the comfort wrapper (ro_model_comfort; docs/comfort.md section 9). */
typedef struct ro_comfort_settings {
  double fc_acc;   /**< cut-off of the low-pass of a_p, Hz (0.3, as ro_pct_settings) */
  double fc_roll;  /**< cut-off of the low-pass of roll_rate_b, Hz (1.0) */
  double tau;      /**< time constant of the differentiator of a_b (jerk_b), s (0.05) */
  int p;           /**< even exponent of the p-norm quadratures pnorm_a, pnorm_j, pnorm_r
                        (0: none; 2..32) */
  double ref[3];   /**< references of the quadratures: a_pf m/s^2, jerk_pf m/s^3, roll_f
                        deg/s (0.1, 0.1, 1.0): pnorm_a' = (a_pf / ref[0])^p, ... */
} ro_comfort_settings;

/** Defaults: 0.3 Hz, 1 Hz, tau 0.05 s, no quadratures, references 0.1, 0.1, 1. */
ro_comfort_settings ro_comfort_settings_default(void);

/** The comfort wrapper of model `inner` (docs/comfort.md section 9): inner's states and
 *  outputs, then the states a_pf, jerk_pf (2nd-order Butterworth low-pass of a_p at
 *  fc_acc in time, position and velocity), roll_f, roll_f_dot (the same of roll_rate_b
 *  at fc_roll), a_b_lag (q' = (a_b - q) / tau) and, with p > 0, pnorm_a, pnorm_j,
 *  pnorm_r (int (a_pf/ref)^p ds, ...); then the outputs a_pf (m/s^2), jerk_pf
 *  (d a_pf/dt, m/s^3), roll_f (rad/s) and jerk_b = (a_b - a_b_lag) / tau (m/s^3, the
 *  lateral jerk d a_b/dt low-passed at 1 / (2 pi tau)).  Time derivatives are v d/ds at
 *  inner's speed v; every added state is 0 at rest.  Jacobians and (when inner has one)
 *  the exact Hessian come from inner's; dyds when inner has it.  inner needs outputs
 *  a_p, roll_rate_b and a_b.  set NULL: the defaults.  Takes ownership of inner (freed
 *  with the wrapper, also on failure).  *out owned by the caller (ro_model_free). */
ro_status ro_model_comfort(ro_model *inner, const ro_comfort_settings *set, ro_model **out,
                           ro_error *err);

/** Create a model by name ("wagon2") from its parameter file (NULL: the model's
 *  defaults) at speed v (m/s).  *out owned by the caller (ro_model_free). */
ro_status ro_model_create(const char *name, const char *param_file, double v,
                          ro_model **out, ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
