/**
 * @file contact.h
 * @brief Wheel and rail profiles, rigid 2-D contact geometry, Hertz and Kalker
 *        (docs/contact.md).
 *
 * A profile is a graph over a lateral coordinate, both in mm, for wheels and rails alike:
 * the lateral coordinate grows towards the field side (away from the track centre), the
 * value grows downwards (wheel: radius increase over r0; rail: depth below the crown top).
 * The contact search (docs/contact.md section 2) finds, for each lateral shift u of the
 * wheelset, the roll with which both wheels touch their rails, and reports per wheel the
 * contact point, angle, rolling radius, curvatures, Hertz semi-axes and Kalker's C11, C22,
 * C23.  Units: mm, N, N/mm^2 (MPa), rad.
 */
#ifndef RAILOPT_CONTACT_H
#define RAILOPT_CONTACT_H

#include <stdio.h>

#include "railopt/common.h"
#include "railopt/ini.h"

#ifdef __cplusplus
extern "C" {
#endif

/** How a profile's value is computed. */
typedef enum ro_profile_kind {
  RO_PROFILE_S1002,  /**< S1002 wheel, analytic (docs/contact.md section 1.1) */
  RO_PROFILE_UIC60,  /**< UIC60 rail head, analytic arcs (section 1.2) */
  RO_PROFILE_CONE,   /**< conical wheel F = -param * s, no flange (tests) */
  RO_PROFILE_KNIFE,  /**< knife-edge rail: a crown of radius param, mm (tests) */
  RO_PROFILE_SPLINE  /**< natural cubic spline through a point table (section 1.3) */
} ro_profile_kind;

/** A wheel or rail profile (see the file comment for orientation and units). */
typedef struct ro_profile {
  ro_profile_kind kind;  /**< how the value is computed */
  double lo;             /**< smallest lateral coordinate of the profile, mm */
  double hi;             /**< largest lateral coordinate, mm */
  double param;          /**< cone: slope lambda (-); knife: crown radius (mm); else 0 */
  ro_int n;              /**< spline: number of knots (0 otherwise) */
  double *x;             /**< spline: [n] knots, strictly increasing, owned */
  double *f;             /**< spline: [n] values at the knots, owned */
  double *m;             /**< spline: [n] second derivatives at the knots, owned */
} ro_profile;

/** The S1002 wheel over S in [-70, 60] mm. */
void ro_profile_s1002(ro_profile *p);

/** The UIC60 rail head over y in [-37.3, 37.3] mm (to 40 mm below the crown), upright. */
void ro_profile_uic60(ro_profile *p);

/** A conical wheel of slope lambda (radius r0 - lambda s) over [-70, 60] mm. */
void ro_profile_cone(ro_profile *p, double lambda);

/** A knife-edge rail: depth y^2 / (2 rho) over |y| <= 0.5 mm (rho in mm, small). */
void ro_profile_knife(ro_profile *p, double rho);

/** A profile from a CSV point table (lateral, vertical in mm, orientation as in the file
 *  comment; '#' comments and one header line allowed; at least 4 points, lateral strictly
 *  increasing), as a natural cubic spline.  Errors name `file:line`. */
ro_status ro_profile_load_csv(const char *path, ro_profile *p, ro_error *err);

/** Free what a profile owns (NULL allowed); the struct may be reused. */
void ro_profile_clear(ro_profile *p);

/** Value, slope and second derivative at x: f[0], f[1], f[2].  Returns 0 inside
 *  [lo, hi], -1 outside (f untouched). */
int ro_profile_eval(const ro_profile *p, double x, double f[3]);

/** A wheelset on its track: the input of the contact search.  Index 0 is the left side
 *  (u > 0 moves the wheelset to the left), 1 the right. */
typedef struct ro_contact_setup {
  ro_profile wheel[2];   /**< wheel profiles, left and right, owned */
  ro_profile rail[2];    /**< rail profiles (upright), left and right, owned */
  double incline;        /**< rail inclination towards the track centre, rad (1:40: atan 0.025) */
  double gauge;          /**< track gauge, mm (1435) */
  double gauge_depth;    /**< depth below the rail top at which the gauge is measured, mm (14) */
  double flange_back;    /**< distance between the flange backs, mm (1360) */
  double s_back;         /**< wheel coordinate of the flange back, mm (-70) */
  double r0;             /**< rolling radius at the taping line, mm (460) */
  double load;           /**< normal load per wheel for Hertz, N (100000) */
  double E;              /**< Young's modulus of wheel and rail, N/mm^2 (210000) */
  double nu;             /**< Poisson's ratio of wheel and rail (0.28) */
  double umax;           /**< tables cover u in [-umax, umax], mm (10) */
} ro_contact_setup;

/** Defaults: S1002 on UIC60 1:40, the values in ro_contact_setup's field comments. */
void ro_contact_setup_default(ro_contact_setup *s);

/** Read a contact file (INI, docs/contact.md section 6) over the defaults.  CSV profile
 *  paths are relative to the file's folder.  Errors: `file:line: key: ...`. */
ro_status ro_contact_setup_load(const char *path, ro_contact_setup *s, ro_error *err);

/** The profile named by key in section sec of an INI file (a contact file, a vehicle
 *  file's [contact NAME]): the built-in name builtin (p left as it is), or a CSV file,
 *  its path relative to the INI file's folder, loaded into both p[0] and p[1].  Errors:
 *  `file:line: key: ...` (RO_ERR_INPUT; RO_ERR_IO for an unreadable CSV file). */
ro_status ro_contact_profile_key(const ro_ini *ini, const char *sec, const char *key,
                                 const char *builtin, ro_profile p[2], ro_error *err);

/** Free the profiles of a setup (NULL allowed). */
void ro_contact_setup_clear(ro_contact_setup *s);

/** The contact of one wheel on its rail. */
typedef struct ro_contact_point {
  double s;       /**< wheel profile coordinate of the contact point, mm */
  double y;       /**< rail profile coordinate (upright rail), mm */
  double Y;       /**< lateral position from the track centre, outward positive, mm */
  double gamma;   /**< contact angle to the track plane, rad, > 0 rising towards the flange */
  double r;       /**< rolling radius r0 + F(s), mm */
  double kw;      /**< lateral curvature of the wheel profile, 1/mm, convex > 0 */
  double kr;      /**< lateral curvature of the rail profile, 1/mm, convex > 0 */
  double a;       /**< Hertz semi-axis in the rolling direction, mm (NaN: not Hertzian) */
  double b;       /**< Hertz semi-axis lateral, mm (NaN: not Hertzian) */
  double c11;     /**< Kalker's C11 (longitudinal creepage) */
  double c22;     /**< Kalker's C22 (lateral creepage) */
  double c23;     /**< Kalker's C23 = C32 (lateral-spin coupling) */
} ro_contact_point;

/** One lateral shift. */
typedef struct ro_contact_row {
  double u;                  /**< lateral shift of the wheelset, to the left, mm */
  double dr;                 /**< r_left - r_right, mm */
  double phi;                /**< wheelset roll, rad, > 0 raises the left wheel */
  double z;                  /**< axle centre above the rails' crown origins, mm (about r0) */
  ro_contact_point side[2];  /**< left, right */
} ro_contact_row;

/** A contact table over an equidistant grid of u. */
typedef struct ro_contact_table {
  ro_int n;              /**< number of rows */
  ro_contact_row *row;   /**< [n] rows, u increasing, owned */
} ro_contact_table;

/** The rigid contact at one shift u (docs/contact.md section 2).  RO_ERR_NUMERIC when no
 *  roll in [-0.05, 0.05] rad makes both wheels touch or a wheel misses its rail. */
ro_status ro_contact_at(const ro_contact_setup *s, double u, ro_contact_row *row,
                        ro_error *err);

/** The table over u = -umax, -umax + step, ..., umax (step in (0, umax]). */
ro_status ro_contact_table_build(const ro_contact_setup *s, double step,
                                 ro_contact_table *t, ro_error *err);

/** Free a table's rows (NULL allowed). */
void ro_contact_table_clear(ro_contact_table *t);

/** delta r at u by linear interpolation in the table (u clamped to its range). */
double ro_contact_dr(const ro_contact_table *t, double u);

/** Equivalent conicity by harmonic linearisation at amplitude A, mm (docs/contact.md
 *  section 4); NaN when the table does not cover [-A, A]. */
double ro_conicity(const ro_contact_table *t, double A);

/** Hertz semi-axes of an elliptic contact (docs/contact.md section 3): curvature sums
 *  A (rolling direction) and B (lateral), 1/mm, both > 0; load N, N; E, nu of both
 *  bodies.  *a is the semi-axis in the rolling direction.  RO_ERR_INPUT when A, B or N
 *  is not positive. */
ro_status ro_hertz(double A, double B, double N, double E, double nu, double *a,
                   double *b);

/** Kalker's C11, C22, C23 (c[0..2]) for semi-axes a (rolling) and b (lateral) and
 *  Poisson's ratio nu in [0, 0.5] (docs/contact.md section 3; PROFILES.md section 4). */
void ro_kalker(double a, double b, double nu, double c[3]);

/** Largest number of coefficients of a smooth contact function. */
#define RO_CONTACT_FN_MAXN 1024

/** A C4 function of u: the uniform quintic B-spline f(u) = sum_k c[k] B5(x - k),
 *  x = (u - u0) / h + 3, B5 the quintic B-spline of support [0, 6] (docs/contact.md
 *  section 8).
 *  Beyond [lo, hi] it continues linearly. */
typedef struct ro_contact_fn {
  ro_int n;                       /**< number of coefficients (<= RO_CONTACT_FN_MAXN) */
  double u0;                      /**< u of coefficient 0, mm */
  double h;                       /**< knot spacing, mm */
  double lo, hi;                  /**< range of the table behind it, mm */
  double c[RO_CONTACT_FN_MAXN];   /**< coefficients (values near the knots) */
} ro_contact_fn;

/** The contact geometry smoothed for the vehicle models (docs/contact.md section 8): per
 *  wheel (0 left, 1 right) the rolling-radius change rho(u) = r(u) - r(0) and the
 *  tangent tg(u) = -F'(s(u)) of the wheel profile's slope at the contact point (the
 *  contact angle to the wheelset axle), the wheelset's roll and its centre's rise, all
 *  smoothed over the width w. */
typedef struct ro_contact_smooth {
  double w;                       /**< smoothing width (support of the kernel), mm */
  ro_contact_fn rho[2];           /**< r(u) - r(0), mm */
  ro_contact_fn tg[2];            /**< tan of the contact angle to the axle (-) */
  ro_contact_fn phi;              /**< wheelset roll, rad, > 0 raises the left wheel */
  ro_contact_fn zc;               /**< rise of the axle centre z(u) - z(0) above the rails
                                       (the search's, ro_contact_row.z), mm */
} ro_contact_smooth;

/** Build the smooth functions from the contact table over a grid of the given step (mm,
 *  at most (RO_CONTACT_FN_MAXN - 7) / 2 steps per umax) smoothed over w >= 0 mm. */
ro_status ro_contact_smooth_build(const ro_contact_setup *s, double step, double w,
                                  ro_contact_smooth *out, ro_error *err);

/** f and its first three derivatives at u (mm): d[0..3]. */
void ro_contact_fn_eval(const ro_contact_fn *f, double u, double d[4]);

/** Write the table as CSV (one header line, docs/contact.md section 6). */
void ro_contact_write_csv(FILE *fp, const ro_contact_table *t);

/** Write a readable summary: the setup, the table at every `every`-th row, and the
 *  equivalent conicity at A = 1..6 mm. */
void ro_contact_write_text(FILE *fp, const ro_contact_setup *s, const ro_contact_table *t,
                           ro_int every);

#ifdef __cplusplus
}
#endif
#endif
