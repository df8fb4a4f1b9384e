/* The derivative tape of the vehicle models: nodes, and the reverse sweep that
 * accumulates the exact Hessian (ad.h; docs/vehicle-model.md section 9). */
#include "ad.h"
#include "railopt/alloc.h"

ro_ad_tape *ro_ad_tape_alloc(int cap)
{
  ro_ad_tape *T = ro_calloc(1, sizeof *T);
  if (!T) return NULL;
  T->cap = cap;
  T->g = ro_malloc(sizeof(double) * (size_t)cap * RO_AD_MAXN);
  T->np = ro_malloc((size_t)cap);
  T->nh = ro_malloc((size_t)cap);
  T->par = ro_malloc(sizeof(int) * (size_t)cap * RO_AD_MAXP);
  T->dp = ro_malloc(sizeof(double) * (size_t)cap * RO_AD_MAXP);
  T->hs = ro_malloc((size_t)cap * RO_AD_MAXH * 2);
  T->hv = ro_malloc(sizeof(double) * (size_t)cap * RO_AD_MAXH);
  T->adj = ro_malloc(sizeof(double) * (size_t)cap);
  if (!T->g || !T->np || !T->nh || !T->par || !T->dp || !T->hs || !T->hv || !T->adj) {
    ro_ad_tape_free(T);
    return NULL;
  }
  return T;
}

void ro_ad_tape_free(ro_ad_tape *T)
{
  if (!T) return;
  ro_free(T->g), ro_free(T->np), ro_free(T->nh), ro_free(T->par), ro_free(T->dp);
  ro_free(T->hs), ro_free(T->hv), ro_free(T->adj);
  ro_free(T);
}

void ro_ad_begin(ro_ad_tape *T, int mode, int n)
{
  T->mode = mode;
  T->n = n;
  T->ld = (n + 3) & ~3;
  T->len = 0;
  T->overflow = n > RO_AD_MAXN;
  if (T->overflow) T->mode = RO_AD_VAL;
}

void ro_ad_grad(const ro_ad_tape *T, ro_ad a, double *out)
{
  for (int j = 0; j < T->n; j++) out[j] = ro_ad_dj(T, a, j);
}

/* A new node index, or -1 (and the overflow flag) when the tape is full. */
static int take(ro_ad_tape *T)
{
  if (T->len >= T->cap) {
    T->overflow = 1;
    return -1;
  }
  return T->len++;
}

ro_ad ro_ad_in_slow(ro_ad_tape *T, double v, int k)
{
  ro_ad r = {v, -1};
  int i = take(T);
  if (i < 0) return r;
  double *o = T->g + (size_t)i * (size_t)T->ld;
  memset(o, 0, sizeof(double) * (size_t)T->ld);
  o[k] = 1.0;
  T->np[i] = T->nh[i] = 0;
  T->adj[i] = 0.0;
  r.i = i;
  return r;
}

/* o = sum_p d[p] g(par[p]) in blocks of four (the stride is padded): the compiler's SLP
 * pass vectorises them. */
static void combine(ro_ad_tape *T, double *restrict o, int np, const int *par, const double *d)
{
  int ld = T->ld;
  const double *g0 = T->g + (size_t)par[0] * (size_t)ld;
  double c0 = d[0];
  for (int j = 0; j < ld; j += 4) {
    o[j] = c0 * g0[j], o[j + 1] = c0 * g0[j + 1];
    o[j + 2] = c0 * g0[j + 2], o[j + 3] = c0 * g0[j + 3];
  }
  for (int p = 1; p < np; p++) {
    const double *gp = T->g + (size_t)par[p] * (size_t)ld;
    double c = d[p];
    for (int j = 0; j < ld; j += 4) {
      o[j] += c * gp[j], o[j + 1] += c * gp[j + 1];
      o[j + 2] += c * gp[j + 2], o[j + 3] += c * gp[j + 3];
    }
  }
}

ro_ad ro_ad_new(ro_ad_tape *T, double v, int np, const ro_ad *p, const double *d, int nh,
                const unsigned char *hi, const unsigned char *hj, const double *hv)
{
  ro_ad r = {v, -1};
  if (T->mode == RO_AD_VAL) return r;
  /* keep the parents that are nodes with a first or a second partial */
  int keep[RO_AD_MAXP], slot[RO_AD_MAXP], par[RO_AD_MAXP], m = 0;
  double dd[RO_AD_MAXP];
  for (int q = 0; q < np; q++) {
    int used = p[q].i >= 0 && d[q] != 0.0;
    for (int t = 0; !used && p[q].i >= 0 && t < nh; t++)
      used = hv[t] != 0.0 && (hi[t] == q || hj[t] == q) && p[hi[t]].i >= 0 && p[hj[t]].i >= 0;
    keep[q] = used;
    slot[q] = used ? m : -1;
    if (used) par[m] = p[q].i, dd[m++] = d[q];
  }
  if (m == 0) return r;
  int k = take(T);
  if (k < 0) return r;
  combine(T, T->g + (size_t)k * (size_t)T->ld, m, par, dd);
  if (T->mode == RO_AD_HESS) {
    int h = 0;
    for (int q = 0; q < m; q++) T->par[k * RO_AD_MAXP + q] = par[q], T->dp[k * RO_AD_MAXP + q] = dd[q];
    for (int t = 0; t < nh; t++) {
      if (hv[t] == 0.0 || !keep[hi[t]] || !keep[hj[t]]) continue;
      T->hs[(k * RO_AD_MAXH + h) * 2] = (unsigned char)slot[hi[t]];
      T->hs[(k * RO_AD_MAXH + h) * 2 + 1] = (unsigned char)slot[hj[t]];
      T->hv[k * RO_AD_MAXH + h++] = hv[t];
    }
    T->np[k] = (unsigned char)m, T->nh[k] = (unsigned char)h;
    T->adj[k] = 0.0;
  }
  r.i = k;
  return r;
}

ro_ad ro_ad_node_slow(ro_ad_tape *T, double v, ro_ad a, double da, ro_ad b, double db,
                      double haa, double hab, double hbb)
{
  ro_ad r = {v, -1};
  if (a.i < 0) da = 0.0, haa = hab = 0.0;
  if (b.i < 0) db = 0.0, hbb = hab = 0.0;
  /* a parent with no first or second partial does not depend on the node */
  int ua = da != 0.0 || haa != 0.0 || hab != 0.0, ub = db != 0.0 || hbb != 0.0 || hab != 0.0;
  if (!ua && !ub) return r;
  int k = take(T);
  if (k < 0) return r;
  int par[2], m = 0;
  double d[2];
  if (ua) par[m] = a.i, d[m++] = da;
  if (ub) par[m] = b.i, d[m++] = db;
  combine(T, T->g + (size_t)k * (size_t)T->ld, m, par, d);
  if (T->mode == RO_AD_HESS) {
    int *P = T->par + k * RO_AD_MAXP, h = 0;
    double *D = T->dp + k * RO_AD_MAXP, *H = T->hv + k * RO_AD_MAXH;
    unsigned char *S = T->hs + k * RO_AD_MAXH * 2, sb = (unsigned char)(ua ? 1 : 0);
    for (int q = 0; q < m; q++) P[q] = par[q], D[q] = d[q];
    if (haa != 0.0) S[2 * h] = S[2 * h + 1] = 0, H[h++] = haa;
    if (hab != 0.0) S[2 * h] = 0, S[2 * h + 1] = 1, H[h++] = hab;
    if (hbb != 0.0) S[2 * h] = S[2 * h + 1] = sb, H[h++] = hbb;
    T->np[k] = (unsigned char)m, T->nh[k] = (unsigned char)h;
    T->adj[k] = 0.0;
  }
  r.i = k;
  return r;
}

ro_ad ro_ad_sop_slow(ro_ad_tape *T, double v, int np, const double *c, const ro_ad *a,
                     const ro_ad *b, int nl, const double *l, const ro_ad *u)
{
  ro_ad p[RO_AD_MAXP];
  double d[RO_AD_MAXP], hv[RO_AD_MAXH];
  unsigned char hi[RO_AD_MAXH], hj[RO_AD_MAXH];
  int n = 0;
  for (int k = 0; k < np; k++) {
    /* c a b: partials c b, c a; the cross term c (slots n, n + 1) */
    p[n] = a[k], d[n] = c[k] * b[k].v;
    p[n + 1] = b[k], d[n + 1] = c[k] * a[k].v;
    hi[k] = (unsigned char)n, hj[k] = (unsigned char)(n + 1), hv[k] = c[k];
    n += 2;
  }
  for (int m = 0; m < nl; m++) p[n] = u[m], d[n++] = l[m];
  return ro_ad_new(T, v, n, p, d, np, hi, hj, hv);
}

/* Indices and values of the nonzero entries of the union of the gradients ga, gb
 * (either may be NULL), in increasing order. */
static int support(const double *ga, const double *gb, int n, int *idx, double *va,
                   double *vb)
{
  int m = 0;
  for (int j = 0; j < n; j++) {
    double a = ga ? ga[j] : 0.0, b = gb ? gb[j] : 0.0;
    if (a == 0.0 && b == 0.0) continue;
    idx[m] = j, va[m] = a, vb[m] = b;
    m++;
  }
  return m;
}

/* H += h ga ga^T (a term of one parent slot: same = 1) or h (ga gb^T + gb ga^T) (two
 * slots, possibly the same node), lower triangle. */
static void rank_update(double *H, int n, double h, const double *ga, const double *gb,
                        int same)
{
  int idx[RO_AD_MAXN];
  double va[RO_AD_MAXN], vb[RO_AD_MAXN];
  int m = support(ga, same ? NULL : gb, n, idx, va, vb);
  for (int p = 0; p < m; p++) {
    double *row = H + idx[p] * (idx[p] + 1) / 2;
    if (same) {
      double ca = h * va[p];
      for (int q = 0; q <= p; q++) row[idx[q]] += ca * va[q];
    } else {
      double ca = h * vb[p], cb = h * va[p];
      for (int q = 0; q <= p; q++) row[idx[q]] += ca * va[q] + cb * vb[q];
    }
  }
}

void ro_ad_hessian(ro_ad_tape *T, double *H)
{
  const int n = T->n, ld = T->ld;
  for (int k = T->len - 1; k >= 0; k--) {
    double w = T->adj[k];
    if (w == 0.0) continue;
    const int *par = T->par + k * RO_AD_MAXP;
    const double *dp = T->dp + k * RO_AD_MAXP;
    for (int q = 0; q < T->np[k]; q++) T->adj[par[q]] += w * dp[q];
    for (int t = 0; t < T->nh[k]; t++) {
      const unsigned char *s = T->hs + (k * RO_AD_MAXH + t) * 2;
      const double *gi = T->g + (size_t)par[s[0]] * (size_t)ld;
      const double *gj = T->g + (size_t)par[s[1]] * (size_t)ld;
      rank_update(H, n, w * T->hv[k * RO_AD_MAXH + t], gi, gj, s[0] == s[1]);
    }
  }
}
