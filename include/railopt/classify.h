/**
 * @file classify.h
 * @brief The seed's five curvature types of a transition curve, by a rule on the
 *        normalised curvature f(x) = R k (docs/study.md, "Classification of the
 *        curvature"); the sweep report classifies every optimum with it.
 *
 * Report stage (src/report/classify.c).
 */
#ifndef RAILOPT_CLASSIFY_H
#define RAILOPT_CLASSIFY_H

#include "railopt/common.h"
#include "railopt/geometry.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The seed's five curvature types (Table 2). */
typedef enum ro_curv_type {
  RO_CURV_NONE = 0,        /**< not classifiable: f(1) = R k(l0) not positive or not finite */
  RO_CURV_STANDARD = 1,    /**< 1: the shape of the standard curve */
  RO_CURV_INFLECTION = 2,  /**< 2: inflection in the middle (an S between line and standard) */
  RO_CURV_LINEAR = 3,      /**< 3: linear, as the 3rd-degree parabola */
  RO_CURV_CONVEX = 4,      /**< 4: convex on [0, l0] (below the line f = x) */
  RO_CURV_CONCAVE = 5      /**< 5: concave on [0, l0] (above the line f = x) */
} ro_curv_type;

/** Grid intervals on [0, 1] on which the classifier samples f. */
#define RO_CLASS_GRID 2000
/** Type 3 when max |g - x| <= RO_CLASS_T_LINE * D (D: the standard curve's max |f - x|). */
#define RO_CLASS_T_LINE 0.2
/** Types 4 / 5 when the smaller one-sided deviation (above or below the line) is at most
 *  RO_CLASS_T_SIDE times the larger one. */
#define RO_CLASS_T_SIDE 0.25
/** Type 1 (else 2) when max |g - g_std| <= RO_CLASS_T_STD * D. */
#define RO_CLASS_T_STD 0.35
/** A lobe (sign-constant piece) counts in the sign-change counts when its integral of
 *  |.| is at least this share of the integral over [0, 1]. */
#define RO_CLASS_LOBE 0.05

/** Result of the classification and the features it used (docs/study.md). g = f / f(1)
 *  is the shape scaled to end at 1; D = max |f_std - x| of the reference standard curve. */
typedef struct ro_curv_class {
  ro_curv_type type;      /**< the type */
  int ref_degree;         /**< degree of the reference standard curve (the curve's own
                               odd degree >= 5, else 9) */
  double f1;              /**< f(1) = R k(l0) (1 for a curve meeting k(l0) = 1/R) */
  double dev_line;        /**< max |g - x| / D */
  double dev_std;         /**< max |g - g_std| / D */
  double alpha;           /**< least-squares blend: g - x ~ alpha (g_std - x); 1 standard, 0 line */
  double above;           /**< max (g - x) / D, >= 0 */
  double below;           /**< max (x - g) / D, >= 0 */
  int changes_e;          /**< significant sign changes of g - x on (0, 1) */
  int changes_ddf;        /**< significant sign changes of g'' on (0, 1) */
  double x_inflection;    /**< the significant sign change of g'' closest to x = 1/2 (NaN: none) */
} ro_curv_class;

/** Short name of a type ("standard-like", "inflection", "linear", "convex", "concave",
 *  "none"); never NULL. */
const char *ro_curv_type_name(ro_curv_type t);

/** Classify the curvature of a transition curve (any family) by the rule of
 *  docs/study.md: f is sampled on RO_CLASS_GRID intervals with ro_curve_shape().
 *  RO_ERR_INPUT for an invalid curve; a curve with f(1) <= 0 gets RO_CURV_NONE. */
ro_status ro_curve_classify(const ro_curve *c, ro_curv_class *out, ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
