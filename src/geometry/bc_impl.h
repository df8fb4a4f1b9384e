/* Private part of the boundary-condition module (bc.h). */
#ifndef RAILOPT_BC_IMPL_H
#define RAILOPT_BC_IMPL_H

#include "railopt/bc.h"

/** Validate a condition set on its own (orders, places, values, duplicates, count)
 *  before any linear algebra; the message starts with the condition's name. */
ro_status ro_bc_validate_(const ro_bc_cond *cond, ro_int ncond, int degree, double R,
                          double l0, ro_error *err);

/** The same for the spline family on nknot knots: orders 0..3, at most nknot + 1
 *  conditions. */
ro_status ro_bc_validate_spline_(const ro_bc_cond *cond, ro_int ncond, ro_int nknot,
                                 double R, double l0, ro_error *err);

#endif
