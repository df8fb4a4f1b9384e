/* Solution derivatives from the KKT system at a solution, the active set fixed
 * (sensitivity.h; docs/sensitivity.md section 2): one KLU factorisation of
 *   K = [H_FF  J_AF^T; J_AF  0]
 * and one solve per parameter. */
#include "railopt/sensitivity.h"
#include "railopt/alloc.h"
#include "railopt/csc.h"

#include <klu.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define INF_BOUND 1e19

/* Active set: col[j] = position among the free variables or -1 (fixed or at a bound;
 * side[j] = -1 lower, +1 upper, 0 fixed), row[i] = position after them or -1. */
typedef struct kkt_set {
  ro_int n, m, nf, na;
  ro_int *col, *row;
  int *side;
  double *xl, *xu, *gl, *gu, *g;
} kkt_set;

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A bound side is active when its multiplier (the right sign) is at least its slack. */
static int side_active(double bound, double slack, double mult)
{
  return fabs(bound) < INF_BOUND && mult > 0 && mult >= slack;
}

static int weak(double bound, double slack, double mult, double mmax)
{
  return fabs(bound) < INF_BOUND && slack <= RO_SENS_WEAK_SLACK * (1 + fabs(bound)) &&
         fabs(mult) < RO_SENS_WEAK_MULT * (1 + mmax);
}

static void classify_vars(kkt_set *s, const double *x, const double *ml, const double *mu,
                          ro_nlp_sens_info *info)
{
  for (ro_int j = 0; j < s->n; j++) {
    s->side[j] = 0, s->col[j] = -1;
    if (s->xl[j] == s->xu[j]) info->n_fixed++;
    else if (side_active(s->xl[j], x[j] - s->xl[j], ml[j])) s->side[j] = -1;
    else if (side_active(s->xu[j], s->xu[j] - x[j], mu[j])) s->side[j] = 1;
    else s->col[j] = s->nf++;
    if (s->side[j]) info->n_at_bound++;
  }
}

static void classify_rows(kkt_set *s, const double *mg, ro_nlp_sens_info *info)
{
  double mmax = 0.0;
  for (ro_int i = 0; i < s->m; i++) mmax = fmax(mmax, fabs(mg[i]));
  for (ro_int i = 0; i < s->m; i++) {
    double lo = s->g[i] - s->gl[i], hi = s->gu[i] - s->g[i];
    int eq = s->gl[i] == s->gu[i];
    int act = eq || side_active(s->gl[i], lo, -mg[i]) || side_active(s->gu[i], hi, mg[i]);
    s->row[i] = act ? s->nf + s->na++ : -1;
    info->n_rows_eq += eq, info->n_rows_active += act && !eq;
    if (!eq && !act) info->n_weak += weak(s->gl[i], lo, mg[i], mmax) + weak(s->gu[i], hi, mg[i], mmax);
  }
}

/* Derivative of the bound variable j sits on (0 for a free variable). */
static double dx_bound(const kkt_set *s, const ro_nlp_dp *d, ro_int j)
{
  if (s->col[j] >= 0) return 0.0;
  return s->side[j] > 0 ? d->dxu[j] : d->dxl[j];
}

/* Right-hand side of one parameter: -[dgradL_F + H_{F,B} dx_B; dg_A - db_A + J_{A,B}
 * dx_B], dx_B the derivatives of the bounds of the variables not in F. */
static void rhs(const kkt_set *s, const ro_nlp_dp *d, const ro_int *hi, const ro_int *hj,
                const double *hv, ro_int nh, const ro_int *ji, const ro_int *jj,
                const double *jv, ro_int nj, const double *mg, double *r)
{
  for (ro_int j = 0; j < s->n; j++)
    if (s->col[j] >= 0) r[s->col[j]] = -d->dgrad_l[j];
  for (ro_int i = 0; i < s->m; i++)
    if (s->row[i] >= 0) r[s->row[i]] = -(d->dg[i] - (mg[i] > 0 ? d->dgu[i] : d->dgl[i]));
  for (ro_int k = 0; k < nh; k++) {
    ro_int a = hi[k], b = hj[k];
    if (s->col[a] >= 0) r[s->col[a]] -= hv[k] * dx_bound(s, d, b);
    if (a != b && s->col[b] >= 0) r[s->col[b]] -= hv[k] * dx_bound(s, d, a);
  }
  for (ro_int k = 0; k < nj; k++)
    if (s->row[ji[k]] >= 0) r[s->row[ji[k]]] -= jv[k] * dx_bound(s, d, jj[k]);
}

/* Triplets of K from the Hessian (lower triangle) and the Jacobian. */
static ro_int triplets(const kkt_set *s, const ro_int *hi, const ro_int *hj, const double *hv,
                       ro_int nh, const ro_int *ji, const ro_int *jj, const double *jv,
                       ro_int nj, ro_int *ti, ro_int *tj, double *tv)
{
  ro_int t = 0;
  for (ro_int k = 0; k < nh; k++) {
    ro_int a = s->col[hi[k]], b = s->col[hj[k]];
    if (a < 0 || b < 0) continue;
    ti[t] = a, tj[t] = b, tv[t++] = hv[k];
    if (a != b) ti[t] = b, tj[t] = a, tv[t++] = hv[k];
  }
  for (ro_int k = 0; k < nj; k++) {
    ro_int a = s->row[ji[k]], b = s->col[jj[k]];
    if (a < 0 || b < 0) continue;
    ti[t] = a, tj[t] = b, tv[t++] = jv[k];
    ti[t] = b, tj[t] = a, tv[t++] = jv[k];
  }
  for (ro_int i = 0; i < s->m; i++) /* the multipliers' zero diagonal, for the pattern */
    if (s->row[i] >= 0) ti[t] = tj[t] = s->row[i], tv[t++] = 0.0;
  return t;
}

/* r = K x - b and its infinity norm relative to |b|'s (b = 0: absolute). */
static double residual(const ro_csc *K, const double *x, const double *b, double *r)
{
  double rn = 0.0, en = 0.0;
  for (ro_int i = 0; i < K->n; i++) r[i] = -b[i];
  ro_csc_gaxpy(K, x, r);
  for (ro_int i = 0; i < K->n; i++) en = fmax(en, fabs(r[i])), rn = fmax(rn, fabs(b[i]));
  return rn > 0 ? en / rn : en;
}

/* Factor K once, solve every right-hand side in B[np * dim] with one step of iterative
 * refinement, the final residual into info. */
static ro_status factor_solve(ro_csc *K, ro_int np, double *B, ro_nlp_sens_info *info,
                              ro_error *err)
{
  ro_int N = K->n;
  double *B0 = ro_malloc(sizeof(double) * (size_t)(2 * N * np + 1)), *R = B0 + N * np;
  if (!B0) return ro_error_set(err, RO_ERR_NOMEM, "sensitivity: out of memory");
  memcpy(B0, B, sizeof(double) * (size_t)(N * np));
  klu_common cm;
  klu_defaults(&cm);
  klu_symbolic *sym = klu_analyze(N, K->p, K->i, &cm); /* BTF, AMD */
  klu_numeric *num = sym ? klu_factor(K->p, K->i, K->x, sym, &cm) : NULL;
  int ok = num && klu_solve(sym, num, N, np, B, &cm) && klu_rcond(sym, num, &cm);
  info->rcond = ok ? cm.rcond : 0.0;
  for (ro_int k = 0; ok && k < np; k++) residual(K, B + k * N, B0 + k * N, R + k * N);
  ok = ok && klu_solve(sym, num, N, np, R, &cm);
  info->resid = 0.0;
  for (ro_int k = 0; ok && k < np * N; k++) B[k] -= R[k];
  for (ro_int k = 0; ok && k < np; k++)
    info->resid = fmax(info->resid, residual(K, B + k * N, B0 + k * N, R));
  if (num) klu_free_numeric(&num, &cm);
  if (sym) klu_free_symbolic(&sym, &cm);
  ro_free(B0);
  if (!ok) return ro_error_set(err, RO_ERR_NUMERIC, "sensitivity: the KKT matrix (order %d) is "
                               "singular at the solution (KLU status %d): a degenerate active "
                               "set or no second-order sufficiency (docs/sensitivity.md)", N, cm.status);
  return RO_OK;
}

/* Work space of one sensitivity solve, one block each for doubles and ints. */
typedef struct kkt_ws {
  double *dw;
  ro_int *iw;
  double *hv, *jv, *tv, *B;
  ro_int *hi, *hj, *ji, *jj, *ti, *tj, *map;
} kkt_ws;

static int ws_alloc(kkt_ws *w, kkt_set *s, const ro_nlp *nlp, ro_int np)
{
  ro_int n = nlp->n, m = nlp->m, nh = nlp->nnz_hess, nj = nlp->nnz_jac;
  ro_int nt = 2 * nh + 2 * nj + m, N = n + m;
  w->dw = ro_malloc(sizeof(double) * (size_t)(nh + nj + nt + np * N + 3 * n + 3 * m + 1));
  w->iw = ro_malloc(sizeof(ro_int) * (size_t)(2 * nh + 2 * nj + 3 * nt + 3 * n + m + 1));
  if (!w->dw || !w->iw) return 0;
  w->hv = w->dw, w->jv = w->hv + nh, w->tv = w->jv + nj, w->B = w->tv + nt;
  s->xl = w->B + np * N, s->xu = s->xl + n, s->gl = s->xu + n, s->gu = s->gl + m, s->g = s->gu + m;
  w->hi = w->iw, w->hj = w->hi + nh, w->ji = w->hj + nh, w->jj = w->ji + nj;
  w->ti = w->jj + nj, w->tj = w->ti + nt, w->map = w->tj + nt;
  s->col = w->map + nt, s->row = s->col + n, s->side = (int *)(s->row + m);
  return 1;
}

static int eval_all(const ro_nlp *nlp, const double *x, const double *mg, kkt_set *s, kkt_ws *w)
{
  void *d = nlp->data;
  return nlp->bounds(d, s->xl, s->xu, s->gl, s->gu) || nlp->eval_g(d, x, 1, s->g) ||
         nlp->jac_structure(d, w->ji, w->jj) || nlp->eval_jac(d, x, 0, w->jv) ||
         nlp->hess_structure(d, w->hi, w->hj) ||
         nlp->eval_hess(d, x, 0, 1.0, mg, 1, w->hv);
}

/* dx of every variable from the solution of K: the free ones from B, the others their
 * bound's derivative. */
static void scatter(const kkt_set *s, const ro_nlp_dp *dp, ro_int np, const double *B,
                    ro_int N, double *dx)
{
  for (ro_int k = 0; k < np; k++)
    for (ro_int j = 0; j < s->n; j++)
      dx[k * s->n + j] = s->col[j] >= 0 ? B[k * N + s->col[j]] : dx_bound(s, &dp[k], j);
}

ro_status ro_nlp_sensitivity(const ro_nlp *nlp, const double *x, const double *mg,
                             const double *ml, const double *mu, ro_int np,
                             const ro_nlp_dp *dp, double *dx, ro_nlp_sens_info *info,
                             ro_error *err)
{
  double t0 = now();
  memset(info, 0, sizeof *info);
  if (!nlp->hess_structure || nlp->nnz_hess <= 0)
    return ro_error_set(err, RO_ERR_UNSUPPORTED, "sensitivity: the NLP has no exact Hessian");
  kkt_set s = {.n = nlp->n, .m = nlp->m};
  kkt_ws w;
  ro_csc *K = NULL;
  ro_status st = ws_alloc(&w, &s, nlp, np) ? RO_OK : RO_ERR_NOMEM;
  if (st == RO_OK && eval_all(nlp, x, mg, &s, &w)) st = RO_ERR_NUMERIC;
  if (st == RO_OK) {
    classify_vars(&s, x, ml, mu, info);
    classify_rows(&s, mg, info);
    ro_int N = s.nf + s.na, nt = triplets(&s, w.hi, w.hj, w.hv, nlp->nnz_hess, w.ji, w.jj, w.jv,
                                         nlp->nnz_jac, w.ti, w.tj, w.tv);
    info->n_free = s.nf, info->dim = N;
    K = ro_csc_compress(N, N, nt, w.ti, w.tj, w.map);
    K = K ? K : NULL;
    if (K && !(K->x = ro_calloc((size_t)K->p[N] + 1, sizeof(double)))) ro_csc_free(K), K = NULL;
    st = K ? RO_OK : RO_ERR_NOMEM;
    for (ro_int k = 0; K && k < nt; k++) K->x[w.map[k]] += w.tv[k];
    if (K) info->nnz = K->p[N];
    for (ro_int k = 0; K && k < np; k++)
      rhs(&s, &dp[k], w.hi, w.hj, w.hv, nlp->nnz_hess, w.ji, w.jj, w.jv, nlp->nnz_jac, mg,
          w.B + k * N);
    if (K) st = factor_solve(K, np, w.B, info, err);
    if (st == RO_OK) scatter(&s, dp, np, w.B, N, dx);
  } else if (st == RO_ERR_NUMERIC) {
    ro_error_set(err, st, "sensitivity: the NLP cannot be evaluated at the solution");
  }
  if (st == RO_ERR_NOMEM) ro_error_set(err, st, "sensitivity: out of memory");
  ro_csc_free(K);
  ro_free(w.dw), ro_free(w.iw);
  info->wall_s = now() - t0;
  return st;
}
