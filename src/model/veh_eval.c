/* Evaluation of an element-based vehicle model: each group on the tape, its values and
 * Jacobian rows added into the model's dense blocks, and the exact Hessian of a
 * weighted sum assembled from the groups' local Hessians (docs/vehicle-model.md 9).
 *
 * A group with implicit unknowns (a wheelset's two normal forces N, solved inside the
 * group) computes on the tape over (P, N) and the derivatives are reduced by the
 * implicit function theorem: dN/dP = -R_N^-1 R_P for the residuals R(P, N) = 0, and
 * for the Hessian of L = sum w y: the residuals are weighted by
 * lambda = -R_N^-T L_N and the (P, N) Hessian of L + lambda^T R is projected with
 * Z = [I; dN/dP]. */
#include "veh_build.h"
#include "veh_phys.h"
#include "railopt/alloc.h"

#include <string.h>

void veh_emit_row(veh_ctx *c, int r, ro_ad v)
{
  if (r < 0) return;
  if (!c->touched[r]) {
    c->touched[r] = 1;
    c->row[c->nrow++] = r;
    c->acc[r] = v;
    return;
  }
  c->acc[r] = ro_ad_add(c->T, c->acc[r], v);
}

/* Run group gi at (x, g) in mode; tin[G->n]: the inputs' tangents of a RO_AD_TAN pass
 * (NULL otherwise). */
static int run_group(veh_model *m, int gi, int mode, const double *x, const double *g,
                     const double *tin, veh_ctx *c)
{
  const veh_group *G = &m->grp[gi];
  c->m = m, c->G = G, c->T = m->T, c->err = 0, c->nrow = 0;
  c->acc = m->acc, c->touched = m->touched;
  c->res[0] = c->res[1] = ro_ad_c(0.0);
  if (mode == RO_AD_TAN) ro_ad_begin_tan(m->T, G->n + G->nimp, G->n, tin);
  else ro_ad_begin(m->T, mode, G->n + G->nimp);
  for (int k = 0; k < G->n; k++) {
    int i = G->in[k];
    c->P[k] = ro_ad_in(m->T, i < m->nx ? x[i] : g[i - m->nx], k);
  }
  int contract = m->spec.physics == VP_CONTRACT;
  if (G->kind == VG_BODY) contract ? veh_contract_body_group(c) : veh_body_group(c);
  else if (G->kind == VG_WHEELSET) contract ? veh_contract_wheelset_group(c) : veh_wheelset_group(c);
  else veh_link_group(c);
  for (int k = 0; k < c->nrow; k++) m->touched[c->row[k]] = 0;
  if (m->T->overflow) return -1;
  return c->err;
}

/* dN/dP (nimp x n, row-major) from the residuals' gradients over (P, N). */
static int implicit_step(const veh_ctx *c, double *dN)
{
  const veh_group *G = c->G;
  int n = G->n;
  double r0[RO_AD_MAXN], r1[RO_AD_MAXN];
  if (ro_ad_const(c->res[0]) || ro_ad_const(c->res[1])) return 1;
  ro_ad_grad(c->T, c->res[0], r0), ro_ad_grad(c->T, c->res[1], r1);
  double a = r0[n], b = r0[n + 1], cc = r1[n], d = r1[n + 1], det = a * d - b * cc;
  if (!(det != 0.0) || !isfinite(det)) return 1;
  for (int j = 0; j < n; j++) {
    dN[j] = -(d * r0[j] - b * r1[j]) / det;
    dN[n + j] = -(a * r1[j] - cc * r0[j]) / det;
  }
  return 0;
}

/* Gradient over P of a node, projected through dN/dP when the group is implicit (d0,
 * d1: its two rows padded with zeros to the tape's stride; NULL: not implicit), over the
 * stride in blocks of four; 0 for a constant. */
static int total_grad(const veh_ctx *c, ro_ad a, const double *d0, const double *d1,
                      double *out)
{
  int n = c->G->n, ld = c->T->ld;
  double s;
  const double *g = ro_ad_gptr(c->T, a, &s);
  if (!g) return 0;
  if (!d0) {
    for (int j = 0; j < ld; j += 4) {
      out[j] = s * g[j], out[j + 1] = s * g[j + 1];
      out[j + 2] = s * g[j + 2], out[j + 3] = s * g[j + 3];
    }
    return 1;
  }
  const double a0 = s * g[n], a1 = s * g[n + 1];
  for (int j = 0; j < ld; j += 4) {
    out[j] = s * g[j] + a0 * d0[j] + a1 * d1[j];
    out[j + 1] = s * g[j + 1] + a0 * d0[j + 1] + a1 * d1[j + 1];
    out[j + 2] = s * g[j + 2] + a0 * d0[j + 2] + a1 * d1[j + 2];
    out[j + 3] = s * g[j + 3] + a0 * d0[j + 3] + a1 * d1[j + 3];
  }
  return 1;
}

/* The group's local inputs split by block: local index and global column of the states
 * (into *nsx) and of the samples. */
static void split_inputs(const veh_model *m, const veh_group *G, int *nsx, int *jx, int *cx,
                         int *nsg, int *jg, int *cg)
{
  *nsx = *nsg = 0;
  for (int j = 0; j < G->n; j++) {
    int col = G->in[j];
    if (col < m->nx) jx[*nsx] = j, cx[(*nsx)++] = col;
    else jg[*nsg] = j, cg[(*nsg)++] = col - m->nx;
  }
}

/* Add the group's rows into f, y and the dense Jacobians; nonzero if a Jacobian entry
 * is not finite (x * 0 is NaN exactly for a non-finite x). */
static int scatter(veh_model *m, const veh_ctx *c, const double *dN, double *f, double *y,
                   double *fx, double *fg, double *yx, double *yg)
{
  double gr[RO_AD_MAXN], chk = 0.0, dNp[2][RO_AD_MAXN] = {{0.0}};
  int nsx = 0, nsg = 0, jx[RO_AD_MAXN], cx[RO_AD_MAXN], jg[RO_AD_MAXN], cg[RO_AD_MAXN];
  int n = c->G->n;
  if (!fx && !fg && !yx && !yg) dN = NULL;
  else split_inputs(m, c->G, &nsx, jx, cx, &nsg, jg, cg);
  for (int i = 0; dN && i < 2; i++) memcpy(dNp[i], dN + i * n, sizeof(double) * (size_t)n);
  for (int k = 0; k < c->nrow; k++) {
    int r = c->row[k];
    ro_ad a = c->acc[r];
    int isf = r < m->nx, ro = isf ? r : r - m->nx;
    if (isf && f) f[ro] += a.v;
    if (!isf && y) y[ro] += a.v;
    double *J1 = isf ? fx : yx, *J2 = isf ? fg : yg;
    size_t ld = (size_t)(isf ? m->nx : m->ny);
    if ((!J1 && !J2) || !total_grad(c, a, dN ? dNp[0] : NULL, dNp[1], gr)) continue;
    for (int q = 0; J1 && q < nsx; q++)
      J1[ro + ld * cx[q]] += gr[jx[q]], chk += gr[jx[q]] * 0.0;
    for (int q = 0; J2 && q < nsg; q++)
      J2[ro + ld * cg[q]] += gr[jg[q]], chk += gr[jg[q]] * 0.0;
  }
  return isnan(chk);
}

static void zero(double *a, size_t n)
{
  if (a) memset(a, 0, sizeof(double) * n);
}

int veh_eval_raw(veh_model *m, const double *x, const double *g, double *f, double *y,
                 double *fx, double *fg, double *yx, double *yg)
{
  size_t nx = (size_t)m->nx, ny = (size_t)m->ny, ng = (size_t)m->ng;
  zero(f, nx), zero(y, ny), zero(fx, nx * nx), zero(fg, nx * ng), zero(yx, ny * nx);
  zero(yg, ny * ng);
  int mode = (fx || fg || yx || yg) ? RO_AD_GRAD : RO_AD_VAL;
  veh_ctx c;
  double dN[2 * RO_AD_MAXN];
  for (int gi = 0; gi < m->ngroup; gi++) {
    int rc = run_group(m, gi, mode, x, g, NULL, &c);
    if (rc) return rc;
    int imp = m->grp[gi].nimp > 0 && mode != RO_AD_VAL;
    if (imp && implicit_step(&c, dN)) return 1;
    if (scatter(m, &c, imp ? dN : NULL, f, y, fx, fg, yx, yg)) return 1;
  }
  return 0;
}

/* ---- tangents: dy/ds along the trajectory (docs/vehicle-model.md 9) ---------------- */

/* dN/ds of an implicit group's unknowns from its residuals' tangents (entry 0: along
 * the direction, 1 + a: with respect to N_a): dN/ds = -R_N^-1 dR/ds. */
static int tan_implicit(const veh_ctx *c, double dN[2])
{
  double r0[RO_AD_TAN_LD], r1[RO_AD_TAN_LD];
  if (ro_ad_const(c->res[0]) || ro_ad_const(c->res[1])) return 1;
  ro_ad_grad(c->T, c->res[0], r0), ro_ad_grad(c->T, c->res[1], r1);
  double det = r0[1] * r1[2] - r0[2] * r1[1];
  if (!(det != 0.0) || !isfinite(det)) return 1;
  dN[0] = -(r1[2] * r0[0] - r0[2] * r1[0]) / det;
  dN[1] = -(r0[1] * r1[0] - r1[1] * r0[0]) / det;
  return 0;
}

/* Add the group's rows into f and y and the outputs' tangents into yd (dN: the implicit
 * unknowns' tangents, NULL: none). */
static void tan_scatter(veh_model *m, const veh_ctx *c, const double *dN, double *f,
                        double *y, double *yd)
{
  for (int k = 0; k < c->nrow; k++) {
    int r = c->row[k];
    ro_ad a = c->acc[r];
    if (r < m->nx) {
      if (f) f[r] += a.v;
      continue;
    }
    if (y) y[r - m->nx] += a.v;
    double s;
    const double *t = ro_ad_gptr(c->T, a, &s);
    if (t) yd[r - m->nx] += s * (dN ? t[0] + t[1] * dN[0] + t[2] * dN[1] : t[0]);
  }
}

int veh_dyds_raw(veh_model *m, const double *x, const double *g, const double *xd,
                 const double *dg, double *f, double *y, double *yd)
{
  zero(f, (size_t)m->nx), zero(y, (size_t)m->ny), zero(yd, (size_t)m->ny);
  veh_ctx c;
  double tin[RO_AD_MAXN], dN[2];
  for (int gi = 0; gi < m->ngroup; gi++) {
    const veh_group *G = &m->grp[gi];
    for (int k = 0; k < G->n; k++) {
      int i = G->in[k];
      tin[k] = i < m->nx ? xd[i] : dg[i - m->nx];
    }
    int rc = run_group(m, gi, RO_AD_TAN, x, g, tin, &c);
    if (rc) return rc;
    int imp = G->nimp > 0;
    if (imp && tan_implicit(&c, dN)) return 1;
    tan_scatter(m, &c, imp ? dN : NULL, f, y, yd);
  }
  return 0;
}

/* Project the (n + k)-dimensional packed Hessian Hf onto P: Z^T Hf Z, Z = [I; dN]:
 * H_ij = Hf_ij + sum_a (u_a,i dN_a,j + dN_a,i u_a,j) + sum_b w_b,i dN_b,j with the cross
 * blocks u_a,i = Hf(i, n + a) and w_b,i = sum_a dN_a,i Hf(n + a, n + b), k <= 2. */
static void project(int n, int k, const double *Hf, const double *dN, double *H)
{
  double u[2][RO_AD_MAXN], w[2][RO_AD_MAXN];
  for (int a = 0; a < k; a++) {
    const double *row = Hf + (n + a) * (n + a + 1) / 2;
    for (int i = 0; i < n; i++) u[a][i] = row[i];
  }
  for (int b = 0; b < k; b++)
    for (int i = 0; i < n; i++) {
      double s = 0.0;
      for (int a = 0; a < k; a++) {
        int r = n + (a > b ? a : b), c = n + (a > b ? b : a);
        s += dN[a * n + i] * Hf[r * (r + 1) / 2 + c];
      }
      w[b][i] = s;
    }
  for (int i = 0; i < n; i++) {
    const double *hi = Hf + i * (i + 1) / 2;
    double *o = H + i * (i + 1) / 2;
    for (int j = 0; j <= i; j++) {
      double s = hi[j];
      for (int a = 0; a < k; a++)
        s += u[a][i] * dN[a * n + j] + dN[a * n + i] * u[a][j] + w[a][i] * dN[a * n + j];
      o[j] = s;
    }
  }
}

/* Seeds: the weight of each row (wf / v for the states' rows), and lambda for the
 * residuals of an implicit group. */
static void seed(veh_model *m, veh_ctx *c, const double *wf, const double *wy, const double *dN)
{
  int n = c->G->n;
  double LN[2] = {0.0, 0.0};
  for (int k = 0; k < c->nrow; k++) {
    int r = c->row[k];
    double w = r < m->nx ? (wf ? wf[r] / m->v : 0.0) : (wy ? wy[r - m->nx] : 0.0);
    if (w == 0.0) continue;
    ro_ad_seed(c->T, c->acc[r], w);
    for (int i = 0; dN && i < c->G->nimp; i++) LN[i] += w * ro_ad_dj(c->T, c->acc[r], n + i);
  }
  if (!dN) return;
  /* lambda = -R_N^-T L_N */
  double a = ro_ad_dj(c->T, c->res[0], n), b = ro_ad_dj(c->T, c->res[0], n + 1);
  double cc = ro_ad_dj(c->T, c->res[1], n), d = ro_ad_dj(c->T, c->res[1], n + 1);
  double det = a * d - b * cc;
  double l0 = -(d * LN[0] - cc * LN[1]) / det, l1 = -(a * LN[1] - b * LN[0]) / det;
  ro_ad_seed(c->T, c->res[0], l0);
  ro_ad_seed(c->T, c->res[1], l1);
}

int veh_hess_raw(veh_model *m, const double *x, const double *g, const double *wf,
                 const double *wy, double *H)
{
  int nnz = m->pat[4]->p[m->pat[4]->n];
  memset(H, 0, sizeof(double) * (size_t)nnz);
  veh_ctx c;
  double dN[2 * RO_AD_MAXN];
  int npk = (RO_AD_MAXN + 2) * (RO_AD_MAXN + 3) / 2;
  double *Hf = m->H, *Hp = m->H + npk;
  for (int gi = 0; gi < m->ngroup; gi++) {
    const veh_group *G = &m->grp[gi];
    int rc = run_group(m, gi, RO_AD_HESS, x, g, NULL, &c);
    if (rc) return rc;
    int imp = G->nimp > 0;
    if (imp && implicit_step(&c, dN)) return 1;
    seed(m, &c, wf, wy, imp ? dN : NULL);
    int N = G->n + G->nimp;
    memset(Hf, 0, sizeof(double) * (size_t)(N * (N + 1) / 2));
    ro_ad_hessian(m->T, Hf);
    const double *Hl = Hf;
    if (imp) project(G->n, G->nimp, Hf, dN, Hp), Hl = Hp;
    for (int p = 0; p < G->n * (G->n + 1) / 2; p++)
      if (Hl[p] != 0.0) H[G->hmap[p]] += Hl[p];
  }
  return 0;
}

int veh_tape_need(veh_model *m)
{
  double *z = ro_calloc((size_t)(m->nx + m->ng + 1), sizeof(double));
  if (!z) return VEH_NOMEM;
  veh_probe_point(m, 7, z, z + m->nx);
  veh_ctx c;
  int need = 0, rc = 0;
  for (int gi = 0; gi < m->ngroup && rc != -1; gi++) {
    rc = run_group(m, gi, RO_AD_HESS, z, z + m->nx, NULL, &c);
    /* nodes and aliases share the capacity */
    if (m->T->len > need) need = m->T->len;
    if (m->T->nal > need) need = m->T->nal;
  }
  ro_free(z);
  return rc == -1 ? -1 : need;
}

/* Debug: run one group (tests and benchmarks). */
int veh_debug_group(veh_model *m, int gi, int mode, const double *x, const double *g)
{
  veh_ctx c;
  return run_group(m, gi, mode, x, g, NULL, &c);
}
