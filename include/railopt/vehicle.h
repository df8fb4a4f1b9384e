/**
 * @file vehicle.h
 * @brief Vehicles from a file: an element-based rail-vehicle model (bodies, suspension
 *        elements between attachment points, wheelsets with their contact, measuring
 *        points), assembled into a model of model.h (docs/vehicle-file.md,
 *        docs/vehicle-model.md).
 *
 * Second stage of the pipeline, like wagon2.  Every body runs in its own track-following
 * frame that follows heading and cant at its own position along the route; springs act
 * along the axes of the bodies they join; wheelset normal forces follow from the contact
 * equilibrium with the contact angles.  Jacobians and the Hessian of any weighted sum of
 * f and y are exact (the model's hess callback), assembled from small dense blocks per
 * wheelset, per pair of joined bodies and per body.
 */
#ifndef RAILOPT_VEHICLE_H
#define RAILOPT_VEHICLE_H

#include "railopt/common.h"
#include "railopt/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A vehicle specification (opaque): what a vehicle file holds. */
typedef struct ro_vehicle_spec ro_vehicle_spec;

/** Read and validate a vehicle file.  Errors name `file:line: key: ...` with the allowed
 *  range (RO_ERR_INPUT), or the unreadable file (RO_ERR_IO).  *out owned by the caller
 *  (ro_vehicle_spec_free). */
ro_status ro_vehicle_spec_load(const char *path, ro_vehicle_spec **out, ro_error *err);

/** ro_vehicle_spec_load without building the tables of `model = profile` contacts
 *  (docs/contact.md section 8.2: about 1 s each): every key is validated, a contact
 *  search that fails is not seen.  For checks of the file (b0, the front offset);
 *  ro_vehicle_create refuses such a specification (RO_ERR_INPUT). */
ro_status ro_vehicle_spec_load_checks(const char *path, ro_vehicle_spec **out, ro_error *err);

/** Free a specification (NULL allowed). */
void ro_vehicle_spec_free(ro_vehicle_spec *s);

/** Name of the vehicle ([vehicle] name). */
const char *ro_vehicle_spec_name(const ro_vehicle_spec *s);

/** What a vehicle holds, for reports (`railopt vehicle`). */
typedef struct ro_vehicle_info {
  int ncarbody;    /**< car bodies (1) */
  int nframe;      /**< bogie frames */
  int nwheelset;   /**< wheelsets */
  int nelement;    /**< suspension elements, mirror twins counted */
  int npoint;      /**< measuring points */
  double mass;     /**< total mass, kg */
  double length;   /**< distance between the first and the last wheelset, m */
  double front;    /**< largest body position ahead of the vehicle reference, m: the
                        route's straight must be at least this long (docs/vehicle-file.md) */
} ro_vehicle_info;

/** Counts and totals of a specification. */
void ro_vehicle_spec_info(const ro_vehicle_spec *s, ro_vehicle_info *out);

/** Assemble the model of a specification at speed v (m/s): states, outputs, groups,
 *  static preloads, derivative patterns.  *out owned by the caller (ro_model_free). */
ro_status ro_vehicle_create(const ro_vehicle_spec *s, double v, ro_model **out,
                            ro_error *err);

/** ro_vehicle_spec_load followed by ro_vehicle_create. */
ro_status ro_vehicle_load(const char *path, double v, ro_model **out, ro_error *err);

/** The first wheel-rail contact law of s whose b0 differs from b0 (relative 1e-9): the
 *  line of its section, its b0 in *found and its name copied to name[nname]; 0 when every
 *  contact law has b0 (a route's b0 is half its rail spacing, docs/vehicle-file.md). */
int ro_vehicle_spec_b0_mismatch(const ro_vehicle_spec *s, double b0, double *found,
                                char *name, size_t nname);

/** Linear critical speed of a vehicle on straight track: the lowest speed in
 *  [vlo, vhi] at which an eigenvalue of v df/dx at rest crosses into the right half
 *  plane (nscan speeds scanned, then bisection to 1 mm/s); NaN in *vcrit if stable
 *  throughout (docs/vehicle-model.md section 10). */
ro_status ro_vehicle_critical_speed(const ro_vehicle_spec *s, double vlo, double vhi,
                                    int nscan, double *vcrit, ro_error *err);

/** 1 if path is an element-based vehicle file (it has a [vehicle] and a [body ...]
 *  section), 0 if not (e.g. a wagon2 parameter file with its [wagon2] section, or a
 *  problem file), -1 if unreadable. */
int ro_vehicle_file_is_elements(const char *path);

#ifdef __cplusplus
}
#endif
#endif
