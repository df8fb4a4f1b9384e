/* Central-difference check of an NLP's Jacobian and Hessian (nlp.h), column by column:
 * every column (2n evaluations) or a given sample of them (docs/collocation.md 6). */
#include "railopt/nlp.h"
#include "railopt/alloc.h"
#include "railopt/csc.h"

#include <float.h>
#include <math.h>
#include <string.h>
#include <time.h>

typedef struct work {
  ro_int n, m, nzj, nzh;
  ro_int *ji, *jj, *hi, *hj, *jmap, *hmap;
  ro_csc *J, *H;          /* column-compressed patterns with values */
  ro_csc *Hu;             /* the Hessian's upper triangle (H transposed), with values */
  ro_int *humap;          /* [nzh] triplet -> Hu entry */
  double *dense;          /* [big] analytic columns of a group scattered (NaN: none) */
  ro_int *own;            /* [big] the group's column whose pattern holds each row (-1) */
  ro_int *gm_j, *gm_h;    /* [m], [n] the last group holding each Jacobian / Hessian row */
  double *hcol;           /* [n] difference step of each column */
  const double *x0;       /* the point */
  unsigned char *listed;  /* [n] 1: the column is checked (NULL: every column) */
  double *x, *a, *b, *lam, *jv, *hv, *noise;
  double *jrmax, *hrmax;  /* largest analytic magnitude in each row of J and H */
  double *typ;            /* typical magnitude of each variable (step sizes) */
  double *c, *e;          /* scratch of the extrapolation */
  double *mag, *magmax;   /* magnitude of the summed terms (lag_grad) and its maximum */
} work;

static void work_free(work *w)
{
  ro_free(w->ji), ro_free(w->hi), ro_free(w->jmap), ro_free(w->hmap);
  ro_csc_free(w->J), ro_csc_free(w->H), ro_csc_free(w->Hu);
  ro_free(w->humap), ro_free(w->own), ro_free(w->listed);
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
  w->humap = ro_malloc(sizeof(ro_int) * (size_t)(w->nzh + 1));
  w->own = ro_malloc(sizeof(ro_int) * (size_t)(big + w->m + w->n + 1));
  w->x = ro_malloc(sizeof(double) * (size_t)(6 * w->n + 6 * big + 3 * w->m + w->nzj + w->nzh + 1));
  if (!w->ji || !w->hi || !w->jmap || !w->hmap || !w->humap || !w->own || !w->x)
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
  w->dense = w->magmax + w->n;
  w->hcol = w->dense + big;
  w->gm_j = w->own + big, w->gm_h = w->gm_j + w->m;
  for (ro_int i = 0; i < big; i++) w->dense[i] = NAN, w->own[i] = -1;
  w->x0 = x;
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
  w->Hu = ro_csc_compress(w->n, w->n, w->nzh, w->hj, w->hi, w->humap);
  if (!w->J || !w->H || !w->Hu ||
      !(w->J->x = ro_calloc((size_t)w->J->nzmax + 1, sizeof(double))) ||
      !(w->H->x = ro_calloc((size_t)w->H->nzmax + 1, sizeof(double))) ||
      !(w->Hu->x = ro_calloc((size_t)w->Hu->nzmax + 1, sizeof(double))))
    return ro_error_set(err, RO_ERR_NOMEM, "derivative check: out of memory");
  if (nlp->eval_jac(nlp->data, x, 1, w->jv) ||
      (w->nzh && nlp->eval_hess(nlp->data, x, 0, 1.0, w->lam, 1, w->hv)))
    return ro_error_set(err, RO_ERR_NUMERIC, "derivative check: evaluation failed at the point");
  for (ro_int k = 0; k < w->nzj; k++) w->J->x[w->jmap[k]] += w->jv[k];
  for (ro_int k = 0; k < w->nzh; k++) w->H->x[w->hmap[k]] += w->hv[k];
  for (ro_int k = 0; k < w->nzh; k++) w->Hu->x[w->humap[k]] += w->hv[k];
  row_max(w->J, w->jrmax, 0);
  row_max(w->H, w->hrmax, 1);
  return RO_OK;
}

/* Scatter the columns g[ng] of A (and, sym, of its transpose U: full symmetric
 * columns) into dense, each row's column into own; a row in two columns' patterns (a
 * Hessian row that is itself a checked column, make_groups) is ambiguous: own -2, not
 * compared here but in that column's own difference, by symmetry.  clear: undo. */
static void scatter(const ro_csc *A, const ro_csc *U, const ro_int *g, ro_int ng, work *w,
                    int clear)
{
  for (ro_int q = 0; q < ng; q++)
    for (int t = 0; t < (U ? 2 : 1); t++) {
      const ro_csc *M = t ? U : A;
      for (ro_int k = M->p[g[q]]; k < M->p[g[q] + 1]; k++) {
        ro_int r = M->i[k];
        int shared = !clear && w->own[r] >= 0 && w->own[r] != g[q];
        w->dense[r] = clear || shared || w->own[r] == -2 ? NAN : M->x[k];
        w->own[r] = clear ? -1 : shared || w->own[r] == -2 ? -2 : g[q];
      }
    }
}

/* Keep entry e in the list top[*n] of the worst ones, worst first. */
static void keep_top(ro_deriv_entry *top, int *n, const ro_deriv_entry *e)
{
  int k = *n < RO_DERIV_TOP ? (*n)++ : RO_DERIV_TOP - 1;
  if (k == RO_DERIV_TOP - 1 && *n == RO_DERIV_TOP && top[k].rel >= e->rel) return;
  while (k > 0 && top[k - 1].rel < e->rel) top[k] = top[k - 1], k--;
  top[k] = *e;
}

/* What one comparison accumulates into (the Jacobian's or the Hessian's fields). */
typedef struct tally {
  double *worst, *wa, *wd, fail_tol;
  ro_int *wr, *wc, *checked, *missing, *failed;
  ro_deriv_entry *top;
  int *ntop;
} tally;

static tally jac_tally(ro_deriv_check *c)
{
  return (tally){&c->jac_worst, &c->jac_analytic, &c->jac_fd, RO_DERIV_JAC_TOL, &c->jac_row,
                 &c->jac_col, &c->jac_checked, &c->jac_missing, &c->jac_failed, c->jac_top,
                 &c->njac_top};
}

static tally hess_tally(ro_deriv_check *c)
{
  return (tally){&c->hess_worst, &c->hess_analytic, &c->hess_fd, RO_DERIV_HESS_TOL,
                 &c->hess_row, &c->hess_col, &c->hess_checked, &c->hess_missing,
                 &c->hess_failed, c->hess_top, &c->nhess_top};
}

/* Entries are compared when their difference exceeds atol, the rounding noise of the
 * difference quotient, noise[i] = 1e3 eps max(|F+_i|, |F-_i|) / (2h), and a fraction
 * row_rel of the largest entry of their row (rmax): 1e-8 for the Jacobian; for the
 * Hessian the caller's (1e-6 for one that is itself a difference of Jacobians, its
 * rounding floor; docs/collocation.md section 7.6).  a[m]: the analytic entries of the
 * group, own[m] their columns (NaN, -1: outside every pattern of the group). */
#define RO_JAC_ROW_REL 1e-8
#define RO_HESS_ROW_REL 1e-6
static void compare_column(const double *a, const ro_int *own, const double *d,
                           const double *noise, const double *rmax, ro_int m, double atol,
                           double row_rel, const tally *t)
{
  for (ro_int i = 0; i < m; i++) {
    double tol = fmax(fmax(atol, noise[i]), row_rel * rmax[i]);
    if (own[i] == -2) continue; /* ambiguous: compared in column i's own difference */
    if (isnan(a[i])) {
      if (fabs(d[i]) > tol) (*t->missing)++;
      continue;
    }
    (*t->checked)++;
    double e = rel(a[i], d[i]);
    if (!(fabs(a[i] - d[i]) > tol)) continue;
    if (e > t->fail_tol) (*t->failed)++;
    ro_deriv_entry en = {i, own[i], a[i], d[i], e, "", ""};
    keep_top(t->top, t->ntop, &en);
    if (e > *t->worst) *t->worst = e, *t->wr = i, *t->wc = own[i], *t->wa = a[i], *t->wd = d[i];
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

/* Move the columns g[ng] of the point by f times their steps. */
static void perturb(work *w, const ro_int *g, ro_int ng, double f)
{
  for (ro_int q = 0; q < ng; q++) w->x[g[q]] = w->x0[g[q]] + f * w->hcol[g[q]];
}

/* Columns g[ng] of the derivative of F, differenced together (their patterns share no
 * row: row i belongs to column own[i], and a row of none takes the smallest step), by
 * Richardson extrapolation of central differences, D = (4 D(h/2) - D(h)) / 3
 * (truncation error O(h^4)), into w->a[len]; rounding noise of each entry into
 * w->noise.  Uses w->b, w->c, w->e as scratch. */
static int column(const ro_nlp *nlp, work *w, vecfn F, const ro_int *g, ro_int ng, ro_int len)
{
  static const double f[4] = {1.0, -1.0, 0.5, -0.5};
  double *out[4] = {w->a, w->b, w->c, w->e}, hmin = HUGE_VAL;
  int bad = 0, lg = F == lag_grad;
  for (ro_int q = 0; q < ng; q++) {
    w->hcol[g[q]] = 2.0 * cbrt(DBL_EPSILON) * fmax(w->typ[g[q]], fabs(w->x0[g[q]]));
    hmin = fmin(hmin, w->hcol[g[q]]);
  }
  for (ro_int i = 0; lg && i < len; i++) w->magmax[i] = 0.0;
  for (int k = 0; k < 4; k++)
    perturb(w, g, ng, f[k]), bad |= F(nlp, w, w->x, out[k]), keep_mag(w, lg);
  perturb(w, g, ng, 0.0);
  for (ro_int i = 0; i < len; i++) {
    double h = w->own[i] >= 0 ? w->hcol[w->own[i]] : hmin;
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
  ro_deriv_options o = {atol, hess_row_rel, NULL, 0, 0, NULL, NULL};
  return ro_nlp_check_derivatives_opt(nlp, x, lambda, &o, chk, err);
}

static double seconds_since(const struct timespec *t0)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)(t.tv_sec - t0->tv_sec) + 1e-9 * (double)(t.tv_nsec - t0->tv_nsec);
}

/* Difference and compare the columns g[ng] of the Jacobian and of the Hessian: 1 if
 * an evaluation failed. */
static int check_group(const ro_nlp *nlp, work *w, const ro_int *g, ro_int ng,
                       const ro_deriv_options *o, ro_deriv_check *chk)
{
  scatter(w->J, NULL, g, ng, w, 0);
  int bad = column(nlp, w, cons, g, ng, w->m);
  tally t = jac_tally(chk);
  if (!bad)
    compare_column(w->dense, w->own, w->a, w->noise, w->jrmax, w->m, o->atol, RO_JAC_ROW_REL, &t);
  scatter(w->J, NULL, g, ng, w, 1);
  if (bad || !w->nzh) return bad;
  scatter(w->H, w->Hu, g, ng, w, 0);
  bad = column(nlp, w, lag_grad, g, ng, w->n);
  t = hess_tally(chk);
  double rr = o->hess_row_rel > 0 ? o->hess_row_rel : RO_HESS_ROW_REL;
  if (!bad) compare_column(w->dense, w->own, w->a, w->noise, w->hrmax, w->n, o->atol, rr, &t);
  scatter(w->H, w->Hu, g, ng, w, 1);
  return bad;
}

/* 1 if a row of column j of A (and of U) is marked with group id; skip: rows that may
 * be shared (NULL: none).  set: mark them instead (into mk). */
static int hits(const ro_csc *A, const ro_csc *U, ro_int j, const ro_int *mark, ro_int id,
                const unsigned char *skip, int set, ro_int *mk)
{
  for (int t = 0; t < (U ? 2 : 1); t++) {
    const ro_csc *M = t ? U : A;
    for (ro_int k = M->p[j]; k < M->p[j + 1]; k++) {
      if (set) mk[M->i[k]] = id;
      else if (mark[M->i[k]] == id && !(skip && skip[M->i[k]])) return 1;
    }
  }
  return 0;
}

/* Split cols[nc] into groups differenced together (opt->group: columns whose Jacobian
 * rows are disjoint and whose Hessian rows are, but for rows that are themselves
 * checked columns (w->listed), first fit in order; else one column each):
 * the columns group by group into gc[nc], group k is gc[gs[k] .. gs[k + 1]).  left[nc]:
 * scratch.  Returns the number of groups. */
static ro_int make_groups(work *w, const ro_int *cols, ro_int nc, int group, ro_int *gc,
                          ro_int *gs, ro_int *left)
{
  ro_int nleft = nc, ng = 0, k = 0;
  memcpy(left, cols, sizeof(ro_int) * (size_t)nc);
  for (ro_int i = 0; i < w->m; i++) w->gm_j[i] = -1;
  for (ro_int i = 0; i < w->n; i++) w->gm_h[i] = -1;
  while (nleft > 0) {
    ro_int keep = 0;
    gs[ng] = k;
    for (ro_int t = 0; t < nleft; t++) {
      ro_int j = left[t];
      int clash = k > gs[ng] && (!group || hits(w->J, NULL, j, w->gm_j, ng, NULL, 0, NULL) ||
                                 hits(w->H, w->Hu, j, w->gm_h, ng, w->listed, 0, NULL));
      if (clash) {
        left[keep++] = j;
        continue;
      }
      hits(w->J, NULL, j, NULL, ng, NULL, 1, w->gm_j);
      hits(w->H, w->Hu, j, NULL, ng, NULL, 1, w->gm_h);
      gc[k++] = j;
    }
    nleft = keep, ng++;
  }
  gs[ng] = k;
  return ng;
}

ro_status ro_nlp_check_derivatives_opt(const ro_nlp *nlp, const double *x,
                                       const double *lambda, const ro_deriv_options *opt,
                                       ro_deriv_check *chk, ro_error *err)
{
  work w;
  struct timespec t0;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  memset(chk, 0, sizeof *chk);
  chk->jac_row = chk->jac_col = chk->hess_row = chk->hess_col = -1;
  chk->n = nlp->n;
  ro_int nc = opt->cols ? opt->ncols : nlp->n;
  ro_status st = setup(nlp, x, lambda, &w, err);
  ro_int *buf = ro_malloc(sizeof(ro_int) * (size_t)(4 * nc + 2));
  w.listed = ro_calloc((size_t)w.n + 1, 1);
  if (st == RO_OK && (!buf || !w.listed))
    st = ro_error_set(err, RO_ERR_NOMEM, "derivative check: out of memory");
  for (ro_int k = 0; st == RO_OK && k < nc; k++) {
    buf[k] = opt->cols ? opt->cols[k] : k;
    if (buf[k] < 0 || buf[k] >= w.n)
      st = ro_error_set(err, RO_ERR_INPUT, "derivative check: column %d outside [0, %d)", buf[k], w.n);
    else w.listed[buf[k]] = 1;
  }
  ro_int *gc = buf + nc, *gs = gc + nc, *left = gs + nc + 1;
  ro_int ng = st == RO_OK ? make_groups(&w, buf, nc, opt->group, gc, gs, left) : 0;
  for (ro_int g = 0; st == RO_OK && g < ng; g++) {
    if (check_group(nlp, &w, gc + gs[g], gs[g + 1] - gs[g], opt, chk))
      st = ro_error_set(err, RO_ERR_NUMERIC, "derivative check: evaluation failed near variable %d", gc[gs[g]]);
    chk->ncols = gs[g + 1], chk->ngroups = g + 1;
    if (st == RO_OK && opt->progress)
      opt->progress(opt->progress_ctx, gs[g + 1], nc, seconds_since(&t0));
  }
  ro_free(buf);
  work_free(&w);
  return st;
}

int ro_deriv_check_passed(const ro_deriv_check *chk)
{
  return chk->jac_worst <= RO_DERIV_JAC_TOL && chk->jac_missing == 0 &&
         chk->hess_worst <= RO_DERIV_HESS_TOL && chk->hess_missing == 0;
}
