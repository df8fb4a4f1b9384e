/* The KKT matrix of a collocation NLP under MUMPS: railopt's layout against per-interval
 * copies of the parameters (docs/collocation.md section 9.3).
 *
 * The matrix is Ipopt's augmented system at a point with its multipliers (an optimum of
 * the NLP), scaled by the NLP's scaling as Ipopt scales it,
 *   [ W + Sigma_x   0        J^T ]
 *   [ 0             Sigma_s  -E  ]
 *   [ J            -E^T       0  ],
 * W the Hessian of the Lagrangian, J the Jacobian, Sigma the barrier terms of the bounds
 * (z / gap), E picks the inequality rows, whose slacks Ipopt adds; no regularisation.  In the copy
 * layout every row that depends on the parameters p reads them from the copy p^(k) of
 * its interval k (the interval of the first state it touches), the Hessian's p x (x, u)
 * entries go to the copy of their state's interval, the shared p x p block is spread
 * evenly over the copies, and rows p^(k+1) - p^(k) = 0 chain the copies: the matrix of
 * the transcription with copies, up to those values. */
#include "kkt_layout.h"

#include <dmumps_c.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct trip {
  MUMPS_INT n, cap;
  MUMPS_INT *i, *j; /* 1-based, i >= j */
  double *a;
} trip;

typedef struct kkt {
  const ro_colloc *c;
  const ro_nlp *nlp;
  ro_int np, nint, ncopy;
  const double *nodes;
  ro_int *vint;  /* [n] interval of each variable (-1: parameter or none) */
  ro_int *rint;  /* [m] interval of each row's parameters */
} kkt;

static double cpu_now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int add(trip *t, ro_int r, ro_int c, double a)
{
  if (t->n == t->cap) {
    MUMPS_INT cap = t->cap ? 2 * t->cap : 4096;
    MUMPS_INT *i = realloc(t->i, sizeof *i * (size_t)cap), *j = i ? realloc(t->j, sizeof *j * (size_t)cap) : NULL;
    double *x = j ? realloc(t->a, sizeof *x * (size_t)cap) : NULL;
    if (i) t->i = i;
    if (j) t->j = j;
    if (x) t->a = x;
    if (!x) return 1;
    t->cap = cap;
  }
  t->i[t->n] = (r > c ? r : c) + 1, t->j[t->n] = (r > c ? c : r) + 1, t->a[t->n++] = a;
  return 0;
}

/* Interval of position s on the mesh (the last one for s1). */
static ro_int interval_of(const kkt *K, double s)
{
  ro_int lo = 0, hi = K->nint - 1;
  while (lo < hi) {
    ro_int mid = (lo + hi + 1) / 2;
    if (K->nodes[mid] <= s) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

/* Interval of each variable from its name ("... at s = X m"). */
static void var_intervals(kkt *K)
{
  char buf[160];
  for (ro_int j = 0; j < K->nlp->n; j++) {
    ro_colloc_var_name(K->c, j, buf, sizeof buf);
    const char *at = strstr(buf, "at s = ");
    K->vint[j] = j < K->np || !at ? -1 : interval_of(K, atof(at + 7));
  }
}

/* Interval of each row: that of the first variable it touches with one. */
static void row_intervals(kkt *K, const ro_int *ir, const ro_int *jc, ro_int nz)
{
  for (ro_int r = 0; r < K->nlp->m; r++) K->rint[r] = -1;
  for (ro_int k = 0; k < nz; k++) {
    ro_int q = K->vint[jc[k]], *t = &K->rint[ir[k]];
    if (q >= 0 && (*t < 0 || q < *t)) *t = q;
  }
  for (ro_int r = 0; r < K->nlp->m; r++)
    if (K->rint[r] < 0) K->rint[r] = 0;
}

/* Column of parameter j in copy k (copy 0: the original columns). */
static ro_int pcol(const kkt *K, ro_int k, ro_int j)
{
  return k == 0 ? j : K->nlp->n + (k - 1) * K->np + j;
}

static int hess_entry(const kkt *K, trip *t, double *diag, ro_int r, ro_int c, double a)
{
  ro_int np = K->np, nc = K->ncopy;
  int err = 0;
  if (r < np && c < np) { /* the shared p x p block */
    for (ro_int k = 0; k < nc; k++)
      if (r == c) diag[pcol(K, k, r)] += a / (double)nc;
      else err |= add(t, pcol(K, k, r), pcol(K, k, c), a / (double)nc);
    return err;
  }
  if (r == c) { diag[r] += a; return 0; }
  if (r < np || c < np) {
    ro_int p = r < np ? r : c, o = r < np ? c : r, k = K->vint[o] < 0 ? 0 : K->vint[o];
    return add(t, pcol(K, nc > 1 ? k : 0, p), o, a);
  }
  return add(t, r, c, a);
}

/* The barrier term of bound pair (lo, hi) at x with multipliers (zl, zu), Ipopt's Sigma. */
static double sigma(double x, double lo, double hi, double zl, double zu)
{
  double d = 0.0;
  if (lo > -1e19) d += fabs(zl) / fmax(x - lo, 1e-14);
  if (hi < 1e19) d += fabs(zu) / fmax(hi - x, 1e-14);
  return d;
}

/* The KKT triplets of K's layout at the point P, scaled as Ipopt scales them; *dim its
 * order.  Fixed variables (Ipopt's make_parameter) stay as 1 x 1 blocks. */
static int assemble(const kkt *K, const bench_kkt_point *P, trip *t, MUMPS_INT *dim)
{
  const ro_nlp *nlp = K->nlp;
  ro_int n = nlp->n, m = nlp->m, nj = nlp->nnz_jac, nh = nlp->nnz_hess, np = K->np;
  ro_int N = n + (K->ncopy - 1) * np, M = m + (K->ncopy - 1) * np;
  ro_int *ij = malloc(sizeof *ij * (size_t)(2 * (nj + nh)));
  double *val = malloc(sizeof *val * (size_t)(nj + nh + 4 * n + 4 * m + N));
  if (!ij || !val) return free(ij), free(val), 1;
  double *xl = val + nj + nh, *xu = xl + n, *gl = xu + n, *gu = gl + m, *g = gu + m;
  double *xs = g + m, *gs = xs + n, *diag = gs + m, of = 1.0;
  int err = nlp->jac_structure(nlp->data, ij, ij + nj) || nlp->eval_jac(nlp->data, P->v, 1, val) ||
            nlp->hess_structure(nlp->data, ij + 2 * nj, ij + 2 * nj + nh) ||
            nlp->eval_hess(nlp->data, P->v, 0, 1.0, P->mg, 1, val + nj) ||
            nlp->bounds(nlp->data, xl, xu, gl, gu) || nlp->eval_g(nlp->data, P->v, 0, g);
  for (ro_int j = 0; j < n; j++) xs[j] = 1.0;
  for (ro_int r = 0; r < m; r++) gs[r] = 1.0;
  if (!err && nlp->scaling) err = nlp->scaling(nlp->data, &of, xs, gs);
  memset(diag, 0, sizeof *diag * (size_t)N);
  for (ro_int k = 0; k < nh && !err; k++) {
    ro_int r = ij[2 * nj + k], c = ij[2 * nj + nh + k];
    if (xl[r] < xu[r] && xl[c] < xu[c])
      err |= hess_entry(K, t, diag, r, c, P->obj_scaling * val[nj + k] / (xs[r] * xs[c]));
  }
  for (ro_int j = 0; j < N; j++) {
    double d = j < n ? P->obj_scaling * sigma(P->v[j], xl[j], xu[j], P->ml[j], P->mu[j]) / (xs[j] * xs[j]) : 0.0;
    err |= add(t, j, j, j < n && xl[j] == xu[j] ? 1.0 : diag[j] + d);
  }
  for (ro_int k = 0; k < nj && !err; k++) {
    ro_int r = ij[k], cl = ij[nj + k];
    if (xl[cl] < xu[cl])
      err |= add(t, N + r, cl < np ? pcol(K, K->rint[r], cl) : cl, gs[r] * val[k] / xs[cl]);
  }
  for (ro_int k = 0, row = m; k + 1 < K->ncopy; k++)
    for (ro_int j = 0; j < np; j++, row++)
      err |= add(t, N + row, pcol(K, k + 1, j), 1.0) | add(t, N + row, pcol(K, k, j), -1.0);
  ro_int ns = 0; /* Ipopt's slacks of the inequality rows: [Sigma_s, -I; -I, 0] */
  for (ro_int r = 0; r < m && !err; r++) {
    if (gl[r] == gu[r]) continue;
    double ss = P->obj_scaling * sigma(g[r], gl[r], gu[r], P->mg[r], P->mg[r]) / (gs[r] * gs[r]);
    ro_int sc = N + M + ns++;
    err |= add(t, sc, sc, ss) | add(t, N + r, sc, -1.0);
  }
  for (ro_int r = 0; r < M; r++) err |= add(t, N + r, N + r, 0.0);
  *dim = N + M + ns;
  free(ij), free(val);
  return err;
}

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* MUMPS as Ipopt 3.11.9 drives it with railopt's options (src/nlp/ipopt_solve.c):
 * symmetric indefinite, no weighted matching (ICNTL(6) = 0), no scaling, no iterative
 * refinement, workspace 200 %, pivot tolerance 1e-6. */
static void configure(DMUMPS_STRUC_C *id, int order)
{
  id->icntl[0] = id->icntl[1] = id->icntl[2] = id->icntl[3] = 0;
  id->icntl[5] = 0, id->icntl[6] = order, id->icntl[7] = 0, id->icntl[9] = 0;
  id->icntl[12] = 1, id->icntl[13] = 200, id->cntl[0] = 1e-6;
}

/* Overrides "icntlN=V,cntlN=V,..." (MUMPS's 1-based numbers) on top of configure();
 * returns nonzero on a malformed item. */
static int apply_controls(DMUMPS_STRUC_C *id, const char *s)
{
  while (s && *s) {
    int k = 0, len = 0;
    double v = 0;
    if (sscanf(s, " icntl%d=%lf%n", &k, &v, &len) == 2 && k >= 1 && k <= 60)
      id->icntl[k - 1] = (MUMPS_INT)v;
    else if (sscanf(s, " cntl%d=%lf%n", &k, &v, &len) == 2 && k >= 1 && k <= 15)
      id->cntl[k - 1] = v;
    else return 1;
    s += len;
    s += *s == ',';
  }
  return 0;
}

static int measure(trip *t, MUMPS_INT dim, int order, int reps, const char *label,
                   const char *ctl)
{
  DMUMPS_STRUC_C id;
  memset(&id, 0, sizeof id);
  id.job = -1, id.par = 1, id.sym = 2, id.comm_fortran = -987654;
  dmumps_c(&id);
  configure(&id, order);
  if (apply_controls(&id, ctl)) {
    printf("| %s | bad controls (allowed icntlN=V,cntlN=V) |\n", label);
    return 1;
  }
  id.n = dim, id.nz = t->n, id.irn = t->i, id.jcn = t->j, id.a = t->a;
  double t0 = cpu_now(), tf[64];
  id.job = 1;
  dmumps_c(&id);
  double ta = cpu_now() - t0;
  int ok = id.info[0] >= 0;
  for (int k = 0; k < reps && ok; k++) {
    t0 = cpu_now(), id.job = 2;
    dmumps_c(&id);
    tf[k] = cpu_now() - t0, ok = id.info[0] >= 0;
  }
  if (ok) {
    qsort(tf, (size_t)reps, sizeof *tf, cmp);
    printf("| %s | %d | %d | %.3f | %.3g | %.3g | %d | %d | %.1f | %d |\n", label, (int)dim,
           (int)t->n, ta, id.rinfog[0], id.rinfog[2], (int)id.infog[8], (int)id.infog[12],
           1e3 * tf[reps / 2], (int)id.infog[6]);
  } else printf("| %s | MUMPS failed: INFO(1) = %d |\n", label, (int)id.info[0]);
  id.job = -2;
  dmumps_c(&id);
  return !ok;
}

static int layout(kkt *K, ro_int ncopy, const bench_kkt_point *P, int order, int reps,
                  const char *label, const char *ctl)
{
  trip t = {0, 0, NULL, NULL, NULL};
  MUMPS_INT dim = 0;
  K->ncopy = ncopy;
  int err = assemble(K, P, &t, &dim) || measure(&t, dim, order, reps, label, ctl);
  free(t.i), free(t.j), free(t.a);
  return err;
}

/* RO_KKT_MUMPS="ctl;ctl;...": railopt's layout once per ';'-separated control set */
static int sweep_controls(kkt *K, const bench_kkt_point *P, int reps, const char *sweep)
{
  char item[256];
  int err = 0;
  while (*sweep) {
    size_t len = strcspn(sweep, ";");
    if (len >= sizeof item) return 1;
    memcpy(item, sweep, len), item[len] = 0;
    err |= layout(K, 1, P, 0, reps, item, item);
    sweep += len + (sweep[len] == ';');
  }
  return err;
}

int bench_kkt_layouts(const ro_colloc *c, ro_int np, const bench_kkt_point *P, int reps)
{
  ro_colloc_sizes sz;
  ro_colloc_get_sizes(c, &sz);
  kkt K = {c, ro_colloc_nlp(c), np, sz.nintervals, 1, ro_colloc_nodes(c), NULL, NULL};
  const ro_nlp *nlp = K.nlp;
  ro_int nj = nlp->nnz_jac, *ij = malloc(sizeof *ij * (size_t)(2 * nj));
  K.vint = malloc(sizeof *K.vint * (size_t)nlp->n);
  K.rint = malloc(sizeof *K.rint * (size_t)nlp->m);
  int err = !ij || !K.vint || !K.rint || nlp->jac_structure(nlp->data, ij, ij + nj);
  if (reps < 1 || reps > 64) reps = 3;
  if (!err) {
    var_intervals(&K);
    row_intervals(&K, ij, ij + nj, nj);
    printf("KKT: %d variables, %d rows, %d parameters, %d intervals; factorisation: median of "
           "%d, CPU\n\n", (int)nlp->n, (int)nlp->m, (int)np, (int)K.nint, reps);
    printf("| layout | KKT order | entries | analysis s | est. flops | flops | factor entries | "
           "delayed pivots | factorisation ms | ordering used |\n| --- | --- | --- | --- | --- "
           "| --- | --- | --- | --- | --- |\n");
    const char *sweep = getenv("RO_KKT_MUMPS");
    if (sweep) err = sweep_controls(&K, P, reps, sweep);
    else
      err = layout(&K, 1, P, 0, reps, "railopt's, AMD", NULL) ||
            layout(&K, 1, P, 6, reps, "railopt's, QAMD", NULL) ||
            layout(&K, K.nint, P, 0, reps, "copies per interval, AMD", NULL);
  }
  free(ij), free(K.vint), free(K.rint);
  return err;
}
