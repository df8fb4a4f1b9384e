/**
 * @file bc.h
 * @brief Exact boundary conditions on the polynomial coefficients: A = A_p + N z.
 *
 * Boundary conditions on the transition curvature are linear equalities C A = d on the
 * coefficients A_3..A_n of the seed's polynomial (docs/geometry.md, "Boundary
 * conditions").  k(0) = 0 holds by construction of the family; the default set is
 * k(l0) = 1/R; any derivative k^(j)(0) or k^(j)(l0) may be added.  ro_bc_setup() builds
 * the null-space parametrization from a Householder QR of C^T: N has orthonormal
 * columns with C N = 0, and A_p is the minimum-norm solution, so every z gives
 * coefficients that satisfy the conditions to rounding.  Optimisers work in z.
 */
#ifndef RAILOPT_BC_H
#define RAILOPT_BC_H

#include "railopt/common.h"
#include "railopt/geometry.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest number of boundary conditions. */
#define RO_MAX_BC 16

/** One condition k^(order)(at) = value. */
typedef struct ro_bc_cond {
  int order;      /**< derivative order j >= 0 of the curvature k(s) */
  int at_end;     /**< 0: at the start of the transition (l = 0), 1: at its end (l = l0) */
  double value;   /**< value in SI units, 1/m^(j+1) (k(l0) = 1/R: value = 1/R) */
} ro_bc_cond;

/** The null-space parametrization.  The arrays belong to the struct (C, d, Ap, N and
 *  Sinv share one allocation); release everything with ro_bc_free. */
typedef struct ro_bc {
  ro_int ncoef;   /**< number of coefficients p = n - 2 */
  ro_int ncond;   /**< number of conditions m */
  ro_int nfree;   /**< number of free parameters p - m */
  int degree;     /**< polynomial degree n (0 for a spline, ro_bc_setup_curve) */
  double R;       /**< arc radius used to scale the conditions, m */
  double l0;      /**< transition length, m */
  ro_bc_cond cond[RO_MAX_BC]; /**< the conditions, in the order given */
  double *C;      /**< [ncond * ncoef] row-major: row r is condition r in shape units */
  double *d;      /**< [ncond] right-hand side in shape units (f^(j) = value R l0^j) */
  double *Ap;     /**< [ncoef] minimum-norm particular solution */
  double *N;      /**< [ncoef * nfree] column-major, orthonormal columns, C N = 0 */
  ro_int *sel;    /**< [ncond] coefficients (0-based) that absorb the refinement step of
                       ro_bc_coeffs: chosen lowest-degree first, so the correction goes
                       where the conditions weigh the coefficients least */
  double *Sinv;   /**< [ncond * ncond] column-major inverse of C restricted to sel */
} ro_bc;

/** Build the parametrization for degree n (3..RO_MAX_DEGREE), radius R and length l0
 *  (ncond = 0 is allowed: every coefficient is free).  An inconsistent or redundant set
 *  (rank test on the QR, relative tolerance 1e-10), any condition on k(0) (k(0) = 0
 *  holds by construction), a derivative order above n - 2, a duplicate, or more
 *  conditions than coefficients is rejected with a message that starts with the
 *  condition, e.g. "k''(l0) = 0: redundant: ...".  *out is owned by the caller
 *  (ro_bc_free); it is NULL after a failure. */
ro_status ro_bc_setup(const ro_bc_cond *cond, ro_int ncond, int degree, double R,
                      double l0, ro_bc **out, ro_error *err);

/** As ro_bc_setup for the coefficients of the curve c: POLY (its degree) or SPLINE
 *  (rows from the B-splines at the ends; orders 0..3, at most ncoef conditions; degree
 *  is 0 in the result).  Any other family is rejected. */
ro_status ro_bc_setup_curve(const ro_bc_cond *cond, ro_int ncond, const ro_curve *c,
                            double R, double l0, ro_bc **out, ro_error *err);

/** The default set {k(l0) = 1/R}; returns the number of conditions written (1). */
ro_int ro_bc_default(double R, ro_bc_cond *cond);

/** Free (NULL allowed). */
void ro_bc_free(ro_bc *bc);

/** Coefficients A = A_p + N z (A[ncoef]), then one step of residual refinement: the
 *  residual d - C A, computed in compensated arithmetic, is removed by a correction of
 *  the coefficients sel (a rounding-level change), so that the conditions hold to the
 *  rounding of the stored coefficients.  dA/dz = N exactly (the correction is not
 *  differentiated).  No allocation. */
void ro_bc_coeffs(const ro_bc *bc, const double *z, double *A);

/** Free parameters of the point nearest to A that satisfies the conditions:
 *  z = N^T (A - A_p). */
void ro_bc_project(const ro_bc *bc, const double *A, double *z);

/** Residuals of the conditions at A, relative: res[r] = (C A - d)_r / max(1, |d_r|)
 *  in shape units (for k(l0) = 1/R this is k(l0) R - 1). */
void ro_bc_residuals(const ro_bc *bc, const double *A, double *res);

/** Human-readable name of a condition, e.g. "k'(l0)"; buf of at least 16 chars. */
const char *ro_bc_cond_name(const ro_bc_cond *c, char *buf, size_t len);

#ifdef __cplusplus
}
#endif
#endif
