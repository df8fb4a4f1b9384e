/* CSC matrices (csc.h).  The one file that includes CXSparse's cs.h. */
#include "railopt/csc.h"
#include "railopt/alloc.h"

#include <cs.h>
#include <string.h>

ro_csc *ro_csc_alloc(ro_int m, ro_int n, ro_int nzmax, int with_values)
{
  ro_csc *A = ro_calloc(1, sizeof *A);
  if (!A) return NULL;
  A->m = m;
  A->n = n;
  A->nzmax = nzmax;
  A->p = ro_calloc((size_t)n + 1, sizeof *A->p);
  A->i = ro_calloc((size_t)(nzmax > 0 ? nzmax : 1), sizeof *A->i);
  A->x = with_values ? ro_calloc((size_t)(nzmax > 0 ? nzmax : 1), sizeof *A->x) : NULL;
  if (!A->p || !A->i || (with_values && !A->x)) {
    ro_csc_free(A);
    return NULL;
  }
  return A;
}

void ro_csc_free(ro_csc *A)
{
  if (!A) return;
  ro_free(A->p);
  ro_free(A->i);
  ro_free(A->x);
  ro_free(A);
}

ro_csc *ro_csc_from_mask(ro_int m, ro_int n, const unsigned char *mask)
{
  ro_int nz = 0;
  for (ro_int k = 0; k < m * n; k++) nz += mask[k] != 0;
  ro_csc *A = ro_csc_alloc(m, n, nz, 0);
  if (!A) return NULL;
  nz = 0;
  for (ro_int c = 0; c < n; c++) {
    A->p[c] = nz;
    for (ro_int r = 0; r < m; r++)
      if (mask[r + (size_t)m * c]) A->i[nz++] = r;
  }
  A->p[n] = nz;
  return A;
}

ro_csc *ro_csc_dense_pattern(ro_int m, ro_int n)
{
  ro_csc *A = ro_csc_alloc(m, n, m * n, 0);
  if (!A) return NULL;
  for (ro_int c = 0; c <= n; c++) A->p[c] = c * m;
  for (ro_int c = 0; c < n; c++)
    for (ro_int r = 0; r < m; r++) A->i[c * m + r] = r;
  return A;
}

int ro_csc_has(const ro_csc *A, ro_int r, ro_int c)
{
  ro_int lo = A->p[c], hi = A->p[c + 1] - 1;
  while (lo <= hi) {
    ro_int mid = lo + (hi - lo) / 2;
    if (A->i[mid] == r) return 1;
    if (A->i[mid] < r) lo = mid + 1;
    else hi = mid - 1;
  }
  return 0;
}

ro_csc *ro_csc_add_diag(const ro_csc *P, int with_values)
{
  if (P->m != P->n) return NULL;
  ro_int n = P->n, nz = 0;
  ro_csc *A = ro_csc_alloc(n, n, P->p[n] + n, with_values);
  if (!A) return NULL;
  for (ro_int c = 0; c < n; c++) {
    int diag = 0;  /* the diagonal entry is in place (rows stay sorted) */
    A->p[c] = nz;
    for (ro_int k = P->p[c]; k < P->p[c + 1]; k++) {
      if (!diag && P->i[k] > c) A->i[nz++] = c, diag = 1;
      if (P->i[k] == c) diag = 1;
      A->i[nz++] = P->i[k];
    }
    if (!diag) A->i[nz++] = c;
  }
  A->p[n] = nz;
  return A;
}

/* Triplets -> CSC: CXSparse compresses (cs_compress, summing duplicates with cs_dupl);
 * triplet k is then located in the result by a search in its column. */
ro_csc *ro_csc_compress(ro_int m, ro_int n, ro_int nz, const ro_int *ti, const ro_int *tj,
                        ro_int *map)
{
  cs_di *T = cs_di_spalloc(m, n, nz > 0 ? nz : 1, 1, 1);
  if (!T) return NULL;
  for (ro_int k = 0; k < nz; k++)
    if (!cs_di_entry(T, ti[k], tj[k], 1.0)) {
      cs_di_spfree(T);
      return NULL;
    }
  cs_di *C = cs_di_compress(T);
  cs_di_spfree(T);
  /* sort rows within columns by transposing twice, then merge duplicates */
  if (!C || !cs_di_dupl(C)) {
    cs_di_spfree(C);
    return NULL;
  }
  cs_di *Ct = cs_di_transpose(C, 0);
  cs_di_spfree(C);
  cs_di *S = Ct ? cs_di_transpose(Ct, 0) : NULL;
  cs_di_spfree(Ct);
  if (!S) return NULL;
  ro_int nnz = S->p[n];
  ro_csc *A = ro_csc_alloc(m, n, nnz, 0);
  if (!A) {
    cs_di_spfree(S);
    return NULL;
  }
  memcpy(A->p, S->p, ((size_t)n + 1) * sizeof *A->p);
  memcpy(A->i, S->i, (size_t)nnz * sizeof *A->i);
  cs_di_spfree(S);
  for (ro_int k = 0; k < nz && map; k++) {
    ro_int lo = A->p[tj[k]], hi = A->p[tj[k] + 1] - 1;
    while (lo < hi) {
      ro_int mid = lo + (hi - lo) / 2;
      if (A->i[mid] < ti[k]) lo = mid + 1;
      else hi = mid;
    }
    map[k] = lo;
  }
  return A;
}

void ro_csc_gaxpy(const ro_csc *A, const double *x, double *y)
{
  for (ro_int c = 0; c < A->n; c++)
    for (ro_int k = A->p[c]; k < A->p[c + 1]; k++) y[A->i[k]] += A->x[k] * x[c];
}
