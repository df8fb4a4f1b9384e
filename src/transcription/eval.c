/* Values of the transcription's NLP: point evaluations, objective, constraints and the
 * Jacobian in the order of pattern.c (docs/collocation.md, "Derivatives"). */
#include "colloc_impl.h"

#include <string.h>

/* Evaluate point q at v into its buffers. */
static int eval_point(ro_colloc *c, const double *v, ro_int q, int jac)
{
  const ro_ocp *o = c->ocp;
  const cpoint *P = &c->pt[q];
  cbuf *B = &c->buf[q];
  const double *u = o->nu ? v + P->uv : NULL;
  int pj = jac && P->pact;
  return o->eval(o->data, P->s, P->side, v + P->xv, u, v, B->f, B->y, jac ? B->fx : NULL,
                 jac && o->nu ? B->fu : NULL, pj ? B->fp : NULL, jac ? B->yx : NULL,
                 jac && o->nu ? B->yu : NULL, pj ? B->yp : NULL);
}

int ro_colloc_eval_points(ro_colloc *c, const double *v, int jac)
{
  if (memcmp(v, c->vcache, sizeof(double) * (size_t)c->nvar) != 0) {
    memcpy(c->vcache, v, sizeof(double) * (size_t)c->nvar);
    c->have_vals = c->have_jac = 0;
  }
  if (jac ? c->have_jac : c->have_vals) return 0;
  for (ro_int q = 0; q < c->npt; q++) {
    int r = eval_point(c, v, q, jac);
    if (r) {
      c->eval_error = r;
      c->have_vals = c->have_jac = 0;
      return r;
    }
  }
  c->have_vals = 1;
  c->have_jac = jac;
  return 0;
}

int ro_colloc_f_cb(void *d, const double *v, int new_x, double *f)
{
  (void)new_x;
  return ro_colloc_obj_value(d, v, f);
}

int ro_colloc_grad_cb(void *d, const double *v, int new_x, double *g)
{
  (void)new_x;
  return ro_colloc_obj_grad(d, v, g);
}

static void g_defects(const ro_colloc *c, const double *v, double *g)
{
  const ro_int nx = c->ocp->nx;
  const scheme_table *t = c->sch;
  for (ro_int k = 0; k < c->nint; k++) {
    const cinterval *I = &c->iv[k];
    for (int r = 0; r < t->ndef; r++) {
      double *gr = g + I->row + r * nx;
      memset(gr, 0, sizeof(double) * (size_t)nx);
      for (int j = 0; j < t->npts; j++) {
        double al = t->alpha[r][j], hb = I->h * t->beta[r][j];
        if (al != 0.0)
          for (ro_int i = 0; i < nx; i++) gr[i] += al * v[I->xv[j] + i];
        if (hb != 0.0 && I->pt[j] >= 0) {
          const double *f = c->buf[I->pt[j]].f;
          for (ro_int i = 0; i < nx; i++) gr[i] += hb * f[i];
        }
      }
    }
  }
}

int ro_colloc_g_cb(void *d, const double *v, int new_x, double *g)
{
  ro_colloc *c = d;
  const ro_ocp *o = c->ocp;
  (void)new_x;
  if (ro_colloc_eval_points(c, v, 0)) return 1;
  g_defects(c, v, g);
  for (ro_int r = 0; r < c->n_path_rows; r++)
    g[c->row_path + r] = c->buf[c->path_pt[r]].y[c->path_out[r]];
  for (ro_int m = 0; c->n_slack_rows && m < c->nq; m++) { /* objective rows */
    ro_int q = c->qpt[m];
    for (int t = 0; t < c->nterm; t++) {
      double sl = c->trows[t] ? v[ro_colloc_obj_var(c, q, t)] : 0.0, y = c->buf[q].y[c->tout[t]];
      for (int r = 0; r < c->trows[t]; r++)
        g[ro_colloc_obj_row(c, m, t, r)] = sl + ro_colloc_obj_row_sign(c, t, r) * y;
    }
  }
  const double *x0 = v + c->node_slot[0], *x1 = v + c->node_slot[c->nnode - 1];
  for (ro_int r = 0; r < o->nlinend; r++) {
    double s = 0.0;
    for (ro_int i = 0; i < o->nx; i++) s += o->E0[r * o->nx + i] * x0[i] + o->E1[r * o->nx + i] * x1[i];
    g[c->row_end + r] = s;
  }
  ro_colloc_wc_values(c, v, g);
  return 0;
}

int ro_colloc_jacs_cb(void *d, ro_int *irow, ro_int *jcol)
{
  ro_colloc *c = d;
  memcpy(irow, c->jrow, sizeof(ro_int) * (size_t)c->nnz_jac);
  memcpy(jcol, c->jcol, sizeof(ro_int) * (size_t)c->nnz_jac);
  return 0;
}

static void jv_defects(const ro_colloc *c, double *val, ro_int *n)
{
  const ro_ocp *o = c->ocp;
  const scheme_table *t = c->sch;
  const ro_int nx = o->nx;
  for (ro_int k = 0; k < c->nint; k++) {
    const cinterval *I = &c->iv[k];
    for (int r = 0; r < t->ndef; r++) {
      for (int j = 0; j < t->npts; j++) {
        int ty = ro_colloc_pat_type(c, I, r, j);
        if (!ty) continue;
        const mpat *mp = &c->dpat[ty];
        double al = t->alpha[r][j], hb = I->h * t->beta[r][j];
        const cbuf *B = (ty & PAT_FX) ? &c->buf[I->pt[j]] : NULL;
        for (ro_int e = 0; e < mp->n; e++) {
          ro_int rr = mp->row[e], cc = mp->col[e];
          val[(*n)++] = (rr == cc ? al : 0.0) + (B ? hb * B->fx[rr + nx * cc] : 0.0);
        }
        if (!(ty & PAT_FX) || o->nu == 0) continue;
        const ro_csc *P = o->pat_fu;
        for (ro_int cc = 0; cc < P->n; cc++)
          for (ro_int e = P->p[cc]; e < P->p[cc + 1]; e++) val[(*n)++] = hb * B->fu[P->i[e] + nx * cc];
      }
      if (!I->pact) continue;
      const ro_csc *P = o->pat_fp;
      for (ro_int cc = 0; cc < P->n; cc++)
        for (ro_int e = P->p[cc]; e < P->p[cc + 1]; e++) {
          double s = 0.0;
          for (int j = 0; j < t->npts; j++) {
            ro_int q = I->pt[j];
            if (q < 0 || t->beta[r][j] == 0.0 || !c->pt[q].pact) continue;
            s += I->h * t->beta[r][j] * c->buf[q].fp[P->i[e] + nx * cc];
          }
          val[(*n)++] = s;
        }
    }
  }
}

static void jv_output_row(const ro_colloc *c, double *val, ro_int *n, ro_int q, ro_int k,
                          double a)
{
  const ro_ocp *o = c->ocp;
  const cbuf *B = &c->buf[q];
  for (ro_int e = c->yx_rows.ptr[k]; e < c->yx_rows.ptr[k + 1]; e++)
    val[(*n)++] = a * B->yx[k + o->ny * c->yx_rows.col[e]];
  for (ro_int e = c->yu_rows.ptr[k]; o->nu && e < c->yu_rows.ptr[k + 1]; e++)
    val[(*n)++] = a * B->yu[k + o->ny * c->yu_rows.col[e]];
  for (ro_int e = c->yp_rows.ptr[k]; c->pt[q].pact && e < c->yp_rows.ptr[k + 1]; e++)
    val[(*n)++] = a * B->yp[k + o->ny * c->yp_rows.col[e]];
}

int ro_colloc_jac_cb(void *d, const double *v, int new_x, double *val)
{
  ro_colloc *c = d;
  const ro_ocp *o = c->ocp;
  (void)new_x;
  if (ro_colloc_eval_points(c, v, 1)) return 1;
  ro_int n = 0;
  jv_defects(c, val, &n);
  for (ro_int r = 0; r < c->n_path_rows; r++)
    jv_output_row(c, val, &n, c->path_pt[r], c->path_out[r], 1.0);
  for (ro_int m = 0; c->n_slack_rows && m < c->nq; m++)
    for (int t = 0; t < c->nterm; t++)
      for (int r = 0; r < c->trows[t]; r++) {
        val[n++] = 1.0;
        jv_output_row(c, val, &n, c->qpt[m], c->tout[t], ro_colloc_obj_row_sign(c, t, r));
      }
  for (ro_int r = 0; r < o->nlinend; r++)
    for (ro_int i = 0; i < o->nx; i++) {
      if (o->E0[r * o->nx + i] != 0.0) val[n++] = o->E0[r * o->nx + i];
      if (o->E1[r * o->nx + i] != 0.0) val[n++] = o->E1[r * o->nx + i];
    }
  ro_colloc_wc_jac(c, v, val, &n);
  return n == c->nnz_jac ? 0 : -1;
}
