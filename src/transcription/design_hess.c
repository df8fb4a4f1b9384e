/* Second derivatives of the design OCP (docs/collocation.md section 7.3).
 *
 * The Lagrangian of one point is L(x, z) = wf^T f(x, g(z)) + wy^T y(x, g(z)) plus the
 * weighted geometry outputs at s.  With M the model's Hessian over v = (x, g) (its
 * second-order callback, or ro_model_hess_diff when it has none) and G = dg/dz:
 *   H_xx = M_xx,   H_zx = G^T M_gx,
 *   H_zz = G^T M_gg G + sum_q (dL/dg_q) d2 g_q / dz2 + sum_k wy_k d2 geo_k / dz2,
 * where only the cant samples phi_t, phi_t', phi_t'' (on the transition) and the outputs
 * phi, dphi are nonlinear in A (ro_route_cant_d2A, section 7.4); d2/dz2 = N^T d2/dA2 N.
 * V = (x, z) for the OCP, lower triangle; its pattern is built once from the model's. */
#include "design_impl.h"
#include "railopt/alloc.h"

#include <string.h>

/* 1 for every state column with some sample row in the model's pattern. */
static void mark_gx(design *D)
{
  const ro_csc *M = D->mpat;
  for (ro_int j = 0; j < D->m->nx; j++) {
    D->gx_col[j] = 0;
    for (ro_int e = M->p[j]; e < M->p[j + 1]; e++) D->gx_col[j] |= M->i[e] >= D->m->nx;
  }
}

/* pat_hess over V = (x, z): column j < nx holds the model's state rows, then every z row
 * when the model couples a sample to x_j; column nx + c the z rows c..nz-1. */
static ro_csc *hess_pattern(const design *D)
{
  const ro_csc *M = D->mpat;
  const ro_int nx = D->m->nx, nz = D->nz;
  ro_int n = nz * (nz + 1) / 2;
  for (ro_int j = 0; j < nx; j++) {
    for (ro_int e = M->p[j]; e < M->p[j + 1]; e++) n += M->i[e] < nx;
    n += D->gx_col[j] ? nz : 0;
  }
  ro_csc *P = ro_csc_alloc(nx + nz, nx + nz, n, 0);
  if (!P) return NULL;
  n = 0;
  for (ro_int j = 0; j < nx + nz; j++) {
    P->p[j] = n;
    for (ro_int e = j < nx ? M->p[j] : 0; j < nx && e < M->p[j + 1]; e++)
      if (M->i[e] < nx) P->i[n++] = M->i[e];
    ro_int first = j < nx ? (D->gx_col[j] ? 0 : nz) : j - nx;
    for (ro_int c = first; c < nz; c++) P->i[n++] = nx + c;
  }
  P->p[nx + nz] = n;
  return P;
}

static int hess(void *d, double s, int side, const double *x, const double *u,
                const double *p, const double *wf, const double *wy, int with_p, double *H);

void ro_design_hess_free(design *D)
{
  ro_model_hdiff_free(D->hd);
  ro_free(D->Hm);
  D->hd = NULL, D->Hm = NULL;
}

ro_status ro_design_hess_setup(ro_ocp *o, design *D, ro_error *err)
{
  const ro_model *m = D->m;
  if (m->hess && m->pat_hess) {
    D->mhess = m->hess, D->mhdata = m->data, D->mpat = m->pat_hess;
  } else {
    ro_status st = ro_model_hdiff_create(m, &D->hd, err);
    if (st != RO_OK) return st;
    D->mhess = ro_model_hess_diff, D->mhdata = D->hd, D->mpat = ro_model_hdiff_pattern(D->hd);
    o->hess_by_differences = 1;
  }
  ro_int nh = D->mpat->p[D->mpat->n];
  D->Hm = ro_malloc(sizeof(double) * (size_t)(nh + D->ng * D->nz + D->nz * m->nx + m->nx + 1));
  if (!D->Hm) return ro_error_set(err, RO_ERR_NOMEM, "design: out of memory (Hessian)");
  D->T = D->Hm + nh;
  D->Hzx = D->T + D->ng * D->nz;
  D->gx_col = (unsigned char *)(D->Hzx + D->nz * m->nx);
  mark_gx(D);
  o->pat_hess = hess_pattern(D);
  if (!o->pat_hess) return ro_error_set(err, RO_ERR_NOMEM, "design: out of memory (Hessian)");
  o->hess = hess;
  return RO_OK;
}

/* H_zx = G^T M_gx over the model's (sample, state) entries. */
static void zx_block(design *D)
{
  const ro_csc *M = D->mpat;
  const ro_int nx = D->m->nx, nz = D->nz, ng = D->ng;
  memset(D->Hzx, 0, sizeof(double) * (size_t)(nz * nx));
  for (ro_int j = 0; j < nx; j++)
    for (ro_int e = M->p[j]; e < M->p[j + 1]; e++) {
      ro_int a = M->i[e] - nx;
      for (ro_int c = 0; a >= 0 && c < nz; c++) D->Hzx[c + nz * j] += D->Hm[e] * D->G[a + ng * c];
    }
}

/* H_zz = G^T M_gg G (lower triangle) through T = M_gg G, M_gg stored as a lower
 * triangle. */
static void zz_block(design *D)
{
  const ro_csc *M = D->mpat;
  const ro_int nx = D->m->nx, nz = D->nz, ng = D->ng;
  const double *G = D->G;
  memset(D->T, 0, sizeof(double) * (size_t)(ng * nz));
  for (ro_int b = 0; b < ng; b++)
    for (ro_int e = M->p[nx + b]; e < M->p[nx + b + 1]; e++) {
      ro_int a = M->i[e] - nx;
      double h = D->Hm[e];
      for (ro_int c = 0; c < nz; c++) D->T[a + ng * c] += h * G[b + ng * c];
      for (ro_int c = 0; a != b && c < nz; c++) D->T[b + ng * c] += h * G[a + ng * c];
    }
  for (ro_int d = 0; d < nz; d++)
    for (ro_int c = d; c < nz; c++) {
      double s = 0.0;
      for (ro_int a = 0; a < ng; a++) s += G[a + ng * c] * D->T[a + ng * d];
      D->Hzz[c + nz * d] = s;
    }
}

/* H_zz += N^T HA N. */
static void add_nt_ha_n(design *D)
{
  const ro_int nA = D->nA, nz = D->nz;
  const double *N = D->bc->N;
  double t[RO_MAX_COEF * RO_MAX_COEF]; /* HA N */
  for (ro_int d = 0; d < nz; d++)
    for (ro_int i = 0; i < nA; i++) {
      double s = 0.0;
      for (ro_int k = 0; k < nA; k++) s += D->HA[i + nA * k] * N[k + nA * d];
      t[i + nA * d] = s;
    }
  for (ro_int d = 0; d < nz; d++)
    for (ro_int c = d; c < nz; c++) {
      double s = 0.0;
      for (ro_int i = 0; i < nA; i++) s += N[i + nA * c] * t[i + nA * d];
      D->Hzz[c + nz * d] += s;
    }
}

/* The curvature of the samples and outputs in A (section 7.4): sum_q (dL/dg_q) d2 g_q/dA2
 * over the cant samples of positions on the transition (dL/dg from the model's first
 * derivatives, one more evaluation) and the outputs phi, dphi at s; into H_zz. */
static int cant_curvature(design *D, double s, int side, const double *x, const double *wf,
                          const double *wy)
{
  const ro_model *m = D->m;
  int on = 0, added = 0;
  for (ro_int j = 0; j < m->npos; j++) on |= D->piece[j] == 1;
  memset(D->HA, 0, sizeof(double) * (size_t)(D->nA * D->nA));
  if (on) {
    int r = m->eval(m->data, s, x, D->g, NULL, NULL, NULL, D->fg, NULL, D->yg);
    if (r) return r;
  }
  for (ro_int j = 0; j < m->npos; j++) {
    if (D->piece[j] != 1) continue;
    ro_int q = j * RO_GS_N;
    double w[3] = {ro_design_sample_grad(D, wf, wy, q + RO_GS_PHI),
                   ro_design_sample_grad(D, wf, wy, q + RO_GS_DPHI),
                   ro_design_sample_grad(D, wf, wy, q + RO_GS_DDPHI)};
    added |= ro_route_cant_d2A(&D->route, s + m->offsets[j], side, w, D->HA);
  }
  double wo[3] = {wy[D->nym + RO_DG_PHI], wy[D->nym + RO_DG_DPHI], 0.0};
  if (wo[0] != 0.0 || wo[1] != 0.0) added |= ro_route_cant_d2A(&D->route, s, side, wo, D->HA);
  if (added) add_nt_ha_n(D);
  return 0;
}

/* Values in the order of hess_pattern(); the z entries only when with_z. */
static void write_values(const design *D, int with_z, double *H)
{
  const ro_csc *M = D->mpat;
  const ro_int nx = D->m->nx, nz = D->nz;
  ro_int n = 0;
  for (ro_int j = 0; j < nx; j++) {
    for (ro_int e = M->p[j]; e < M->p[j + 1]; e++)
      if (M->i[e] < nx) H[n++] = D->Hm[e];
    for (ro_int c = 0; D->gx_col[j] && c < nz; c++) H[n++] = with_z ? D->Hzx[c + nz * j] : 0.0;
  }
  for (ro_int d = 0; d < nz; d++)
    for (ro_int c = d; c < nz; c++) H[n++] = with_z ? D->Hzz[c + nz * d] : 0.0;
}

static int hess(void *d, double s, int side, const double *x, const double *u,
                const double *p, const double *wf, const double *wy, int with_p, double *H)
{
  design *D = d;
  (void)u;
  ro_design_set_z(D, p);
  int with_z = with_p && D->nz > 0;
  ro_design_samples(D, s, side, with_z);
  int r = D->mhess(D->mhdata, s, x, D->g, wf, wy, D->Hm);
  if (r) return r;
  if (with_z) {
    zx_block(D);
    zz_block(D);
    if ((r = cant_curvature(D, s, side, x, wf, wy))) return r;
  }
  write_values(D, with_z, H);
  return 0;
}
