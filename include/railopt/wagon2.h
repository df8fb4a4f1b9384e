/**
 * @file wagon2.h
 * @brief The 2-axle wagon on rigid canted track (shared/MODEL.md; derivation in
 *        docs/model.md).
 *
 * 14 states: positions q = (y_b, phi_b, psi_b, Y_1, psi_1, Y_2, psi_2) followed by their
 * time derivatives; dX/ds = (dX/dt)/v.  Three sampled route positions: s, s + a, s - a.
 * Default parameters are railopt's representative loaded 2-axle wagon (MODEL.md
 * section 10): typical values, not Zboinski's own wagon.
 */
#ifndef RAILOPT_WAGON2_H
#define RAILOPT_WAGON2_H

#include "railopt/common.h"
#include "railopt/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Number of wagon2 states. */
#define RO_WAGON2_NX 14

/** wagon2 parameters (SI units; defaults in MODEL.md section 10). */
typedef struct ro_wagon2_params {
  double m_b;       /**< car-body mass, kg */
  double I_bx;      /**< car-body roll inertia, kg m^2 */
  double I_bz;      /**< car-body yaw inertia, kg m^2 */
  double H_b;       /**< car-body centre-of-mass height above rail, m */
  double m_w;       /**< wheelset mass, kg */
  double I_wz;      /**< wheelset yaw inertia, kg m^2 */
  double I_wy;      /**< wheelset spin inertia, kg m^2 */
  double r0;        /**< nominal rolling radius, m */
  double b0;        /**< half distance between the contact points, m */
  double a;         /**< half wheelbase, m */
  double kx, ky, kz;/**< primary stiffness per axlebox, N/m */
  double cx, cy, cz;/**< primary damping per axlebox, N s/m */
  double d;         /**< lateral half-distance of the axleboxes, m */
  double H_p;       /**< height of the suspension points above rail, m */
  double f11, f22;  /**< Kalker longitudinal and lateral creep coefficients, N */
  double f23;       /**< lateral/spin creep coefficient, N m */
  double f33;       /**< spin creep coefficient, N m^2 */
  double mu;        /**< friction coefficient, - */
  double lambda;    /**< tread conicity (tan of the tread contact angle), - */
  double gamma_f;   /**< flange contact angle, rad */
  double delta_f;   /**< flangeway clearance: lateral displacement at flange contact, m */
  double w_f;       /**< width of the tread-to-flange transition, m */
} ro_wagon2_params;

/** MODEL.md section 10 defaults. */
ro_wagon2_params ro_wagon2_params_default(void);

/** Read a parameter file (INI, section [wagon2], keys as the field names, angles in
 *  degrees for gamma_f_deg); absent keys keep *p's value.  Every value is range-checked;
 *  errors name file, line, key and the allowed range. */
ro_status ro_wagon2_params_load(const char *path, ro_wagon2_params *p, ro_error *err);

/** INI key of parameter i (0, 1, ...; angles in degrees: "gamma_f_deg"), NULL past
 *  the last one. */
const char *ro_wagon2_param_key(int i);

/** Value of the parameter with INI key key into *v, in the file's unit (degrees for
 *  gamma_f_deg); 0 if there is no such key. */
int ro_wagon2_param_get(const ro_wagon2_params *p, const char *key, double *v);

/** Set the parameter with INI key key to v (the file's unit), unchecked; 0 if there is
 *  no such key. */
int ro_wagon2_param_set(ro_wagon2_params *p, const char *key, double v);

/** Validate parameters (positive masses, ...), message naming the field. */
ro_status ro_wagon2_params_check(const ro_wagon2_params *p, ro_error *err);

/** Create the wagon2 model at speed v (m/s).  *out owned by the caller (ro_model_free). */
ro_status ro_wagon2_create(const ro_wagon2_params *p, double v, ro_model **out,
                           ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
