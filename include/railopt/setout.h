/**
 * @file setout.h
 * @brief Setting-out of a route: the table by chainage a site team stakes out, and the
 *        shift and new tangent point of the arc (docs/setout.md).
 *
 * Part of the geometry stage.  Coordinates are the true plane coordinates of
 * ro_route_point() (origin at chainage 0, x along the main tangent, y towards the
 * curve's centre); chainage is the route position s (arc length).  Units are SI.
 */
#ifndef RAILOPT_SETOUT_H
#define RAILOPT_SETOUT_H

#include "railopt/geometry.h"

#ifdef __cplusplus
extern "C" {
#endif

/** What a setting-out row stands for. */
typedef enum ro_setout_point {
  RO_SETOUT_STATION = 0, /**< a station of the regular step */
  RO_SETOUT_TS,          /**< start of the transition (tangent to spiral), s = Ls */
  RO_SETOUT_JOINT,       /**< interior joint of the family (Helmert, s = Ls + l0/2) */
  RO_SETOUT_SC,          /**< end of the transition (spiral to curve), s = Ls + l0 */
  RO_SETOUT_END          /**< end of the route, s = Lc */
} ro_setout_point;

/** One row of the setting-out table (docs/setout.md section 1). */
typedef struct ro_setout_row {
  double s;            /**< chainage, m */
  ro_setout_point point; /**< station or junction */
  int piece;           /**< 0 straight, 1 transition, 2 arc (the side evaluated) */
  double x;            /**< abscissa along the main tangent, m (ro_point.x) */
  double y;            /**< true offset from the main tangent, m (ro_point.y) */
  double psi;          /**< heading against the main tangent, rad */
  double k;            /**< curvature, 1/m */
  double radius;       /**< radius 1/k, m (INFINITY where k = 0) */
  double h;            /**< cant, m */
  double cant_rate;    /**< rate of cant change v dh/ds at the speed given, m/s */
  double ramp;         /**< ramp gradient dh/ds, - (m of cant per m of chainage) */
  double offset_small; /**< small-angle offset Y = int Psi of the seed's form, m */
} ro_setout_row;

/** The circular arc as staked out from the main tangent (docs/setout.md section 2). */
typedef struct ro_setout_arc {
  double s_sc;    /**< chainage of the end of the transition Le = Ls + l0, m */
  double x_sc;    /**< x of the end of the transition, m */
  double y_sc;    /**< y of the end of the transition, m */
  double psi_sc;  /**< heading there, rad */
  double xc;      /**< x of the arc's centre, m: x_sc - R sin(psi_sc) */
  double yc;      /**< y of the arc's centre (its offset from the main tangent), m:
                       y_sc + R cos(psi_sc) */
  double shift;   /**< shift of the arc, m: yc - R, the distance between the main tangent
                       and the arc's own tangent parallel to it */
  double s_tp;    /**< chainage of the arc's new tangent point, m: the arc continued back
                       to heading 0, Le - R psi_sc */
  double x_tp;    /**< x of the new tangent point, m: xc */
  double y_tp;    /**< y of the new tangent point, m: the shift */
} ro_setout_arc;

/** Setting-out row at chainage s (side: the limit taken where something jumps, as
 *  ro_route_eval) with the cant rate at speed v (m/s); row->point is set to
 *  RO_SETOUT_STATION. */
void ro_setout_eval(const ro_route *r, double v, double s, int side, ro_setout_row *row);

/** Centre, shift and new tangent point of the route's arc (docs/setout.md section 2). */
void ro_setout_arc_eval(const ro_route *r, ro_setout_arc *a);

/** Smallest step of a setting-out table, m (bounds the number of rows). */
#define RO_SETOUT_STEP_MIN 0.01
/** Largest step of a setting-out table, m. */
#define RO_SETOUT_STEP_MAX 1000.0
/** Largest number of rows of a setting-out table. */
#define RO_SETOUT_MAX_ROWS 1000000

/** The table's rows: chainage 0, step, 2 step, ..., Lc and the junctions (TS, the
 *  Helmert joint, SC) merged in order; a station within RO_GEOM_SNAP of a junction
 *  becomes that junction.  TS and the joint take the values from the right, SC from
 *  the left (the transition's own limits), stations from the right.  Writes at most
 *  max rows into rows (NULL with max 0 to count); returns the number of rows, or -1
 *  with err set when step is outside [RO_SETOUT_STEP_MIN, RO_SETOUT_STEP_MAX] or gives
 *  more than RO_SETOUT_MAX_ROWS rows.  No allocation. */
ro_int ro_setout_table(const ro_route *r, double v, double step, ro_setout_row *rows,
                       ro_int max, ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
