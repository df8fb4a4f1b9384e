/* Parameter derivatives of an NLP's callbacks at a fixed point, by central differences
 * of two NLPs built at p + h and p - h (docs/sensitivity.md section 3). */
#include "railopt/sensitivity.h"
#include "railopt/alloc.h"

#include <math.h>
#include <string.h>

ro_status ro_nlp_dp_alloc(ro_nlp_dp *d, ro_int n, ro_int m, ro_error *err)
{
  memset(d, 0, sizeof *d);
  d->dgrad_l = ro_calloc((size_t)(4 * n + 3 * m + 1), sizeof(double));
  if (!d->dgrad_l) return ro_error_set(err, RO_ERR_NOMEM, "sensitivity: out of memory");
  d->dxl = d->dgrad_l + n, d->dxu = d->dxl + n, d->dg = d->dxu + n;
  d->dgl = d->dg + m, d->dgu = d->dgl + m;
  return RO_OK;
}

void ro_nlp_dp_free(ro_nlp_dp *d)
{
  if (d) ro_free(d->dgrad_l);
  if (d) memset(d, 0, sizeof *d);
}

/* The functions of one NLP at x: f, grad f + J^T mg, g and the bounds, into w. */
typedef struct eval_set {
  double f, *gl_, *g, *xl, *xu, *gl, *gu;
} eval_set;

static int eval_one(const ro_nlp *nlp, const double *x, const double *mg, double *jv,
                    ro_int *ij, eval_set *e)
{
  ro_int nz = nlp->nnz_jac;
  if (nlp->bounds(nlp->data, e->xl, e->xu, e->gl, e->gu) || nlp->eval_f(nlp->data, x, 1, &e->f) ||
      nlp->eval_g(nlp->data, x, 0, e->g) || nlp->eval_grad_f(nlp->data, x, 0, e->gl_) ||
      nlp->jac_structure(nlp->data, ij, ij + nz) || nlp->eval_jac(nlp->data, x, 0, jv))
    return 1;
  for (ro_int k = 0; k < nz; k++) e->gl_[ij[nz + k]] += jv[k] * mg[ij[k]];
  return 0;
}

static void carve(eval_set *e, double *w, ro_int n, ro_int m)
{
  e->gl_ = w, e->xl = w + n, e->xu = w + 2 * n, e->g = w + 3 * n;
  e->gl = e->g + m, e->gu = e->gl + m;
}

/* (a - b) / (2 h), 0 where both are the same infinite bound. */
static double diff(double a, double b, double h)
{
  return isfinite(a) && isfinite(b) && fabs(a) < 1e19 && fabs(b) < 1e19 ? (a - b) / (2 * h) : 0.0;
}

/* The bound row i's multiplier presses on: upper for mg > 0, lower otherwise. */
static double pressed(const double *gl, const double *gu, const double *mg, ro_int i)
{
  return mg[i] > 0 ? gu[i] : gl[i];
}

static void fill(const eval_set *P, const eval_set *M, const double *mg, const double *ml,
                 const double *mu, ro_int n, ro_int m, double h, ro_nlp_dp *d)
{
  d->df = (P->f - M->f) / (2 * h);
  d->dl = d->df;
  for (ro_int j = 0; j < n; j++) {
    d->dgrad_l[j] = (P->gl_[j] - M->gl_[j]) / (2 * h);
    d->dxl[j] = diff(P->xl[j], M->xl[j], h), d->dxu[j] = diff(P->xu[j], M->xu[j], h);
    d->dl += ml[j] * d->dxl[j] - mu[j] * d->dxu[j];
  }
  for (ro_int i = 0; i < m; i++) {
    d->dg[i] = (P->g[i] - M->g[i]) / (2 * h);
    d->dgl[i] = diff(P->gl[i], M->gl[i], h), d->dgu[i] = diff(P->gu[i], M->gu[i], h);
    double db = diff(pressed(P->gl, P->gu, mg, i), pressed(M->gl, M->gu, mg, i), h);
    d->dl += mg[i] * (d->dg[i] - db);
  }
}

ro_status ro_nlp_param_diff(const ro_nlp *plus, const ro_nlp *minus, const double *x,
                            const double *mg, const double *ml, const double *mu, double h,
                            ro_nlp_dp *d, ro_error *err)
{
  ro_int n = plus->n, m = plus->m, nz = plus->nnz_jac;
  if (minus->n != n || minus->m != m || minus->nnz_jac != nz)
    return ro_error_set(err, RO_ERR_INTERNAL, "sensitivity: the NLPs at p +- h differ in size");
  double *w = ro_malloc(sizeof(double) * (size_t)(2 * (4 * n + 3 * m) + nz + 1));
  ro_int *ij = ro_malloc(sizeof(ro_int) * (size_t)(2 * nz + 1));
  eval_set P, M;
  int bad = !w || !ij;
  if (!bad) {
    carve(&P, w, n, m), carve(&M, w + 4 * n + 3 * m, n, m);
    double *jv = w + 2 * (4 * n + 3 * m);
    bad = eval_one(plus, x, mg, jv, ij, &P) || eval_one(minus, x, mg, jv, ij, &M) ? 2 : 0;
  }
  if (!bad) fill(&P, &M, mg, ml, mu, n, m, h, d);
  ro_free(w), ro_free(ij);
  if (bad == 1) return ro_error_set(err, RO_ERR_NOMEM, "sensitivity: out of memory");
  if (bad) return ro_error_set(err, RO_ERR_NUMERIC, "sensitivity: the NLP cannot be evaluated at p +- h");
  return RO_OK;
}
