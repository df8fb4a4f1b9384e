/* The elastic form of an NLP (nlp.h; docs/collocation.md section 15): the rows of each
 * group of bounds relaxed by two slacks of the group, s_lo and s_hi >= 0,
 *
 *   minimise  sum_b w_b (s_lo_b + s_hi_b)
 *   s.t.      g_r + s_lo_b >= lo_r,  g_r - s_hi_b <= hi_r   (row r in group b),
 *             the other rows and every variable bound as in the base NLP.
 *
 * Variables [x (n), s_lo (G), s_hi (G)]; rows [base rows (m): a grouped row keeps its
 * lower side; upper sides (one per grouped row)]. */
#include "railopt/nlp.h"
#include "railopt/alloc.h"

#include <math.h>
#include <string.h>

struct ro_elastic {
  const ro_nlp *base;
  ro_int ngroup, nrow;     /* groups; grouped rows */
  ro_int *group;           /* [m] group of each base row, -1: kept as it is */
  ro_int *row;             /* [nrow] base row of each upper side */
  ro_int *src;             /* [ndup] base triplet of each copied Jacobian entry */
  ro_int ndup;
  double *w;               /* [ngroup] weights */
  double *lam;             /* [m] scratch: the base multipliers of the Hessian */
  ro_int *ij;              /* [2 nnz] the base Jacobian's structure */
  ro_nlp nlp;
};

static int e_bounds(void *d, double *xl, double *xu, double *gl, double *gu)
{
  ro_elastic *e = d;
  ro_int n = e->base->n, m = e->base->m, G = e->ngroup;
  if (e->base->bounds(e->base->data, xl, xu, gl, gu)) return 1;
  for (ro_int k = 0; k < 2 * G; k++) xl[n + k] = 0.0, xu[n + k] = HUGE_VAL;
  for (ro_int k = 0; k < e->nrow; k++) {
    ro_int r = e->row[k];
    gl[m + k] = -HUGE_VAL, gu[m + k] = gu[r];
    gu[r] = HUGE_VAL;
  }
  return 0;
}

static int e_f(void *d, const double *x, int new_x, double *f)
{
  ro_elastic *e = d;
  ro_int n = e->base->n, G = e->ngroup;
  (void)new_x;
  double s = 0.0;
  for (ro_int b = 0; b < G; b++) s += e->w[b] * (x[n + b] + x[n + G + b]);
  *f = s;
  return 0;
}

static int e_grad(void *d, const double *x, int new_x, double *g)
{
  ro_elastic *e = d;
  ro_int n = e->base->n, G = e->ngroup;
  (void)x, (void)new_x;
  memset(g, 0, sizeof(double) * (size_t)n);
  for (ro_int b = 0; b < G; b++) g[n + b] = g[n + G + b] = e->w[b];
  return 0;
}

static int e_g(void *d, const double *x, int new_x, double *g)
{
  ro_elastic *e = d;
  ro_int n = e->base->n, m = e->base->m, G = e->ngroup;
  if (e->base->eval_g(e->base->data, x, new_x, g)) return 1;
  for (ro_int k = 0; k < e->nrow; k++) {
    ro_int r = e->row[k], b = e->group[r];
    g[m + k] = g[r] - x[n + G + b];
    g[r] += x[n + b];
  }
  return 0;
}

/* Triplets: the base's, then (r, s_lo) per grouped row, the copies of the grouped rows'
 * entries into their upper sides, then (upper side, s_hi). */
static int e_jac_structure(void *d, ro_int *irow, ro_int *jcol)
{
  ro_elastic *e = d;
  ro_int n = e->base->n, m = e->base->m, nz = e->base->nnz_jac, G = e->ngroup;
  memcpy(irow, e->ij, sizeof(ro_int) * (size_t)nz);
  memcpy(jcol, e->ij + nz, sizeof(ro_int) * (size_t)nz);
  ro_int t = nz;
  for (ro_int k = 0; k < e->nrow; k++, t++) irow[t] = e->row[k], jcol[t] = n + e->group[e->row[k]];
  for (ro_int q = 0, k = 0; q < e->ndup; q++, t++) {
    while (e->row[k] != e->ij[e->src[q]]) k++;
    irow[t] = m + k, jcol[t] = e->ij[nz + e->src[q]];
  }
  for (ro_int k = 0; k < e->nrow; k++, t++) irow[t] = m + k, jcol[t] = n + G + e->group[e->row[k]];
  return 0;
}

static int e_jac(void *d, const double *x, int new_x, double *v)
{
  ro_elastic *e = d;
  ro_int nz = e->base->nnz_jac;
  if (e->base->eval_jac(e->base->data, x, new_x, v)) return 1;
  double *t = v + nz;
  for (ro_int k = 0; k < e->nrow; k++) *t++ = 1.0;
  for (ro_int q = 0; q < e->ndup; q++) *t++ = v[e->src[q]];
  for (ro_int k = 0; k < e->nrow; k++) *t++ = -1.0;
  return 0;
}

static int e_hess_structure(void *d, ro_int *irow, ro_int *jcol)
{
  ro_elastic *e = d;
  return e->base->hess_structure(e->base->data, irow, jcol);
}

/* The slacks enter linearly: the base Hessian with each row's two sides' multipliers
 * summed and no objective (the base objective is not part of the elastic problem). */
static int e_hess(void *d, const double *x, int new_x, double obj_factor, const double *lam,
                  int new_lam, double *v)
{
  ro_elastic *e = d;
  ro_int m = e->base->m;
  (void)obj_factor;
  memcpy(e->lam, lam, sizeof(double) * (size_t)m);
  for (ro_int k = 0; k < e->nrow; k++) e->lam[e->row[k]] += lam[m + k];
  return e->base->eval_hess(e->base->data, x, new_x, 0.0, e->lam, new_lam, v);
}

/* The base scaling; a slack and an upper side scaled as their row. */
static int e_scaling(void *d, double *obj, double *xs, double *gs)
{
  ro_elastic *e = d;
  ro_int n = e->base->n, m = e->base->m, G = e->ngroup;
  if (e->base->scaling(e->base->data, obj, xs, gs)) return 1;
  *obj = 1.0;
  for (ro_int b = 0; b < 2 * G; b++) xs[n + b] = 1.0;
  for (ro_int k = 0; k < e->nrow; k++) {
    gs[m + k] = gs[e->row[k]];
    xs[n + e->group[e->row[k]]] = xs[n + G + e->group[e->row[k]]] = gs[e->row[k]];
  }
  return 0;
}

/* Grouped rows and the Jacobian entries they copy. */
static int e_layout(ro_elastic *e)
{
  const ro_nlp *B = e->base;
  ro_int nz = B->nnz_jac;
  e->ij = ro_malloc(sizeof(ro_int) * (size_t)(2 * nz + 1));
  if (!e->ij || B->jac_structure(B->data, e->ij, e->ij + nz)) return 1;
  for (ro_int r = 0; r < B->m; r++) e->nrow += e->group[r] >= 0;
  e->row = ro_malloc(sizeof(ro_int) * (size_t)(e->nrow + 1));
  if (!e->row) return 1;
  for (ro_int r = 0, k = 0; r < B->m; r++)
    if (e->group[r] >= 0) e->row[k++] = r;
  /* copies in the order of the upper sides (rows ascending), then of the base triplets */
  ro_int *cnt = ro_calloc((size_t)B->m + 1, sizeof(ro_int));
  if (!cnt) return 1;
  for (ro_int t = 0; t < nz; t++) e->ndup += e->group[e->ij[t]] >= 0, cnt[e->ij[t] + 1]++;
  for (ro_int r = 0; r < B->m; r++) cnt[r + 1] += cnt[r];
  e->src = ro_malloc(sizeof(ro_int) * (size_t)(e->ndup + 1));
  ro_int *pos = ro_malloc(sizeof(ro_int) * (size_t)(nz + 1));
  int bad = !e->src || !pos;
  for (ro_int t = 0; !bad && t < nz; t++) pos[cnt[e->ij[t]]++] = t;
  for (ro_int q = 0, t = 0; !bad && t < nz; t++)
    if (e->group[e->ij[pos[t]]] >= 0) e->src[q++] = pos[t];
  ro_free(cnt), ro_free(pos);
  return bad;
}

void ro_elastic_free(ro_elastic *e)
{
  if (!e) return;
  ro_free(e->group), ro_free(e->row), ro_free(e->src), ro_free(e->w), ro_free(e->lam);
  ro_free(e->ij);
  ro_free(e);
}

static void e_callbacks(ro_elastic *e)
{
  const ro_nlp *B = e->base;
  ro_nlp *N = &e->nlp;
  N->n = B->n + 2 * e->ngroup;
  N->m = B->m + e->nrow;
  N->nnz_jac = B->nnz_jac + 2 * e->nrow + e->ndup;
  N->nnz_hess = B->eval_hess && B->hess_structure ? B->nnz_hess : 0;
  N->bounds = e_bounds, N->eval_f = e_f, N->eval_grad_f = e_grad, N->eval_g = e_g;
  N->jac_structure = e_jac_structure, N->eval_jac = e_jac;
  N->hess_structure = N->nnz_hess ? e_hess_structure : NULL;
  N->eval_hess = N->nnz_hess ? e_hess : NULL;
  N->scaling = B->scaling ? e_scaling : NULL;
  N->data = e;
}

ro_status ro_elastic_create(const ro_nlp *base, ro_int ngroup, const ro_int *group,
                            const double *weight, ro_elastic **out, ro_error *err)
{
  *out = NULL;
  ro_elastic *e = ro_calloc(1, sizeof *e);
  if (e) {
    e->base = base, e->ngroup = ngroup;
    e->group = ro_malloc(sizeof(ro_int) * (size_t)(base->m + 1));
    e->w = ro_malloc(sizeof(double) * (size_t)(ngroup + 1));
    e->lam = ro_malloc(sizeof(double) * (size_t)(base->m + 1));
  }
  if (e && e->group) memcpy(e->group, group, sizeof(ro_int) * (size_t)base->m);
  if (!e || !e->group || !e->w || !e->lam || e_layout(e)) {
    ro_elastic_free(e);
    return ro_error_set(err, RO_ERR_NOMEM, "elastic: out of memory (%d rows)", (int)base->m);
  }
  memcpy(e->w, weight, sizeof(double) * (size_t)ngroup);
  e_callbacks(e);
  *out = e;
  return RO_OK;
}

const ro_nlp *ro_elastic_nlp(const ro_elastic *e) { return &e->nlp; }

void ro_elastic_start(const ro_elastic *e, const double *x0, double *x)
{
  memcpy(x, x0, sizeof(double) * (size_t)e->base->n);
  for (ro_int k = 0; k < 2 * e->ngroup; k++) x[e->base->n + k] = 0.0;
}
