/* Jacobian and Hessian triplet structures of a transcription, built once
 * (docs/collocation.md sections 6 and 7.2).  eval.c and hess.c fill values in exactly
 * the order written here. */
#include "colloc_impl.h"
#include "railopt/alloc.h"

#include <string.h>

int ro_colloc_pat_type(const ro_colloc *c, const cinterval *I, int r, int j)
{
  int t = PAT_NONE;
  if (c->sch->alpha[r][j] != 0.0) t |= PAT_DIAG;
  if (c->sch->beta[r][j] != 0.0 && I->pt[j] >= 0) t |= PAT_FX;
  return t;
}

/* Merged pattern of alpha I (+) beta fx for one type. */
static int build_mpat(mpat *mp, const ro_csc *fx, int type)
{
  ro_int nx = fx->n, cap = fx->p[nx] + nx;
  mp->row = ro_malloc(sizeof(ro_int) * (size_t)(cap + 1));
  mp->col = ro_malloc(sizeof(ro_int) * (size_t)(cap + 1));
  mp->n = 0;
  if (!mp->row || !mp->col) return 0;
  for (ro_int cc = 0; cc < nx; cc++) {
    int diag_done = !(type & PAT_DIAG);
    for (ro_int k = fx->p[cc]; (type & PAT_FX) && k < fx->p[cc + 1]; k++) {
      ro_int r = fx->i[k];
      if (!diag_done && r > cc) { /* diagonal goes in row order */
        mp->row[mp->n] = cc, mp->col[mp->n++] = cc;
        diag_done = 1;
      }
      if (r == cc) diag_done = 1;
      mp->row[mp->n] = r, mp->col[mp->n++] = cc;
    }
    if (!diag_done) mp->row[mp->n] = cc, mp->col[mp->n++] = cc;
  }
  return 1;
}

/* Row-wise view of a CSC pattern. */
static int build_csr(csr *out, const ro_csc *A)
{
  out->ptr = ro_calloc((size_t)A->m + 1, sizeof(ro_int));
  out->col = ro_malloc(sizeof(ro_int) * (size_t)(A->p[A->n] + 1));
  if (!out->ptr || !out->col) return 0;
  for (ro_int k = 0; k < A->p[A->n]; k++) out->ptr[A->i[k] + 1]++;
  for (ro_int r = 0; r < A->m; r++) out->ptr[r + 1] += out->ptr[r];
  ro_int *next = ro_malloc(sizeof(ro_int) * (size_t)(A->m + 1));
  if (!next) return 0;
  memcpy(next, out->ptr, sizeof(ro_int) * (size_t)A->m);
  for (ro_int cc = 0; cc < A->n; cc++)
    for (ro_int k = A->p[cc]; k < A->p[cc + 1]; k++) out->col[next[A->i[k]]++] = cc;
  ro_free(next);
  return 1;
}

/* Append (r, c) to the Jacobian structure, or only count when jrow is NULL. */
static void put(ro_colloc *c, ro_int *n, ro_int r, ro_int col)
{
  if (c->jrow) c->jrow[*n] = r, c->jcol[*n] = col;
  (*n)++;
}

static void jac_defects(ro_colloc *c, ro_int *n)
{
  const ro_ocp *o = c->ocp;
  const scheme_table *t = c->sch;
  for (ro_int k = 0; k < c->nint; k++) {
    const cinterval *I = &c->iv[k];
    for (int r = 0; r < t->ndef; r++) {
      ro_int row0 = I->row + r * o->nx;
      for (int j = 0; j < t->npts; j++) {
        int ty = ro_colloc_pat_type(c, I, r, j);
        const mpat *mp = &c->dpat[ty];
        for (ro_int e = 0; ty && e < mp->n; e++) put(c, n, row0 + mp->row[e], I->xv[j] + mp->col[e]);
        if (!(ty & PAT_FX) || o->nu == 0) continue;
        const ro_csc *P = o->pat_fu;
        ro_int uv = c->pt[I->pt[j]].uv;
        for (ro_int cc = 0; cc < P->n; cc++)
          for (ro_int e = P->p[cc]; e < P->p[cc + 1]; e++) put(c, n, row0 + P->i[e], uv + cc);
      }
      if (!I->pact) continue;
      const ro_csc *P = o->pat_fp;
      for (ro_int cc = 0; cc < P->n; cc++)
        for (ro_int e = P->p[cc]; e < P->p[cc + 1]; e++) put(c, n, row0 + P->i[e], cc);
    }
  }
}

/* Columns of output k at point q (states, controls, parameters). */
static void jac_output_row(ro_colloc *c, ro_int *n, ro_int row, ro_int q, ro_int k)
{
  const cpoint *P = &c->pt[q];
  for (ro_int e = c->yx_rows.ptr[k]; e < c->yx_rows.ptr[k + 1]; e++)
    put(c, n, row, P->xv + c->yx_rows.col[e]);
  for (ro_int e = c->yu_rows.ptr[k]; c->ocp->nu && e < c->yu_rows.ptr[k + 1]; e++)
    put(c, n, row, P->uv + c->yu_rows.col[e]);
  for (ro_int e = c->yp_rows.ptr[k]; P->pact && e < c->yp_rows.ptr[k + 1]; e++)
    put(c, n, row, c->yp_rows.col[e]);
}

static void jac_rest(ro_colloc *c, ro_int *n)
{
  const ro_ocp *o = c->ocp;
  for (ro_int r = 0; r < c->n_path_rows; r++)
    jac_output_row(c, n, c->row_path + r, c->path_pt[r], c->path_out[r]);
  for (ro_int m = 0; c->n_slack_rows && m < c->nq; m++) {
    ro_int q = c->qpt[m];
    for (int t = 0; t < c->nterm; t++)
      for (int r = 0; r < c->trows[t]; r++) {
        ro_int row = ro_colloc_obj_row(c, m, t, r);
        put(c, n, row, ro_colloc_obj_var(c, q, t));
        jac_output_row(c, n, row, q, c->tout[t]);
      }
  }
  for (ro_int r = 0; r < o->nlinend; r++)
    for (ro_int i = 0; i < o->nx; i++) {
      if (o->E0[r * o->nx + i] != 0.0) put(c, n, c->row_end + r, c->node_slot[0] + i);
      if (o->E1[r * o->nx + i] != 0.0) put(c, n, c->row_end + r, c->node_slot[c->nnode - 1] + i);
    }
  for (int t = 0; t < c->n_wc_rows; t++) /* the worst case's rows (worst.c) */
    for (ro_int e = c->wc_ptr[t]; e < c->wc_ptr[t + 1]; e++) put(c, n, c->row_wc + t, c->wc_col[e]);
}

/* NLP variable of entry a of a point's V = (x, u, p); parameters come first in v. */
static ro_int var_of(const ro_ocp *o, const cpoint *P, ro_int a)
{
  ro_int nxu = o->nx + o->nu;
  return a < o->nx ? P->xv + a : a < nxu ? P->uv + (a - o->nx) : a - nxu;
}

/* Append the lower-triangle triplet of local entry e of point P (or only count). */
static void hput(ro_colloc *c, ro_int *n, const cpoint *P, ro_int e)
{
  ro_int va = var_of(c->ocp, P, c->hp.row[e]), vb = var_of(c->ocp, P, c->hp.col[e]);
  if (c->hrow) c->hrow[*n] = va > vb ? va : vb, c->hcol[*n] = va > vb ? vb : va;
  (*n)++;
}

/* Hessian: per point its (x, u) entries and, where p is active, its p x (x, u) entries;
 * then the shared p x p block (docs/collocation.md 7.2). */
static ro_int hess_walk(ro_colloc *c)
{
  const hpat *hp = &c->hp;
  ro_int n = 0, nxp = hp->n_xu + hp->n_xp;
  for (ro_int q = 0; q < c->npt; q++) {
    const cpoint *P = &c->pt[q];
    for (ro_int e = 0; e < (P->pact ? nxp : hp->n_xu); e++) hput(c, &n, P, e);
  }
  c->hess_pp = n;
  for (ro_int e = nxp; e < hp->n; e++) hput(c, &n, &c->pt[0], e);
  n = ro_colloc_obj_hess_walk(c, n); /* the objective's own block (obj_hess.c) */
  n = ro_colloc_comp_hess_walk(c, n); /* the composite rows' (composite.c) */
  return ro_colloc_term_hess_walk(c, n); /* the terminal cost's (terminal.c) */
}

/* Mark the entries a point computes in the nv x nv lower mask: every one for
 * differences, else the OCP's pattern (checked) and the Gauss-Newton pairs. */
static ro_status hess_mask(const ro_colloc *c, ro_int *idx, ro_error *err)
{
  const ro_ocp *o = c->ocp;
  const ro_int nv = c->hp.nv;
  const ro_csc *H = o->pat_hess;
  for (ro_int j = 0; j < nv; j++)
    for (ro_int i = j; i < nv; i++) idx[i + nv * j] = c->hess_ocp ? -1 : 0;
  for (ro_int j = 0; c->hess_ocp && j < nv; j++)
    for (ro_int e = H->p[j]; e < H->p[j + 1]; e++) {
      if (H->i[e] < j || H->i[e] >= nv)
        return ro_error_set(err, RO_ERR_INPUT, "collocation: %s: pat_hess entry (%d, %d) is not in "
                            "the lower triangle of %d x %d", o->name, H->i[e], j, nv, nv);
      idx[H->i[e] + nv * j] = 0;
    }
  for (ro_int t = 0; t < c->hp.ngn; t++) idx[c->hp.gn_row[t] + nv * c->hp.gn_col[t]] = 0;
  return RO_OK;
}

/* Number the marked entries block by block: (x,u) x (x,u), p x (x,u), p x p. */
static void hess_number(ro_colloc *c, ro_int *idx)
{
  hpat *hp = &c->hp;
  const ro_int nv = hp->nv, nxu = c->ocp->nx + c->ocp->nu;
  ro_int n = 0;
  for (int blk = 0; blk < 3; blk++) {
    for (ro_int j = 0; j < nv; j++)
      for (ro_int i = j; i < nv; i++) {
        int b = i < nxu ? 0 : j < nxu ? 1 : 2;
        if (b != blk || idx[i + nv * j] < 0) continue;
        if (hp->row) hp->row[n] = i, hp->col[n] = j;
        idx[i + nv * j] = n++;
      }
    if (blk == 0) hp->n_xu = n;
    if (blk == 1) hp->n_xp = n - hp->n_xu;
  }
  hp->n = n;
}

/* Gauss-Newton pairs of the mean-square terms: per term its output's Jacobian pattern
 * over V, every pair i >= j (only counted when gn_row is NULL). */
static void gn_pairs(ro_colloc *c)
{
  const ro_ocp *o = c->ocp;
  hpat *hp = &c->hp;
  ro_int nx = o->nx, nxu = nx + o->nu, t = 0;
  ro_int *vars = hp->gn_pos; /* borrowed as scratch until the positions are known */
  const csr *rows[3] = {&c->yx_rows, &c->yu_rows, &c->yp_rows};
  ro_int off[3] = {0, nx, nxu};
  for (int term = 0; term < c->nterm; term++) {
    ro_int k = c->tout[term], nz = 0;
    hp->gn_start[term] = t;
    if (c->tkind[term] != RO_OBJ_MEAN_SQUARE) continue;
    for (int b = 0; b < 3; b++)
      for (ro_int e = rows[b]->ptr[k]; (b != 1 || o->nu) && e < rows[b]->ptr[k + 1]; e++, nz++)
        if (hp->gn_row) vars[nz] = off[b] + rows[b]->col[e];
    for (ro_int a = 0; a < nz; a++)
      for (ro_int b = 0; b <= a; b++, t++)
        if (hp->gn_row) {
          ro_int i = vars[a], j = vars[b];
          hp->gn_row[t] = i > j ? i : j, hp->gn_col[t] = i > j ? j : i;
        }
  }
  hp->gn_start[c->nterm] = t;
  hp->ngn = t;
}

void ro_colloc_hess_pattern_free(ro_colloc *c)
{
  hpat *hp = &c->hp;
  ro_free(hp->row), ro_free(hp->ocp_pos), ro_free(hp->gn_row);
  ro_free(c->hrow), ro_free(c->hcol);
  memset(hp, 0, sizeof *hp);
  c->hrow = c->hcol = NULL;
  c->nnz_hess = c->hess_pp = c->nlp.nnz_hess = 0; /* no exact Hessian until rebuilt */
}

/* The point entries (hp) from the mask idx[nv * nv]. */
static ro_status hess_local(ro_colloc *c, ro_int *idx, ro_error *err)
{
  hpat *hp = &c->hp;
  const ro_csc *H = c->ocp->pat_hess;
  ro_int nh = c->hess_ocp ? H->p[hp->nv] : 0;
  gn_pairs(c); /* count */
  hp->gn_row = ro_malloc(sizeof(ro_int) * (size_t)(3 * hp->ngn + hp->nv + 1));
  hp->ocp_pos = ro_malloc(sizeof(ro_int) * (size_t)(nh + 1));
  if (!hp->gn_row || !hp->ocp_pos) return RO_ERR_NOMEM;
  hp->gn_col = hp->gn_row + hp->ngn, hp->gn_pos = hp->gn_col + hp->ngn;
  gn_pairs(c);
  ro_status st = hess_mask(c, idx, err);
  if (st != RO_OK) return st;
  hess_number(c, idx); /* count */
  hp->row = ro_malloc(sizeof(ro_int) * (size_t)(2 * hp->n + 1));
  if (!hp->row) return RO_ERR_NOMEM;
  hp->col = hp->row + hp->n;
  hess_mask(c, idx, err);
  hess_number(c, idx);
  for (ro_int j = 0; j < hp->nv && nh; j++)
    for (ro_int e = H->p[j]; e < H->p[j + 1]; e++) hp->ocp_pos[e] = idx[H->i[e] + hp->nv * j];
  for (ro_int t = 0; t < hp->ngn; t++) hp->gn_pos[t] = idx[hp->gn_row[t] + hp->nv * hp->gn_col[t]];
  return RO_OK;
}

ro_status ro_colloc_hess_pattern(ro_colloc *c, ro_error *err)
{
  const ro_ocp *o = c->ocp;
  ro_colloc_hess_pattern_free(c);
  c->hp.nv = o->nx + o->nu + o->np;
  ro_int *idx = ro_malloc(sizeof(ro_int) * (size_t)(c->hp.nv * c->hp.nv + 1));
  ro_status st = idx ? hess_local(c, idx, err) : RO_ERR_NOMEM;
  ro_free(idx);
  if (st == RO_OK) {
    c->nnz_hess = hess_walk(c);
    c->hrow = ro_malloc(sizeof(ro_int) * (size_t)(c->nnz_hess + 1));
    c->hcol = ro_malloc(sizeof(ro_int) * (size_t)(c->nnz_hess + 1));
    if (!c->hrow || !c->hcol) st = RO_ERR_NOMEM;
  }
  if (st == RO_ERR_NOMEM)
    return ro_error_set(err, st, "collocation: out of memory (%d Hessian entries)", c->nnz_hess);
  if (st != RO_OK) return st;
  hess_walk(c);
  c->nlp.nnz_hess = c->nnz_hess;
  return RO_OK;
}

ro_status ro_colloc_patterns(ro_colloc *c, ro_error *err)
{
  const ro_ocp *o = c->ocp;
  int ok = 1;
  for (int ty = PAT_DIAG; ty <= PAT_BOTH; ty++) ok &= build_mpat(&c->dpat[ty], o->pat_fx, ty);
  ok = ok && build_csr(&c->yx_rows, o->pat_yx) && build_csr(&c->yu_rows, o->pat_yu) &&
       build_csr(&c->yp_rows, o->pat_yp);
  if (!ok) return ro_error_set(err, RO_ERR_NOMEM, "collocation: out of memory (patterns)");
  ro_status st = ro_colloc_wc_pattern(c, err); /* the worst case's rows (worst.c) */
  if (st != RO_OK) return st;
  ro_int n = 0;
  jac_defects(c, &n);
  jac_rest(c, &n);
  c->nnz_jac = n;
  c->jrow = ro_malloc(sizeof(ro_int) * (size_t)(n + 1));
  c->jcol = ro_malloc(sizeof(ro_int) * (size_t)(n + 1));
  if (!c->jrow || !c->jcol) return ro_error_set(err, RO_ERR_NOMEM, "collocation: out of memory (%d Jacobian entries)", n);
  n = 0;
  jac_defects(c, &n);
  jac_rest(c, &n);
  return ro_colloc_hess_pattern(c, err);
}
