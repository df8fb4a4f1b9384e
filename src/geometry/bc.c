/* Exact boundary conditions as a null-space parametrization A = A_p + N z
 * (docs/geometry.md, "Boundary conditions"). */
#include "railopt/bc.h"
#include "railopt/alloc.h"
#include "railopt/geometry.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "geometry/bc_impl.h"
#include "geometry/geometry_impl.h"

/** Relative rank tolerance of the QR: |R_kk| <= RANK_TOL * |row k| means dependent. */
#define RANK_TOL 1e-10
/** Relative tolerance for a dependent condition to count as redundant (not inconsistent). */
#define CONSIST_TOL 1e-9

void ro_bc_free(ro_bc *bc)
{
  if (!bc) return;
  ro_free(bc->C); /* one block holds C, d, Ap, N and Sinv */
  ro_free(bc->sel);
  ro_free(bc);
}

static ro_bc *bc_alloc(ro_int p, ro_int m)
{
  ro_bc *bc = ro_calloc(1, sizeof *bc);
  if (!bc) return NULL;
  size_t nd = (size_t)(m * p + m + p + p * (p - m) + m * m);
  bc->C = ro_calloc(nd, sizeof(double));
  bc->sel = ro_calloc((size_t)m, sizeof(ro_int));
  if (!bc->C || !bc->sel) {
    ro_bc_free(bc);
    return NULL;
  }
  bc->d = bc->C + m * p;
  bc->Ap = bc->d + m;
  bc->N = bc->Ap + p;
  bc->Sinv = bc->N + p * (p - m);
  return bc;
}

/* Row r in shape units: f^(j)(x) = sum_q ff(q, j+2) A_q x^(q-2-j), so at x = 1 the
 * weights are ff(q, j+2) and at x = 0 only q = j + 2 remains, with weight (j+2)!;
 * the value k^(j) becomes f^(j) = k^(j) R l0^j (docs: boundary conditions). */
static void build_rows(ro_bc *bc)
{
  ro_int p = bc->ncoef;
  for (ro_int r = 0; r < bc->ncond; r++) {
    const ro_bc_cond *c = &bc->cond[r];
    for (ro_int i = 0; i < p; i++) {
      int q = (int)i + 3;
      double w = c->at_end ? ro_falling_(q, c->order + 2)
                           : (q == c->order + 2 ? ro_falling_(q, q) : 0.0);
      bc->C[r * p + i] = w;
    }
    double scale = bc->R;
    for (int j = 0; j < c->order; j++) scale *= bc->l0;
    bc->d[r] = c->value * scale;
  }
}

static double row_norm(const ro_bc *bc, ro_int r)
{
  double s = 0.0;
  for (ro_int i = 0; i < bc->ncoef; i++) s += bc->C[r * bc->ncoef + i] * bc->C[r * bc->ncoef + i];
  return sqrt(s);
}

/* Condition k is linearly dependent on 0..k-1: c_k = sum alpha_i c_i with
 * R1 alpha = R(0:k, k).  It is redundant if d_k = sum alpha_i d_i, else inconsistent. */
static ro_status dependent(const ro_bc *bc, const double *M, const double *dt, ro_int k,
                           ro_error *err)
{
  ro_int p = bc->ncoef;
  double alpha[RO_MAX_BC], pred = 0.0;
  for (ro_int i = k - 1; i >= 0; i--) {
    double s = M[i + p * k];
    for (ro_int j = i + 1; j < k; j++) s -= M[i + p * j] * alpha[j];
    alpha[i] = s / M[i + p * i];
    pred += alpha[i] * dt[i];
  }
  char name[32];
  ro_bc_cond_name(&bc->cond[k], name, sizeof name);
  if (fabs(dt[k] - pred) <= CONSIST_TOL * fmax(1.0, fabs(dt[k])))
    return ro_error_set(err, RO_ERR_INPUT, "%s = %g: redundant: it follows from the earlier "
                        "conditions (remove it)", name, bc->cond[k].value);
  return ro_error_set(err, RO_ERR_INPUT, "%s = %g: inconsistent: it contradicts the earlier "
                      "conditions (no coefficients satisfy them all)", name, bc->cond[k].value);
}

/* N = Q(:, m:p) and A_p = Q [R1^-T dt; 0] from the QR of the scaled C^T. */
static void null_space(ro_bc *bc, const double *M, const double *tau, const double *dt)
{
  ro_int p = bc->ncoef, m = bc->ncond;
  double y[RO_MAX_COEF];
  for (ro_int c = m; c < p; c++) {
    double *col = bc->N + p * (c - m);
    memset(col, 0, sizeof(double) * (size_t)p);
    col[c] = 1.0;
    ro_qr_apply_q_(p, m, M, tau, col);
  }
  memset(y, 0, sizeof y);
  for (ro_int r = 0; r < m; r++) { /* forward substitution with R1^T */
    double s = dt[r];
    for (ro_int i = 0; i < r; i++) s -= M[i + p * r] * y[i];
    y[r] = s / M[r + p * r];
  }
  memcpy(bc->Ap, y, sizeof(double) * (size_t)p);
  ro_qr_apply_q_(p, m, M, tau, bc->Ap);
}

/* Greedy choice of m coefficients, lowest degree first, whose columns of the scaled C
 * are independent enough (Gram-Schmidt residual >= thr of the column); returns the
 * number chosen. */
static ro_int select_columns(ro_bc *bc, const double *scale, double thr)
{
  ro_int p = bc->ncoef, m = bc->ncond, ns = 0;
  double B[RO_MAX_BC * RO_MAX_BC];
  for (ro_int i = 0; i < p && ns < m; i++) {
    double v[RO_MAX_BC], nv0 = 0.0, nv = 0.0;
    for (ro_int r = 0; r < m; r++) v[r] = bc->C[r * p + i] * scale[r], nv0 += v[r] * v[r];
    for (int pass = 0; pass < 2; pass++) /* Gram-Schmidt twice */
      for (ro_int b = 0; b < ns; b++) {
        double dot = 0.0;
        for (ro_int r = 0; r < m; r++) dot += B[b * m + r] * v[r];
        for (ro_int r = 0; r < m; r++) v[r] -= dot * B[b * m + r];
      }
    for (ro_int r = 0; r < m; r++) nv += v[r] * v[r];
    if (nv0 == 0.0 || sqrt(nv) < thr * sqrt(nv0)) continue;
    for (ro_int r = 0; r < m; r++) B[ns * m + r] = v[r] / sqrt(nv);
    bc->sel[ns++] = i;
  }
  return ns;
}

/* Sinv = C(:, sel)^-1, column by column. */
static int invert_selected(ro_bc *bc)
{
  ro_int p = bc->ncoef, m = bc->ncond;
  for (ro_int c = 0; c < m; c++) {
    double G[RO_MAX_BC * RO_MAX_BC], *x = bc->Sinv + m * c;
    for (ro_int r = 0; r < m; r++) {
      for (ro_int k = 0; k < m; k++) G[r + m * k] = bc->C[r * p + bc->sel[k]];
      x[r] = r == c ? 1.0 : 0.0;
    }
    if (ro_gepp_solve_(m, G, x) != 0) return -1;
  }
  return 0;
}

/* One refinement step: A(sel) += Sinv (d - C A), the residual in Dot2 arithmetic. */
static void refine(const ro_bc *bc, double *A)
{
  ro_int p = bc->ncoef, m = bc->ncond;
  double rho[RO_MAX_BC];
  for (ro_int r = 0; r < m; r++) rho[r] = bc->d[r] - ro_dot2_(p, bc->C + r * p, 1, A, 1);
  for (ro_int k = 0; k < m; k++) {
    double s = 0.0;
    for (ro_int r = 0; r < m; r++) s += bc->Sinv[k + m * r] * rho[r];
    A[bc->sel[k]] += s;
  }
}

/* QR of the scaled C^T, null space, particular solution, refinement data. */
static ro_status factor(ro_bc *bc, ro_error *err)
{
  ro_int p = bc->ncoef, m = bc->ncond;
  double M[RO_MAX_COEF * RO_MAX_BC], tau[RO_MAX_BC], dt[RO_MAX_BC], scale[RO_MAX_BC];
  for (ro_int r = 0; r < m; r++) {
    scale[r] = 1.0 / row_norm(bc, r); /* unit rows: the rank test is relative */
    dt[r] = bc->d[r] * scale[r];
    for (ro_int i = 0; i < p; i++) M[i + p * r] = bc->C[r * p + i] * scale[r];
  }
  ro_int rank = ro_qr_factor_(p, m, M, tau, RANK_TOL);
  if (rank < m) return dependent(bc, M, dt, rank, err);
  null_space(bc, M, tau, dt);
  const double thr[] = {1e-3, 1e-6, 1e-9};
  ro_int ns = 0;
  for (int t = 0; t < 3 && ns < m; t++) ns = select_columns(bc, scale, thr[t]);
  if (ns < m || invert_selected(bc) != 0)
    return ro_error_set(err, RO_ERR_NUMERIC, "boundary conditions: no well-conditioned "
                        "refinement basis (internal)");
  refine(bc, bc->Ap);
  refine(bc, bc->Ap);
  return RO_OK;
}

/* Rows of a spline: the B-splines' derivative of order j at the end, f^(j) at x = 0
 * from the right and x = 1 from the left (spline.c). */
static void spline_rows(ro_bc *bc, const ro_curve *c)
{
  ro_shape b0[RO_MAX_COEF], b1[RO_MAX_COEF];
  ro_spline_basis_(c, 0.0, +1, b0);
  ro_spline_basis_(c, 1.0, -1, b1);
  for (ro_int r = 0; r < bc->ncond; r++) {
    const ro_bc_cond *cd = &bc->cond[r];
    const ro_shape *b = cd->at_end ? b1 : b0;
    for (ro_int i = 0; i < bc->ncoef; i++) {
      const double v[4] = {b[i].f, b[i].df, b[i].ddf, b[i].dddf};
      bc->C[r * bc->ncoef + i] = v[cd->order];
    }
    double scale = bc->R;
    for (int j = 0; j < cd->order; j++) scale *= bc->l0;
    bc->d[r] = cd->value * scale;
  }
}

/* Allocate, fill the rows (polynomial of the given degree, or the spline c), factor. */
static ro_status setup(const ro_bc_cond *cond, ro_int ncond, ro_int p, int degree,
                       const ro_curve *c, double R, double l0, ro_bc **out, ro_error *err)
{
  ro_bc *bc = bc_alloc(p, ncond);
  if (!bc) return ro_error_set(err, RO_ERR_NOMEM, "boundary conditions: out of memory");
  bc->ncoef = p;
  bc->ncond = ncond;
  bc->nfree = p - ncond;
  bc->degree = degree;
  bc->R = R;
  bc->l0 = l0;
  memcpy(bc->cond, cond, sizeof(ro_bc_cond) * (size_t)ncond);
  if (c) spline_rows(bc, c);
  else build_rows(bc);
  ro_status st = factor(bc, err);
  if (st != RO_OK) {
    ro_bc_free(bc);
    return st;
  }
  *out = bc;
  return RO_OK;
}

ro_status ro_bc_setup(const ro_bc_cond *cond, ro_int ncond, int degree, double R,
                      double l0, ro_bc **out, ro_error *err)
{
  *out = NULL;
  ro_status st = ro_bc_validate_(cond, ncond, degree, R, l0, err);
  if (st != RO_OK) return st;
  return setup(cond, ncond, degree - 2, degree, NULL, R, l0, out, err);
}

ro_status ro_bc_setup_curve(const ro_bc_cond *cond, ro_int ncond, const ro_curve *c,
                            double R, double l0, ro_bc **out, ro_error *err)
{
  *out = NULL;
  if (c->family == RO_FAM_POLY) return ro_bc_setup(cond, ncond, c->degree, R, l0, out, err);
  if (c->family != RO_FAM_SPLINE)
    return ro_error_set(err, RO_ERR_INPUT, "boundary conditions: family %s has no free "
                        "coefficients (allowed polynomial, spline)", ro_family_name(c->family));
  ro_status st = ro_curve_check_(c, err);
  if (st == RO_OK) st = ro_bc_validate_spline_(cond, ncond, c->nknot, R, l0, err);
  if (st != RO_OK) return st;
  return setup(cond, ncond, c->ncoef, 0, c, R, l0, out, err);
}

void ro_bc_coeffs(const ro_bc *bc, const double *z, double *A)
{
  ro_int p = bc->ncoef;
  for (ro_int i = 0; i < p; i++) {
    double s = bc->Ap[i];
    for (ro_int j = 0; j < bc->nfree; j++) s += bc->N[i + p * j] * z[j];
    A[i] = s;
  }
  refine(bc, A);
}

void ro_bc_project(const ro_bc *bc, const double *A, double *z)
{
  ro_int p = bc->ncoef;
  for (ro_int j = 0; j < bc->nfree; j++) {
    double s = 0.0;
    for (ro_int i = 0; i < p; i++) s += bc->N[i + p * j] * (A[i] - bc->Ap[i]);
    z[j] = s;
  }
}

void ro_bc_residuals(const ro_bc *bc, const double *A, double *res)
{
  for (ro_int r = 0; r < bc->ncond; r++) {
    double ca = ro_dot2_(bc->ncoef, bc->C + r * bc->ncoef, 1, A, 1);
    res[r] = (ca - bc->d[r]) / fmax(1.0, fabs(bc->d[r]));
  }
}
