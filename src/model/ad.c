/* The derivative tape of the vehicle models: nodes, and the reverse sweep that
 * accumulates the exact Hessian (ad.h; docs/vehicle-model.md sections 9 and 14).
 *
 * The sweeps over gradients (forward) and second-order adjoints (reverse) are written
 * once as inline kernels of the stride ld and instantiated for every stride 4, 8, ..., 40
 * (a switch on ld): with the stride a constant GCC unrolls and vectorises them at -O2,
 * which halves their cost against loops of variable length. */
#include "ad.h"
#include "railopt/alloc.h"

/* The two sweeps are also compiled for AVX2 where GCC can choose at load time (an ifunc
 * on x86-64): four doubles per instruction instead of two.  The arithmetic is the same
 * (no contraction into fused multiply-adds in ISO C mode), so the results are identical
 * to the last bit on either path.  The clones are static (an exported ifunc would ignore
 * -fvisibility=hidden), called by the tape's functions. */
/* A sanitizer build (GCC's __SANITIZE_ADDRESS__, docs/testing.md section 2) runs the same
 * kernels with the stride a run-time value (the switch's default case) and without the
 * AVX2 clone: instrumented, the ten unrolled copies took GCC over 13 minutes to compile.
 * The loads and stores ASan checks are the same source lines. */
#if defined(__SANITIZE_ADDRESS__)
#define RO_AD_SANITIZED 1
#else
#define RO_AD_SANITIZED 0
#endif

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !RO_AD_SANITIZED
#define RO_AD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RO_AD_CLONES
#endif
/* The kernels of a constant stride are inlined into every case of the switches. */
#if defined(__GNUC__)
#define RO_AD_KERNEL static inline __attribute__((always_inline))
#else
#define RO_AD_KERNEL static inline
#endif

ro_ad_tape *ro_ad_tape_alloc(int cap)
{
  ro_ad_tape *T = ro_calloc(1, sizeof *T);
  if (!T) return NULL;
  size_t c = (size_t)cap;
  T->cap = cap;
  T->g = ro_malloc(sizeof(double) * c * RO_AD_MAXN);
  T->gd = ro_malloc(sizeof(double) * c * RO_AD_MAXN);
  T->par = ro_malloc(sizeof(int) * c * RO_AD_MAXP);
  T->dp = ro_malloc(sizeof(double) * c * RO_AD_MAXP);
  T->hv = ro_malloc(sizeof(double) * c * RO_AD_MAXH);
  T->adj = ro_malloc(sizeof(double) * c);
  T->al = ro_malloc(sizeof(ro_ad_alias) * c);
  /* the byte arrays in one block: np, nh, gon, hs */
  T->np = ro_malloc(c * (3 + 2 * RO_AD_MAXH));
  if (!T->g || !T->gd || !T->par || !T->dp || !T->hv || !T->adj || !T->np || !T->al) {
    ro_ad_tape_free(T);
    return NULL;
  }
  T->nh = T->np + c, T->gon = T->nh + c, T->hs = T->gon + c;
  return T;
}

void ro_ad_tape_free(ro_ad_tape *T)
{
  if (!T) return;
  ro_free(T->g), ro_free(T->gd), ro_free(T->par), ro_free(T->dp), ro_free(T->hv);
  ro_free(T->adj), ro_free(T->np), ro_free(T->al);
  ro_free(T);
}

void ro_ad_begin(ro_ad_tape *T, int mode, int n)
{
  T->mode = mode;
  T->n = n;
  T->ld = (n + 3) & ~3;
  T->len = T->nal = T->done = 0;
  T->overflow = n > RO_AD_MAXN;
  if (T->overflow) T->mode = RO_AD_VAL;
  for (int k = 0; mode == RO_AD_HESS && k < RO_AD_MAXN; k++) T->in[k] = -1;
}

void ro_ad_begin_tan(ro_ad_tape *T, int n, int nexp, const double *tin)
{
  ro_ad_begin(T, RO_AD_GRAD, n);
  T->ld = RO_AD_TAN_LD;
  T->nexp = nexp, T->tin = tin;
  if (n - nexp > RO_AD_TAN_IMP) T->overflow = 1, T->mode = RO_AD_VAL;
  else if (!T->overflow) T->mode = RO_AD_TAN;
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

/* ---- kernels of a constant stride -------------------------------------------------- */

/* o = c x and o += c x over ld entries, in blocks of four (the form GCC's SLP pass
 * vectorises). */
RO_AD_KERNEL void vset(double *restrict o, double c, const double *restrict x, const int ld)
{
#pragma GCC unroll 10
  for (int j = 0; j < ld; j += 4) {
    o[j] = c * x[j], o[j + 1] = c * x[j + 1];
    o[j + 2] = c * x[j + 2], o[j + 3] = c * x[j + 3];
  }
}

RO_AD_KERNEL void vaxpy(double *restrict o, double c, const double *restrict x, const int ld)
{
#pragma GCC unroll 10
  for (int j = 0; j < ld; j += 4) {
    o[j] += c * x[j], o[j + 1] += c * x[j + 1];
    o[j + 2] += c * x[j + 2], o[j + 3] += c * x[j + 3];
  }
}

/* ---- forward sweep ----------------------------------------------------------------- */

/* Gradients of nodes done..len-1: g_k = sum_p d_p g_par(p) (inputs have theirs). */
RO_AD_KERNEL void forward_ld(ro_ad_tape *T, const int ld)
{
  for (int k = T->done; k < T->len; k++) {
    const int np = T->np[k], *par = T->par + k * RO_AD_MAXP;
    const double *d = T->dp + k * RO_AD_MAXP;
    if (!np) continue;
    double *o = T->g + (size_t)k * (size_t)ld;
    vset(o, d[0], T->g + (size_t)par[0] * (size_t)ld, ld);
    for (int p = 1; p < np; p++) vaxpy(o, d[p], T->g + (size_t)par[p] * (size_t)ld, ld);
  }
}

static void forward_sweep(ro_ad_tape *T);

void ro_ad_forward(ro_ad_tape *T)
{
  forward_sweep(T);
  T->done = T->len;
}

void ro_ad_grad(ro_ad_tape *T, ro_ad a, double *out)
{
  double s;
  const double *g = ro_ad_gptr(T, a, &s);
  int n = T->mode == RO_AD_TAN ? T->ld : T->n;
  for (int j = 0; j < n; j++) out[j] = g ? s * g[j] : 0.0;
}

/* ---- recording --------------------------------------------------------------------- */

ro_ad ro_ad_alias_of(ro_ad_tape *T, double v, double c, ro_ad a)
{
  double s;
  int b = ro_ad_base(T, a, &s);
  if (T->nal >= T->cap) {
    T->overflow = 1;
    return ro_ad_c(v);
  }
  T->al[T->nal].b = b, T->al[T->nal].s = c * s;
  return ro_ad_mk(v, -2 - T->nal++);
}

ro_ad ro_ad_in_slow(ro_ad_tape *T, double v, int k)
{
  int i = take(T);
  if (i < 0) return ro_ad_c(v);
  double *o = T->g + (size_t)i * (size_t)T->ld;
  memset(o, 0, sizeof(double) * (size_t)T->ld);
  if (T->mode != RO_AD_TAN) o[k] = 1.0;
  else if (k < T->nexp) o[0] = T->tin[k];
  else o[1 + k - T->nexp] = 1.0;
  T->np[i] = T->nh[i] = 0;
  T->adj[i] = 0.0, T->gon[i] = 0;
  T->in[k] = i;
  return ro_ad_mk(v, i);
}

/* Slot k = T->len for a node being recorded; -1 (and the overflow flag) when full. */
static int slot(ro_ad_tape *T)
{
  if (T->len < T->cap) return T->len;
  T->overflow = 1;
  return -1;
}

/* Close the node recorded in slot k with m parents and h second-partial terms: no
 * parent is a constant, one parent without terms is an alias of it. */
static ro_ad finish(ro_ad_tape *T, int k, double v, int m, int h)
{
  if (m == 0) return ro_ad_c(v);
  if (m == 1 && h == 0)
    return ro_ad_like(T, v, T->dp[k * RO_AD_MAXP], ro_ad_mk(0.0, T->par[k * RO_AD_MAXP]));
  T->len++;
  T->np[k] = (unsigned char)m;
  if (T->mode == RO_AD_HESS) T->nh[k] = (unsigned char)h, T->adj[k] = 0.0, T->gon[k] = 0;
  return ro_ad_mk(v, k);
}

ro_ad ro_ad_node_slow(ro_ad_tape *T, double v, ro_ad a, double da, ro_ad b, double db,
                      double haa, double hab, double hbb)
{
  int k = slot(T);
  if (k < 0) return ro_ad_c(v);
  double as, bs;
  int ai = ro_ad_base(T, a, &as), bi = ro_ad_base(T, b, &bs);
  if (ai < 0) da = 0.0, haa = hab = 0.0;
  if (bi < 0) db = 0.0, hbb = hab = 0.0;
  /* a parent with no first or second partial does not depend on the node */
  int ua = da != 0.0 || haa != 0.0 || hab != 0.0, ub = db != 0.0 || hbb != 0.0 || hab != 0.0;
  int *P = T->par + k * RO_AD_MAXP, m = 0, h = 0;
  double *D = T->dp + k * RO_AD_MAXP, *H = T->hv + k * RO_AD_MAXH;
  unsigned char *S = T->hs + k * RO_AD_MAXH * 2, sb = (unsigned char)ua;
  if (ua) P[m] = ai, D[m++] = da * as;
  if (ub) P[m] = bi, D[m++] = db * bs;
  if (T->mode != RO_AD_HESS) return finish(T, k, v, m, haa != 0.0 || hab != 0.0 || hbb != 0.0);
  if (haa != 0.0) S[2 * h] = S[2 * h + 1] = 0, H[h++] = haa * as * as;
  if (hab != 0.0) S[2 * h] = 0, S[2 * h + 1] = 1, H[h++] = hab * as * bs;
  if (hbb != 0.0) S[2 * h] = S[2 * h + 1] = sb, H[h++] = hbb * bs * bs;
  return finish(T, k, v, m, h);
}

ro_ad ro_ad_mul_slow(ro_ad_tape *T, double v, ro_ad a, ro_ad b)
{
  if (a.i == -1) return ro_ad_like(T, v, a.v, b);
  if (b.i == -1) return ro_ad_like(T, v, b.v, a);
  int k = slot(T);
  if (k < 0) return ro_ad_c(v);
  int *P = T->par + k * RO_AD_MAXP;
  double *D = T->dp + k * RO_AD_MAXP, as, bs;
  P[0] = ro_ad_base(T, a, &as), P[1] = ro_ad_base(T, b, &bs);
  D[0] = b.v * as, D[1] = a.v * bs;
  if (T->mode == RO_AD_HESS) {
    T->hs[k * RO_AD_MAXH * 2] = 0, T->hs[k * RO_AD_MAXH * 2 + 1] = 1;
    T->hv[k * RO_AD_MAXH] = as * bs;
  }
  return finish(T, k, v, 2, 1);
}

ro_ad ro_ad_f1_slow(ro_ad_tape *T, double v, ro_ad a, double d1, double d2)
{
  if (d2 == 0.0) return ro_ad_like(T, v, d1, a);
  int k = slot(T);
  if (k < 0) return ro_ad_c(v);
  double as;
  T->par[k * RO_AD_MAXP] = ro_ad_base(T, a, &as);
  T->dp[k * RO_AD_MAXP] = d1 * as;
  if (T->mode == RO_AD_HESS) {
    T->hs[k * RO_AD_MAXH * 2] = T->hs[k * RO_AD_MAXH * 2 + 1] = 0;
    T->hv[k * RO_AD_MAXH] = d2 * as * as;
  }
  return finish(T, k, v, 1, 1);
}

ro_ad ro_ad_lin2_slow(ro_ad_tape *T, double v, ro_ad a, double ca, ro_ad b, double cb)
{
  int k = slot(T);
  if (k < 0) return ro_ad_c(v);
  int *P = T->par + k * RO_AD_MAXP;
  double *D = T->dp + k * RO_AD_MAXP, as, bs;
  P[0] = ro_ad_base(T, a, &as), P[1] = ro_ad_base(T, b, &bs);
  D[0] = ca * as, D[1] = cb * bs;
  return finish(T, k, v, 2, 0);
}

ro_ad ro_ad_sop_slow(ro_ad_tape *T, double v, int np, const double *c, const ro_ad *a,
                     const ro_ad *b, int nl, const double *l, const ro_ad *u)
{
  int k = slot(T);
  if (k < 0) return ro_ad_c(v);
  int *P = T->par + k * RO_AD_MAXP, m = 0, h = 0, hess = T->mode == RO_AD_HESS;
  double *D = T->dp + k * RO_AD_MAXP, *H = T->hv + k * RO_AD_MAXH;
  unsigned char *S = T->hs + k * RO_AD_MAXH * 2;
  for (int q = 0; q < np; q++) {
    /* c a b: partials c b, c a; the cross term c */
    double sa, sb;
    int ia = ro_ad_base(T, a[q], &sa), ib = ro_ad_base(T, b[q], &sb);
    double da = c[q] * b[q].v * sa, db = c[q] * a[q].v * sb;
    if (c[q] == 0.0) continue;
    if (ia >= 0 && ib >= 0) {
      P[m] = ia, D[m] = da, P[m + 1] = ib, D[m + 1] = db;
      if (hess) {
        S[2 * h] = (unsigned char)m, S[2 * h + 1] = (unsigned char)(m + 1);
        H[h] = c[q] * sa * sb;
      }
      h++, m += 2;
    } else if (ia >= 0 && da != 0.0) {
      P[m] = ia, D[m++] = da;
    } else if (ib >= 0 && db != 0.0) {
      P[m] = ib, D[m++] = db;
    }
  }
  for (int q = 0; q < nl; q++) {
    double su;
    int iu = ro_ad_base(T, u[q], &su);
    if (iu >= 0 && l[q] != 0.0) P[m] = iu, D[m++] = l[q] * su;
  }
  return finish(T, k, v, m, h);
}

/* ---- the Hessian ---------------------------------------------------------------------- */

/* Second-order adjoint of node p += c x (the first write sets it). */
RO_AD_KERNEL void gd_axpy(ro_ad_tape *T, const int ld, int p, double c, const double *x)
{
  double *o = T->gd + (size_t)p * (size_t)ld;
  if (!T->gon[p]) {
    T->gon[p] = 1;
    vset(o, c, x, ld);
    return;
  }
  vaxpy(o, c, x, ld);
}

/* The reverse sweep (ad.h): adjoints and second-order adjoints to the parents. */
RO_AD_KERNEL void reverse_ld(ro_ad_tape *T, const int ld)
{
  for (int k = T->len - 1; k >= 0; k--) {
    const int *par = T->par + k * RO_AD_MAXP;
    const double *dp = T->dp + k * RO_AD_MAXP, w = T->adj[k];
    if (T->gon[k]) {
      const double *a = T->gd + (size_t)k * (size_t)ld;
      for (int q = 0; q < T->np[k]; q++) gd_axpy(T, ld, par[q], dp[q], a);
    }
    if (w == 0.0) continue;
    for (int q = 0; q < T->np[k]; q++) T->adj[par[q]] += w * dp[q];
    for (int t = 0; t < T->nh[k]; t++) {
      const unsigned char *s = T->hs + (k * RO_AD_MAXH + t) * 2;
      int a = par[s[0]], b = par[s[1]];
      double h = w * T->hv[k * RO_AD_MAXH + t];
      gd_axpy(T, ld, a, h, T->g + (size_t)b * (size_t)ld);
      if (s[0] != s[1]) gd_axpy(T, ld, b, h, T->g + (size_t)a * (size_t)ld);
    }
  }
}

/* ---- dispatch on the stride ---------------------------------------------------------- */

/* switch (T->ld) with a case for every stride, each running KERNEL(T, ld) with ld a
 * constant. */
#if RO_AD_SANITIZED
#define RO_AD_STRIDES(KERNEL) KERNEL(T, T->ld);
#else
#define RO_AD_STRIDES(KERNEL)                                                              \
  switch (T->ld) {                                                                        \
  case 4: KERNEL(T, 4); break;                                                            \
  case 8: KERNEL(T, 8); break;                                                            \
  case 12: KERNEL(T, 12); break;                                                          \
  case 16: KERNEL(T, 16); break;                                                          \
  case 20: KERNEL(T, 20); break;                                                          \
  case 24: KERNEL(T, 24); break;                                                          \
  case 28: KERNEL(T, 28); break;                                                          \
  case 32: KERNEL(T, 32); break;                                                          \
  case 36: KERNEL(T, 36); break;                                                          \
  default: KERNEL(T, T->ld); break;                                                       \
  }
#endif

RO_AD_CLONES static void forward_sweep(ro_ad_tape *T) { RO_AD_STRIDES(forward_ld) }
RO_AD_CLONES static void reverse_sweep(ro_ad_tape *T) { RO_AD_STRIDES(reverse_ld) }

void ro_ad_hessian(ro_ad_tape *T, double *H)
{
  ro_ad_forward(T);
  reverse_sweep(T);
  /* row i of the Hessian: the second-order adjoint of input i */
  for (int i = 0; i < T->n; i++) {
    int k = T->in[i];
    if (k < 0 || !T->gon[k]) continue;
    const double *a = T->gd + (size_t)k * (size_t)T->ld;
    double *row = H + i * (i + 1) / 2;
    for (int j = 0; j <= i; j++) row[j] += a[j];
  }
}
