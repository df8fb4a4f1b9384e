/**
 * @file csc.h
 * @brief Compressed-sparse-column matrices (CSparse semantics) and triplet assembly.
 *
 * A matrix is m x n with column pointers p[n+1], row indices i[nzmax] and optional
 * values x[nzmax] (NULL for a pattern).  Symmetric matrices state which triangle they
 * store where they are declared.  Assembly from triplets goes through CXSparse in
 * src/util/csc.c, the one file that includes cs.h.
 */
#ifndef RAILOPT_CSC_H
#define RAILOPT_CSC_H

#include "railopt/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/** CSC matrix or pattern. */
typedef struct ro_csc {
  ro_int m;       /**< number of rows */
  ro_int n;       /**< number of columns */
  ro_int nzmax;   /**< allocated entries (= p[n] once assembled) */
  ro_int *p;      /**< [n+1] column pointers */
  ro_int *i;      /**< [nzmax] row indices, sorted within each column */
  double *x;      /**< [nzmax] values, or NULL for a pattern */
} ro_csc;

/** Allocate an m x n matrix with room for nzmax entries (values only if with_values).
 *  p is zeroed.  NULL on failure.  Owned by the caller (ro_csc_free). */
ro_csc *ro_csc_alloc(ro_int m, ro_int n, ro_int nzmax, int with_values);

/** Free (NULL allowed). */
void ro_csc_free(ro_csc *A);

/** Pattern of the nonzeros of a dense column-major m x n mask (mask[r + m*c] != 0). */
ro_csc *ro_csc_from_mask(ro_int m, ro_int n, const unsigned char *mask);

/** Pattern with every entry of an m x n block. */
ro_csc *ro_csc_dense_pattern(ro_int m, ro_int n);

/** The pattern of a square n x n matrix P (rows sorted) with every diagonal entry added
 *  where it is missing, rows still sorted; nzmax = P->p[n] + n, p[n] the entries used.
 *  For KLU, which needs a structurally nonsingular matrix, and for SUNDIALS, which forms
 *  I - gamma J in place.  Values (zeroed) only if with_values.  NULL if P is not square
 *  or on failure; owned by the caller (ro_csc_free). */
ro_csc *ro_csc_add_diag(const ro_csc *P, int with_values);

/** True if entry (r, c) is in the pattern (binary search in column c). */
int ro_csc_has(const ro_csc *A, ro_int r, ro_int c);

/** Compress nz triplets (ti, tj) of an m x n matrix into a CSC pattern with sorted
 *  rows and summed duplicates; map[k] receives the CSC position of triplet k, so that
 *  values in triplet order can be accumulated as x[map[k]] += v[k].  NULL on failure. */
ro_csc *ro_csc_compress(ro_int m, ro_int n, ro_int nz, const ro_int *ti, const ro_int *tj,
                        ro_int *map);

/** y += A x (A with values). */
void ro_csc_gaxpy(const ro_csc *A, const double *x, double *y);

#ifdef __cplusplus
}
#endif
#endif
