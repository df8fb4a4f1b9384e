/**
 * @file comfort.h
 * @brief EN 12299's comfort index on curve transitions, P_CT, from a simulated run.
 *
 * Verification stage of the pipeline (docs/comfort.md).  P_CT, the percentage of
 * passengers who feel the transition uncomfortable, is
 *   P_CT = max(0, A y''_m + B y'''_m - C) + D phidot_m^E       (docs/comfort.md section 1)
 * with y''_m the largest |lateral car-body acceleration| (m/s^2), y'''_m the largest
 * |lateral jerk| (m/s^3) and phidot_m the largest |roll velocity| (deg/s), each of the
 * processed signal (low-pass filters, a 1 s window; docs/comfort.md section 2) over the
 * evaluation interval: from the start of the transition to its end plus t_after.
 * The signals are the model's outputs "a_p" (lateral specific force in car-body axes)
 * and "roll_rate_b" (car-body roll rate, rad/s).
 */
#ifndef RAILOPT_COMFORT_H
#define RAILOPT_COMFORT_H

#include "railopt/common.h"
#include "railopt/geometry.h"
#include "railopt/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Constants of P_CT for one passenger posture (docs/comfort.md section 1). */
typedef struct ro_pct_consts {
  double A;  /**< weight of y''_m, % per m/s^2 */
  double B;  /**< weight of y'''_m, % per m/s^3 */
  double C;  /**< offset, % */
  double D;  /**< factor of the roll term, % per (deg/s)^E */
  double E;  /**< exponent of the roll term */
} ro_pct_consts;

/** Standing passengers: A 28.54, B 20.69, C 11.1, D 0.185, E 2.283. */
ro_pct_consts ro_pct_standing(void);

/** Seated passengers: A 8.97, B 9.68, C 5.9, D 0.120, E 1.626. */
ro_pct_consts ro_pct_seated(void);

/** P_CT = max(0, A acc + B jerk - C) + D roll^E, % (acc m/s^2, jerk m/s^3, roll deg/s,
 *  all >= 0; docs/comfort.md section 1). */
double ro_pct_value(const ro_pct_consts *c, double acc, double jerk, double roll);

/** How the signals are processed (docs/comfort.md section 2); ro_pct_settings_default(). */
typedef struct ro_pct_settings {
  double fc_acc;   /**< cut-off of the 2nd-order Butterworth low-pass of y'', Hz (0.3) */
  double fc_roll;  /**< cut-off of the low-pass of the roll velocity, Hz (1.0) */
  double window;   /**< jerk window T: y''' = (y''_f(t) - y''_f(t - T)) / T, s (1.0) */
  double t_after;  /**< the interval ends this long after the transition's end, s (1.6) */
} ro_pct_settings;

/** Defaults: 0.3 Hz, 1 Hz, 1 s, 1.6 s (docs/comfort.md section 2 says which are
 *  uncertain). */
ro_pct_settings ro_pct_settings_default(void);

/** The evaluation interval along the route, [*s0, *s1] m: from the car-body centre
 *  entering the transition (s = Ls) to its leaving it (Ls + l0) plus t_after of travel
 *  at speed v (docs/comfort.md section 2); set NULL: the defaults.  Used both by the
 *  post-hoc P_CT and by the NLP's (docs/comfort.md section 10). */
void ro_pct_interval(const ro_route *r, double v, const ro_pct_settings *set, double *s0,
                     double *s1);

/** The figures of P_CT. */
typedef struct ro_pct {
  double acc_max;   /**< y''_m, m/s^2 */
  double jerk_max;  /**< y'''_m, m/s^3 */
  double roll_max;  /**< phidot_m, deg/s */
  double standing;  /**< P_CT of standing passengers, % */
  double seated;    /**< P_CT of seated passengers, % */
} ro_pct;

/** Every figure NaN (no P_CT: no trajectory, or the model lacks a_p or roll_rate_b). */
ro_pct ro_pct_none(void);

/** P_CT of sampled signals: times t[n] (non-decreasing, s), lateral acceleration ay[n]
 *  (m/s^2) and roll velocity droll[n] (rad/s), linear between samples; the filters start
 *  at rest at the first sample's values; maxima over samples with t0 <= t <= t1 (the
 *  jerk where t - window >= t[0]).  set NULL: the defaults.  RO_ERR_INPUT for n < 2,
 *  decreasing times or bad settings; allocates n doubles (not for integrator
 *  callbacks). */
ro_status ro_pct_signals(const double *t, const double *ay, const double *droll, ro_int n,
                         double t0, double t1, const ro_pct_settings *set, ro_pct *out,
                         ro_error *err);

/** P_CT of signals already filtered (e.g. the outputs a_pf and roll_f of the comfort
 *  wrapper, model.h ro_model_comfort): fa[n] the filtered lateral acceleration (m/s^2),
 *  fr[n] the filtered roll velocity (rad/s) at times t[n]; the maxima and the 1 s
 *  difference as ro_pct_signals, without its filters.  Allocates nothing. */
ro_status ro_pct_filtered(const double *t, const double *fa, const double *fr, ro_int n,
                          double t0, double t1, const ro_pct_settings *set, ro_pct *out,
                          ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
