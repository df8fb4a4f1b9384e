/* Exact first and second derivatives of the element-based vehicle models
 * (docs/vehicle-model.md section 9).
 *
 * Every quantity of an evaluation is a ro_ad: its value and, when derivatives are on,
 * the index of its node on a tape.  Each elementary operation below codes its own first
 * and second partial derivatives by hand; the tape stores, per node, its gradient with
 * respect to the n local inputs of the pass (forward mode: the Jacobian rows) and, for
 * the Hessian, its parents, first partials and second partials.  The Hessian of a
 * weighted sum L = sum w_k y_k of results is then (Griewank & Walther, Evaluating
 * Derivatives, 2nd ed., sec. 5.4)
 *
 *     d2L/dP2 = sum over nodes j of  adj_j * sum_{a,b parents} phi_j,ab g_a g_b^T,
 *
 * adj_j = dL/dv_j from one reverse sweep, g the forward gradients: only nonlinear nodes
 * contribute, each by rank-one or rank-two updates over the supports of its parents'
 * gradients.  A node may have up to RO_AD_MAXP parents: the sums of products of the
 * kinematics (rotations, cross products, product-rule rates) are one node each.  Three
 * modes: values only (CVODES right-hand sides), values and gradients (Jacobians), and
 * the same with the tape kept for the Hessian.  Nothing allocates after
 * ro_ad_tape_alloc. */
#ifndef RAILOPT_AD_H
#define RAILOPT_AD_H

#include <math.h>
#include <string.h>

/* Largest number of local inputs of one pass (a multiple of 4). */
#define RO_AD_MAXN 40
/* Largest number of parents of a node, and of second-partial terms. */
#define RO_AD_MAXP 8
#define RO_AD_MAXH 4

/* Modes of a pass. */
enum { RO_AD_VAL = 0, RO_AD_GRAD = 1, RO_AD_HESS = 2 };

/* A value and its node (-1: a constant, or any value in RO_AD_VAL mode). */
typedef struct ro_ad {
  double v;
  int i;
} ro_ad;

/* A tape: per node its gradient, parents and partials. */
typedef struct ro_ad_tape {
  int mode;           /* RO_AD_VAL, RO_AD_GRAD or RO_AD_HESS */
  int n;              /* local inputs of the pass (<= RO_AD_MAXN) */
  int ld;             /* gradient stride: n rounded up to a multiple of 4 (zero padding) */
  int len, cap;       /* nodes used, allocated */
  int overflow;       /* 1 once a pass needed more than cap nodes */
  double *g;          /* [cap * RO_AD_MAXN] gradients, node k at g + k * ld */
  unsigned char *np;  /* [cap] number of parents */
  unsigned char *nh;  /* [cap] number of second-partial terms */
  int *par;           /* [cap * RO_AD_MAXP] parents */
  double *dp;         /* [cap * RO_AD_MAXP] first partials */
  unsigned char *hs;  /* [cap * RO_AD_MAXH * 2] parent slots (i, j) of each term */
  double *hv;         /* [cap * RO_AD_MAXH] second partial d2v/dpi dpj of each term
                         (i < j: the term stands for both (i, j) and (j, i)) */
  double *adj;        /* [cap] adjoints of the reverse sweep */
} ro_ad_tape;

/* Allocate a tape of cap nodes; NULL without memory. */
ro_ad_tape *ro_ad_tape_alloc(int cap);
/* Free (NULL allowed). */
void ro_ad_tape_free(ro_ad_tape *T);
/* Start a pass of n local inputs in mode. */
void ro_ad_begin(ro_ad_tape *T, int mode, int n);
/* Reverse sweep from the adjoints set on the nodes (ro_ad_seed) and accumulation of the
 * Hessian into H, the packed lower triangle of the n x n matrix (H[i(i+1)/2 + j], j <= i). */
void ro_ad_hessian(ro_ad_tape *T, double *H);
/* Add w to the adjoint of a's node (constants ignored); RO_AD_HESS mode only. */
static inline void ro_ad_seed(ro_ad_tape *T, ro_ad a, double w)
{
  if (a.i >= 0) T->adj[a.i] += w;
}
/* Entry j of a's gradient (0 for a constant). */
static inline double ro_ad_dj(const ro_ad_tape *T, ro_ad a, int j)
{
  return a.i >= 0 ? T->g[(size_t)a.i * (size_t)T->ld + (size_t)j] : 0.0;
}
/* a's gradient into out[n] (zeros for a constant). */
void ro_ad_grad(const ro_ad_tape *T, ro_ad a, double *out);

/* A node v of np parents p[] with first partials d[] and nh second-partial terms
 * (hi[t], hj[t], hv[t]); parents that are constants or without partials are dropped. */
ro_ad ro_ad_new(ro_ad_tape *T, double v, int np, const ro_ad *p, const double *d, int nh,
                const unsigned char *hi, const unsigned char *hj, const double *hv);

/* ---- node construction ------------------------------------------------------------ */

/* A node v = phi(a, b) with partials da, db and second partials haa, hab, hbb; in
 * value mode, or when both parents are constants, just the value. */
ro_ad ro_ad_node_slow(ro_ad_tape *T, double v, ro_ad a, double da, ro_ad b, double db,
                      double haa, double hab, double hbb);
static inline ro_ad ro_ad_node(ro_ad_tape *T, double v, ro_ad a, double da, ro_ad b,
                               double db, double haa, double hab, double hbb)
{
  ro_ad r = {v, -1};
  if (T->mode == RO_AD_VAL || (a.i < 0 && b.i < 0)) return r;
  return ro_ad_node_slow(T, v, a, da, b, db, haa, hab, hbb);
}

/* Input k of the pass with value v (unit gradient e_k). */
ro_ad ro_ad_in_slow(ro_ad_tape *T, double v, int k);
static inline ro_ad ro_ad_in(ro_ad_tape *T, double v, int k)
{
  ro_ad r = {v, -1};
  if (T->mode == RO_AD_VAL) return r;
  return ro_ad_in_slow(T, v, k);
}

/* A constant. */
static inline ro_ad ro_ad_c(double v)
{
  ro_ad r = {v, -1};
  return r;
}

/* Sum of products: v = sum_k c[k] a[k] b[k] for k < np, plus sum_m l[m] u[m] for
 * m < nl (np + nl products and terms, at most RO_AD_MAXH products). */
ro_ad ro_ad_sop_slow(ro_ad_tape *T, double v, int np, const double *c, const ro_ad *a,
                     const ro_ad *b, int nl, const double *l, const ro_ad *u);
static inline ro_ad ro_ad_sop(ro_ad_tape *T, int np, const double *c, const ro_ad *a,
                              const ro_ad *b, int nl, const double *l, const ro_ad *u)
{
  double v = 0.0;
  for (int k = 0; k < np; k++) v += c[k] * a[k].v * b[k].v;
  for (int m = 0; m < nl; m++) v += l[m] * u[m].v;
  ro_ad r = {v, -1};
  if (T->mode == RO_AD_VAL) return r;
  return ro_ad_sop_slow(T, v, np, c, a, b, nl, l, u);
}

/* ---- arithmetic -------------------------------------------------------------------- */

static inline ro_ad ro_ad_add(ro_ad_tape *T, ro_ad a, ro_ad b)
{
  return ro_ad_node(T, a.v + b.v, a, 1.0, b, 1.0, 0.0, 0.0, 0.0);
}
static inline ro_ad ro_ad_sub(ro_ad_tape *T, ro_ad a, ro_ad b)
{
  return ro_ad_node(T, a.v - b.v, a, 1.0, b, -1.0, 0.0, 0.0, 0.0);
}
/* c a */
static inline ro_ad ro_ad_scale(ro_ad_tape *T, double c, ro_ad a)
{
  return ro_ad_node(T, c * a.v, a, c, ro_ad_c(0.0), 0.0, 0.0, 0.0, 0.0);
}
/* a + c */
static inline ro_ad ro_ad_addc(ro_ad_tape *T, ro_ad a, double c)
{
  return ro_ad_node(T, a.v + c, a, 1.0, ro_ad_c(0.0), 0.0, 0.0, 0.0, 0.0);
}
/* ca a + cb b */
static inline ro_ad ro_ad_lin(ro_ad_tape *T, double ca, ro_ad a, double cb, ro_ad b)
{
  return ro_ad_node(T, ca * a.v + cb * b.v, a, ca, b, cb, 0.0, 0.0, 0.0);
}
static inline ro_ad ro_ad_neg(ro_ad_tape *T, ro_ad a) { return ro_ad_scale(T, -1.0, a); }
static inline ro_ad ro_ad_mul(ro_ad_tape *T, ro_ad a, ro_ad b)
{
  return ro_ad_node(T, a.v * b.v, a, b.v, b, a.v, 0.0, 1.0, 0.0);
}
static inline ro_ad ro_ad_div(ro_ad_tape *T, ro_ad a, ro_ad b)
{
  double ib = 1.0 / b.v, q = a.v * ib;
  return ro_ad_node(T, q, a, ib, b, -q * ib, 0.0, -ib * ib, 2.0 * q * ib * ib);
}
/* a b + c d and a b - c d (one node each) */
static inline ro_ad ro_ad_dot2(ro_ad_tape *T, ro_ad a, ro_ad b, ro_ad c, ro_ad d)
{
  const double k[2] = {1.0, 1.0};
  const ro_ad x[2] = {a, c}, y[2] = {b, d};
  return ro_ad_sop(T, 2, k, x, y, 0, NULL, NULL);
}
static inline ro_ad ro_ad_det2(ro_ad_tape *T, ro_ad a, ro_ad b, ro_ad c, ro_ad d)
{
  const double k[2] = {1.0, -1.0};
  const ro_ad x[2] = {a, c}, y[2] = {b, d};
  return ro_ad_sop(T, 2, k, x, y, 0, NULL, NULL);
}
/* Generic unary function with value f, first and second derivatives d1, d2. */
static inline ro_ad ro_ad_f1(ro_ad_tape *T, ro_ad a, double f, double d1, double d2)
{
  return ro_ad_node(T, f, a, d1, ro_ad_c(0.0), 0.0, d2, 0.0, 0.0);
}
static inline ro_ad ro_ad_sq(ro_ad_tape *T, ro_ad a)
{
  return ro_ad_f1(T, a, a.v * a.v, 2.0 * a.v, 2.0);
}
static inline ro_ad ro_ad_inv(ro_ad_tape *T, ro_ad a)
{
  double i = 1.0 / a.v;
  return ro_ad_f1(T, a, i, -i * i, 2.0 * i * i * i);
}
static inline ro_ad ro_ad_sin(ro_ad_tape *T, ro_ad a)
{
  double s = sin(a.v);
  return ro_ad_f1(T, a, s, cos(a.v), -s);
}
static inline ro_ad ro_ad_cos(ro_ad_tape *T, ro_ad a)
{
  double c = cos(a.v);
  return ro_ad_f1(T, a, c, -sin(a.v), -c);
}
static inline ro_ad ro_ad_sqrt(ro_ad_tape *T, ro_ad a)
{
  double r = sqrt(a.v);
  return ro_ad_f1(T, a, r, 0.5 / r, -0.25 / (r * a.v));
}
static inline ro_ad ro_ad_atan(ro_ad_tape *T, ro_ad a)
{
  double q = 1.0 / (1.0 + a.v * a.v);
  return ro_ad_f1(T, a, atan(a.v), q, -2.0 * a.v * q * q);
}
static inline ro_ad ro_ad_asin(ro_ad_tape *T, ro_ad a)
{
  double q = 1.0 / (1.0 - a.v * a.v), r = sqrt(q);
  return ro_ad_f1(T, a, asin(a.v), r, a.v * q * r);
}

#endif
