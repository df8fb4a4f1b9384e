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

/** Largest number of candidate contacts of one wheel (local minima of the gap). */
#define RO_CAND_MAX 4

/** Candidate contacts of one wheel: the wheel coordinates of the lowest local minima of
 *  its gap (within 0.5 mm of the lowest), refined. */
typedef struct ro_cands {
  int n;                   /**< number of candidates, <= RO_CAND_MAX */
  double s[RO_CAND_MAX];   /**< their wheel coordinates, mm */
} ro_cands;

/** Lowest vertical gap of a side at shift u and roll phi (side frame, axle at height 0):
 *  the global search over the whole wheel (docs/contact.md section 2); the contact's
 *  wheel coordinate in *s, the candidates in *cands (NULL allowed).  HUGE_VAL when the
 *  wheel misses the rail. */
double ro_side_gap(const ro_side *sd, double u, double phi, double *s, ro_cands *cands);

/** The lowest of the local minima of the gap near the candidates (each refined within
 *  0.25 mm of its coordinate, which is updated): the local search of the table build
 *  (docs/contact.md section 2.1). */
double ro_side_gap_near(const ro_side *sd, double u, double phi, ro_cands *cands, double *s);

/** Where the search of the previous row of a table ended: the start of the next one's
 *  (docs/contact.md section 2.1). */
typedef struct ro_contact_hint {
  int valid;             /**< 0: no previous row (global search) */
  double phi;            /**< its roll, rad */
  ro_cands cand[2];      /**< its candidates, left and right */
} ro_contact_hint;

/** ro_contact_at starting from the hint h (NULL or not valid: the global search), which
 *  is then updated to this row's result (wheelset.c). */
ro_status ro_contact_at_hint(const ro_contact_setup *s, double u, ro_contact_hint *h,
                             ro_contact_row *row, ro_error *err);

/** Rail axis position Yc so that the gauge face is at gauge / 2 (search.c). */
double ro_rail_axis(const ro_contact_setup *s, int side);

#endif
