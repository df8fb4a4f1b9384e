/* Private declarations of src/contact/ (docs/contact.md). */
#ifndef RAILOPT_CONTACT_IMPL_H
#define RAILOPT_CONTACT_IMPL_H

#include "railopt/contact.h"

/** S1002's F(S) and its two derivatives (s1002.c). */
void ro_s1002_eval(double S, double f[3]);

/** UIC60's depth z(y) and its two derivatives (uic60.c). */
void ro_uic60_eval(double y, double f[3]);

/** Natural cubic spline of p at x (p->n >= 2, x inside the knots) (spline.c). */
void ro_spline_eval(const ro_profile *p, double x, double f[3]);

/** Second derivatives of the natural cubic spline through (x, f)[n] into m, with
 *  workspace c[n] (spline.c). */
void ro_spline_fit(ro_int n, const double *x, const double *f, double *m, double *c);

/** One side of the wheelset seen from outside (lateral coordinate outward), for the
 *  contact search (search.c). */
typedef struct ro_side {
  const ro_profile *w;  /**< wheel */
  const ro_profile *r;  /**< rail, upright */
  double b;             /**< taping line from the wheelset centre, mm */
  double r0;            /**< taping-line radius, mm */
  double Yc;            /**< rail axis (crown origin) from the track centre, mm */
  double cd, sd;        /**< cosine and sine of the rail inclination */
} ro_side;

/** Lowest vertical gap of a side at shift u and roll phi (side frame, axle at height 0);
 *  the contact's wheel coordinate in *s.  HUGE_VAL when the wheel misses the rail. */
double ro_side_gap(const ro_side *sd, double u, double phi, double *s);

/** Rail axis position Yc so that the gauge face is at gauge / 2 (search.c). */
double ro_rail_axis(const ro_contact_setup *s, int side);

#endif
