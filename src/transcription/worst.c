/* The worst case of the objective terms (docs/collocation.md section 5.7): the epigraph
 *
 *   min zeta   subject to   w_t J_t(v) - zeta <= 0,   t = 1 .. nterm,
 *
 * zeta one more NLP variable, each term's w_t J_t (its slacks, tau or eta, or its outputs
 * at the objective points) an NLP constraint function.  Row t's columns are the union of
 * the variables its gradient touches (structurally) and zeta; its values are the dense
 * gradient (objective.c) gathered there.  With composite rows (composite.c, section 5.8)
 * the same block holds g_r(tau) - zeta <= 0, or without the worst case lo <= g_r <= hi. */
#include "colloc_impl.h"
#include "railopt/alloc.h"

#include <string.h>

/* Mark the variables term t's gradient may touch in mark[nvar]; with composite rows
 * (composite.c) row t's: the tau of its terms. */
static void term_cols(const ro_colloc *c, int t, unsigned char *mark)
{
  if (c->ncomp) {
    for (int k = 0; k < c->nterm; k++)
      if (c->ocp->obj_comp[t].c[k] != 0.0) mark[c->ttau[k]] = 1;
    if (c->worst) mark[c->zeta] = 1;
    return;
  }
  const csr *rows[3] = {&c->yx_rows, &c->yu_rows, &c->yp_rows};
  ro_int k = c->tout[t];
  if (c->ttau[t] >= 0) mark[c->ttau[t]] = 1;
  for (ro_int m = 0; c->ttau[t] < 0 && m < c->nq; m++) {
    const cpoint *P = &c->pt[c->qpt[m]];
    if (c->tsv[t] >= 0) {
      mark[P->sv + c->tsv[t]] = 1;
      continue;
    }
    ro_int base[3] = {P->xv, P->uv, 0};
    for (int b = 0; b < 3; b++)
      for (ro_int e = rows[b]->ptr[k]; (b != 1 || c->ocp->nu) && (b != 2 || P->pact) &&
                                       e < rows[b]->ptr[k + 1]; e++)
        mark[base[b] + rows[b]->col[e]] = 1;
  }
  mark[c->zeta] = 1;
}

ro_status ro_colloc_wc_pattern(ro_colloc *c, ro_error *err)
{
  if (!c->n_wc_rows) return RO_OK;
  unsigned char *mark = ro_calloc((size_t)c->nvar, 1);
  c->wc_ptr = ro_malloc(sizeof(ro_int) * (size_t)(c->n_wc_rows + 1));
  c->wc_g = ro_calloc((size_t)c->nvar, sizeof(double));
  ro_int n = 0;
  for (int pass = 0; pass < 2 && mark && c->wc_ptr && c->wc_g; pass++) {
    n = 0;
    for (int t = 0; t < c->n_wc_rows; t++) {
      memset(mark, 0, (size_t)c->nvar);
      term_cols(c, t, mark);
      c->wc_ptr[t] = n;
      for (ro_int j = 0; j < c->nvar; j++)
        if (mark[j]) {
          if (pass) c->wc_col[n] = j;
          n++;
        }
    }
    c->wc_ptr[c->n_wc_rows] = n;
    if (!pass && !(c->wc_col = ro_malloc(sizeof(ro_int) * (size_t)(n + 1)))) break;
  }
  ro_free(mark);
  if (!c->wc_ptr || !c->wc_g || !c->wc_col)
    return ro_error_set(err, RO_ERR_NOMEM, "collocation: out of memory (worst-case rows)");
  return RO_OK;
}

void ro_colloc_wc_values(ro_colloc *c, const double *v, double *g)
{
  for (int t = 0; t < c->n_wc_rows; t++)
    g[c->row_wc + t] = (c->ncomp ? ro_colloc_comp_at(c, v, t) : ro_colloc_oterm_at(c, v, t)) -
                       (c->worst ? v[c->zeta] : 0.0);
}

void ro_colloc_wc_jac(ro_colloc *c, const double *v, double *val, ro_int *n)
{
  for (int t = 0; t < c->n_wc_rows; t++) {
    memset(c->wc_g, 0, sizeof(double) * (size_t)c->nvar);
    if (c->ncomp) ro_colloc_comp_grad(c, v, t, c->wc_g);
    else ro_colloc_oterm_grad(c, v, t, c->wc_g);
    if (c->worst) c->wc_g[c->zeta] -= 1.0;
    for (ro_int e = c->wc_ptr[t]; e < c->wc_ptr[t + 1]; e++) val[(*n)++] = c->wc_g[c->wc_col[e]];
  }
}
