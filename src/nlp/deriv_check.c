/* Central-difference check of an NLP's Jacobian and Hessian (nlp.h), entry by entry.
 * Meant for small problems: 2n evaluations. */
#include "railopt/nlp.h"
#include "railopt/alloc.h"
#include "railopt/csc.h"

#include <float.h>
#include <math.h>
#include <string.h>

typedef struct work {
  ro_int n, m, nzj, nzh;
  ro_int *ji, *jj, *hi, *hj, *jmap, *hmap;
  ro_csc *J, *H;          /* column-compressed patterns with values */
  double *x, *a, *b, *lam, *jv, *hv, *noise;
  double *jrmax, *hrmax;  /* largest analytic magnitude in each row of J and H */
  double *typ;            /* typical magnitude of each variable (step sizes) */
  double *c, *e;          /* scratch of the extrapolation */
  double *mag, *magmax;   /* magnitude of the summed terms (lag_grad) and its maximum */
} work;

static void work_free(work *w)
{
  ro_free(w->ji), ro_free(w->hi), ro_free(w->jmap), ro_free(w->hmap);
  ro_csc_free(w->J), ro_csc_free(w->H);
  ro_free(w->x);
}

static double rel(double a, double d)
{
  double r = fmax(fabs(a), fabs(d));
  return r > 0 ? fabs(a - d) / r : 0.0;
}

/* Lagrangian gradient grad f + J^T lam at x into out[n]; the magnitude of its terms,
 * |grad f| + sum |J_ij lam_i|, into w->mag (the scale of its rounding error). */
static int lag_grad(const ro_nlp *nlp, work *w, const double *x, double *out)
{
  if (nlp->eval_grad_f(nlp->data, x, 1, out) || nlp->eval_jac(nlp->data, x, 0, w->jv)) return 1;
  for (ro_int j = 0; j < w->n; j++) w->mag[j] = fabs(out[j]);
  for (ro_int k = 0; k < w->nzj; k++) {
    double t = w->jv[k] * w->lam[w->ji[k]];
    out[w->jj[k]] += t;
    w->mag[w->jj[k]] += fabs(t);
  }
  return 0;
}

/* Largest |entry| of each row (sym: of each row of the full symmetric matrix). */
static void row_max(const ro_csc *A, double *rmax, int sym)
{
  for (ro_int i = 0; i < A->m; i++) rmax[i] = 0.0;
  for (ro_int c = 0; c < A->n; c++)
    for (ro_int k = A->p[c]; k < A->p[c + 1]; k++) {
      rmax[A->i[k]] = fmax(rmax[A->i[k]], fabs(A->x[k]));
      if (sym) rmax[c] = fmax(rmax[c], fabs(A->x[k]));
    }
}

/* Typical magnitudes 1/x_scale from the NLP's scaling (1 without); gs: scratch [m]. */
static void typical(const ro_nlp *nlp, double *typ, double *gs)
{
  double obj;
  for (ro_int j = 0; j < nlp->n; j++) typ[j] = 1.0;
  if (!nlp->scaling || nlp->scaling(nlp->data, &obj, typ, gs)) return;
  for (ro_int j = 0; j < nlp->n; j++) typ[j] = typ[j] > 0 ? 1.0 / typ[j] : 1.0;
}

static ro_status setup(const ro_nlp *nlp, const double *x, const double *lambda, work *w,
                       ro_error *err)
{
  memset(w, 0, sizeof *w);
  w->n = nlp->n, w->m = nlp->m, w->nzj = nlp->nnz_jac;
  w->nzh = (nlp->eval_hess && nlp->hess_structure) ? nlp->nnz_hess : 0;
  ro_int big = w->n > w->m ? w->n : w->m;
  w->ji = ro_malloc(sizeof(ro_int) * (size_t)(2 * w->nzj + 1));
  w->hi = ro_malloc(sizeof(ro_int) * (size_t)(2 * w->nzh + 1));
  w->jmap = ro_malloc(sizeof(ro_int) * (size_t)(w->nzj + 1));
  w->hmap = ro_malloc(sizeof(ro_int) * (size_t)(w->nzh + 1));
  w->x = ro_malloc(sizeof(double) * (size_t)(5 * w->n + 5 * big + 3 * w->m + w->nzj + w->nzh + 1));
  if (!w->ji || !w->hi || !w->jmap || !w->hmap || !w->x)
    return ro_error_set(err, RO_ERR_NOMEM, "derivative check: out of memory");
  w->jj = w->ji + w->nzj, w->hj = w->hi + w->nzh;
  w->a = w->x + w->n, w->b = w->a + big, w->lam = w->b + big, w->jv = w->lam + w->m;
  w->hv = w->jv + w->nzj;
  w->noise = w->hv + w->nzh;
  w->jrmax = w->noise + big;
  w->hrmax = w->jrmax + w->m;
  w->typ = w->hrmax + w->n;
  w->c = w->typ + w->n + w->m;
  w->e = w->c + big;
  w->mag = w->e + big;
  w->magmax = w->mag + w->n;
  typical(nlp, w->typ, w->typ + w->n);
  memcpy(w->x, x, sizeof(double) * (size_t)w->n);
  unsigned long long r = 12345;
  for (ro_int i = 0; i < w->m; i++) {
    r = r * 6364136223846793005ull + 1442695040888963407ull;
    w->lam[i] = lambda ? lambda[i] : 2.0 * (double)(r >> 11) / 9007199254740992.0 - 1.0;
  }
  if (nlp->jac_structure(nlp->data, w->ji, w->jj) ||
      (w->nzh && nlp->hess_structure(nlp->data, w->hi, w->hj)))
    return ro_error_set(err, RO_ERR_INTERNAL, "derivative check: structure callback failed");
  w->J = ro_csc_compress(w->m, w->n, w->nzj, w->ji, w->jj, w->jmap);
  w->H = ro_csc_compress(w->n, w->n, w->nzh, w->hi, w->hj, w->hmap);
  if (!w->J || !w->H || !(w->J->x = ro_calloc((size_t)w->J->nzmax + 1, sizeof(double))) ||
      !(w->H->x = ro_calloc((size_t)w->H->nzmax + 1, sizeof(double))))
    return ro_error_set(err, RO_ERR_NOMEM, "derivative check: out of memory");
  if (nlp->eval_jac(nlp->data, x, 1, w->jv) ||
      (w->nzh && nlp->eval_hess(nlp->data, x, 0, 1.0, w->lam, 1, w->hv)))
    return ro_error_set(err, RO_ERR_NUMERIC, "derivative check: evaluation failed at the point");
  for (ro_int k = 0; k < w->nzj; k++) w->J->x[w->jmap[k]] += w->jv[k];
  for (ro_int k = 0; k < w->nzh; k++) w->H->x[w->hmap[k]] += w->hv[k];
  row_max(w->J, w->jrmax, 0);
  row_max(w->H, w->hrmax, 1);
  return RO_OK;
}

/* Analytic entry (i, j) of the symmetric Hessian stored as a lower triangle. */
static double hess_at(const ro_csc *H, ro_int i, ro_int j)
{
  ro_int r = i > j ? i : j, c = i > j ? j : i;
  for (ro_int k = H->p[c]; k < H->p[c + 1]; k++)
    if (H->i[k] == r) return H->x[k];
  return NAN;
}

/* Entries are compared when their difference exceeds atol, the rounding noise of the
 * difference quotient, noise[i] = 1e3 eps max(|F+_i|, |F-_i|) / (2h), and a fraction
 * row_rel of the largest entry of their row (rmax): 1e-8 for the Jacobian; for the
 * Hessian the caller's (1e-6 for one that is itself a difference of Jacobians, its
 * rounding floor; docs/collocation.md section 7.6). */
#define RO_JAC_ROW_REL 1e-8
#define RO_HESS_ROW_REL 1e-6
static void compare_column(const ro_csc *A, ro_int j, const double *d, const double *noise,
                           const double *rmax, ro_int m, double atol, double row_rel,
                           double *worst, ro_int *wr, ro_int *wc, double *wa, double *wd,
                           ro_int *checked, ro_int *missing, int sym)
{
  for (ro_int i = 0; i < m; i++) {
    double tol = fmax(fmax(atol, noise[i]), row_rel * rmax[i]);
    double a = sym ? hess_at(A, i, j) : NAN;
    if (!sym) {
      for (ro_int k = A->p[j]; k < A->p[j + 1]; k++)
        if (A->i[k] == i) a = A->x[k];
    }
    if (isnan(a)) {
      if (fabs(d[i]) > tol) (*missing)++;
      continue;
    }
    (*checked)++;
    double e = rel(a, d[i]);
    if (fabs(a - d[i]) > tol && e > *worst)
      *worst = e, *wr = i, *wc = j, *wa = a, *wd = d[i];
  }
}

/* The constraints g(x) into out[m]. */
static int cons(const ro_nlp *nlp, work *w, const double *x, double *out)
{
  (void)w;
  return nlp->eval_g(nlp->data, x, 1, out);
}

/* Track the largest term magnitude of the Lagrangian gradients evaluated so far. */
static void keep_mag(work *w, int on)
{
  for (ro_int j = 0; on && j < w->n; j++) w->magmax[j] = fmax(w->magmax[j], w->mag[j]);
}

typedef int (*vecfn)(const ro_nlp *, work *, const double *, double *);

/* Column j of the derivative of F by Richardson extrapolation of central differences,
 * D = (4 D(h/2) - D(h)) / 3 (truncation error O(h^4)), into w->a[len]; rounding noise of
 * each entry into w->noise.  Uses w->b, w->c, w->e as scratch. */
static int column(const ro_nlp *nlp, work *w, vecfn F, ro_int j, ro_int len)
{
  double x0 = w->x[j], h = 2.0 * cbrt(DBL_EPSILON) * fmax(w->typ[j], fabs(x0));
  int bad = 0;
  int lg = F == lag_grad;
  for (ro_int i = 0; lg && i < len; i++) w->magmax[i] = 0.0;
  w->x[j] = x0 + h, bad |= F(nlp, w, w->x, w->a), keep_mag(w, lg);
  w->x[j] = x0 - h, bad |= F(nlp, w, w->x, w->b), keep_mag(w, lg);
  w->x[j] = x0 + 0.5 * h, bad |= F(nlp, w, w->x, w->c), keep_mag(w, lg);
  w->x[j] = x0 - 0.5 * h, bad |= F(nlp, w, w->x, w->e), keep_mag(w, lg);
  w->x[j] = x0;
  for (ro_int i = 0; i < len; i++) {
    double big = fmax(fmax(fabs(w->a[i]), fabs(w->b[i])), fmax(fabs(w->c[i]), fabs(w->e[i])));
    if (lg) big = fmax(big, w->magmax[i]); /* cancellation among the terms of J^T lam */
    w->noise[i] = 1e3 * DBL_EPSILON * big / h;
    double d1 = (w->a[i] - w->b[i]) / (2 * h), d2 = (w->c[i] - w->e[i]) / h;
    w->a[i] = (4.0 * d2 - d1) / 3.0;
  }
  return bad;
}

ro_status ro_nlp_check_derivatives(const ro_nlp *nlp, const double *x, const double *lambda,
                                   double atol, ro_deriv_check *chk, ro_error *err)
{
  return ro_nlp_check_derivatives_tol(nlp, x, lambda, atol, RO_HESS_ROW_REL, chk, err);
}

ro_status ro_nlp_check_derivatives_tol(const ro_nlp *nlp, const double *x,
                                       const double *lambda, double atol,
                                       double hess_row_rel, ro_deriv_check *chk,
                                       ro_error *err)
{
  work w;
  memset(chk, 0, sizeof *chk);
  chk->jac_row = chk->jac_col = chk->hess_row = chk->hess_col = -1;
  ro_status st = setup(nlp, x, lambda, &w, err);
  for (ro_int j = 0; st == RO_OK && j < w.n; j++) {
    int bad = column(nlp, &w, cons, j, w.m);
    if (!bad)
      compare_column(w.J, j, w.a, w.noise, w.jrmax, w.m, atol, RO_JAC_ROW_REL, &chk->jac_worst,
                     &chk->jac_row, &chk->jac_col, &chk->jac_analytic, &chk->jac_fd,
                     &chk->jac_checked, &chk->jac_missing, 0);
    if (!bad && w.nzh) {
      bad = column(nlp, &w, lag_grad, j, w.n);
      if (!bad)
        compare_column(w.H, j, w.a, w.noise, w.hrmax, w.n, atol, hess_row_rel, &chk->hess_worst,
                       &chk->hess_row, &chk->hess_col, &chk->hess_analytic, &chk->hess_fd,
                       &chk->hess_checked, &chk->hess_missing, 1);
    }
    if (bad) st = ro_error_set(err, RO_ERR_NUMERIC, "derivative check: evaluation failed near variable %d", j);
  }
  work_free(&w);
  return st;
}

int ro_deriv_check_passed(const ro_deriv_check *chk)
{
  return chk->jac_worst <= RO_DERIV_JAC_TOL && chk->jac_missing == 0 &&
         chk->hess_worst <= RO_DERIV_HESS_TOL && chk->hess_missing == 0;
}
