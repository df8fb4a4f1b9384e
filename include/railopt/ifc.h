/**
 * @file ifc.h
 * @brief IFC 4.3 export of a route: an IfcAlignment (schema IFC4X3_ADD2) in an ISO 10303-21
 *        STEP physical file (docs/ifc.md).
 *
 * Part of the report stage.  The alignment carries the horizontal, vertical and cant
 * layouts as business-logic segments and the horizontal geometry as an IfcCompositeCurve
 * of IfcCurveSegment (IfcLine, a polynomial spiral, IfcCircle).  Coordinates are the true
 * plane coordinates of ro_route_point() (origin at chainage 0, x along the main tangent);
 * units metres and radians.
 */
#ifndef RAILOPT_IFC_H
#define RAILOPT_IFC_H

#include <stdio.h>

#include "railopt/geometry.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Highest power of the arc length in an IFC polynomial spiral's curvature. */
#define RO_IFC_SPIRAL_MAX 7

/** The transition as an IFC polynomial spiral (docs/ifc.md section 2): its curvature
 *  k(t) = sum_m c[m] t^m in the length t from the start of the transition, and the
 *  length-valued IFC terms A[m] = sign(c[m]) |c[m]|^(-1/(m+1)), so that
 *  k(t) = sum_m sign(A[m]) t^m / |A[m]|^(m+1). */
typedef struct ro_ifc_spiral {
  int degree;                       /**< highest power with c[m] != 0 (1..7) */
  double c[RO_IFC_SPIRAL_MAX + 1];  /**< curvature coefficients, 1/m^(m+1) */
  double A[RO_IFC_SPIRAL_MAX + 1];  /**< IFC terms, m; 0 where the term is absent */
  int placeholder;                  /**< 1 when A[7] is not the curve's own term but the
                                         placeholder SepticTerm of a degree 4..6 curvature
                                         (IfcSeventhOrderPolynomialSpiral requires one) */
  const char *htype;                /**< business-logic IfcAlignmentHorizontalSegmentTypeEnum
                                         of the transition: CLOTHOID or BLOSSCURVE, the
                                         one whose normalised curvature is nearest
                                         (docs/ifc.md section 2) */
  const char *ctype;                /**< its cant ramp's IfcAlignmentCantSegmentTypeEnum:
                                         LINEARTRANSITION or BLOSSCURVE (cant follows the
                                         curvature) */
  double type_dev;                  /**< max over the transition of |R k - f_type|, the
                                         normalised curvature's distance from that type */
  const char *entity;               /**< "IFCCLOTHOID", "IFCSECONDORDERPOLYNOMIALSPIRAL",
                                         "IFCTHIRDORDERPOLYNOMIALSPIRAL" or
                                         "IFCSEVENTHORDERPOLYNOMIALSPIRAL" */
} ro_ifc_spiral;

/** The route's transition as an IFC polynomial spiral.  Families whose curvature is a
 *  polynomial of degree 1..7 in the arc length: the polynomial family up to degree 9, the
 *  standard curves up to degree 9, the parabola, Bloss.  Every other family (cosine,
 *  sine, Helmert, Viennese bend, polynomial degree above 9 with a non-zero term above
 *  t^7) is RO_ERR_UNSUPPORTED, the message naming the family and what is allowed. */
ro_status ro_ifc_spiral_make(const ro_route *r, ro_ifc_spiral *sp, ro_error *err);

/** Curvature of spiral sp at length t from its start, from its IFC terms A alone
 *  (the IFC formula; docs/ifc.md section 2), 1/m. */
double ro_ifc_spiral_curvature(const ro_ifc_spiral *sp, double t);

/** Write route r as an IFC 4.3 STEP physical file to fp (docs/ifc.md section 1): the
 *  project (units, context), the alignment named name (NULL: "railopt alignment"), its
 *  three layouts and the horizontal geometry.  Deterministic (GlobalIds are derived
 *  from the name and the instance).  RO_ERR_UNSUPPORTED as ro_ifc_spiral_make;
 *  RO_ERR_INPUT for an invalid route; the stream's errors are the caller's (the writer
 *  checks nothing written). */
ro_status ro_ifc_write(FILE *fp, const ro_route *r, const char *name, ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
