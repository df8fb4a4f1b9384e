/* Exact first and second derivatives of the element-based vehicle models
 * (docs/vehicle-model.md section 9).
 *
 * Every quantity of an evaluation is a ro_ad: its value and, when derivatives are on,
 * the index of its node on a tape.  Each elementary operation below codes its own first
 * and second partial derivatives by hand; the tape stores, per node, its gradient with
 * respect to the n local inputs P of the pass (forward mode: the Jacobian rows) and, for
 * the Hessian, its parents, first partials and second partials.  The Hessian of a
 * weighted sum L = sum w_k y_k of results is the tangent of the reverse sweep in vector
 * mode (second-order adjoints; Griewank & Walther, Evaluating Derivatives, 2nd ed.,
 * ch. 5): one reverse sweep carries per node j its adjoint a_j = dL/dv_j and the
 * n-vector a'_j = d a_j / dP,
 *
 *     a_p  += a_j d_jp,     a'_p += d_jp a'_j + a_j sum_{b parents} phi_j,pb g_b,
 *
 * g the forward gradients, and row k of d2L/dP2 is a' of input k.  It costs one
 * length-n axpy per edge and per second-partial term (docs/vehicle-model.md 14), where
 * rank-one updates per nonlinear node would cost the square of its support.  A node may
 * have up to RO_AD_MAXP parents: the sums of products of the kinematics (rotations,
 * cross products, product-rule rates) are one node each.  Four modes: values only
 * (CVODES right-hand sides), values and gradients (Jacobians), the same with the tape
 * kept for the Hessian, and tangents: the same forward sweep over a stride of 4 instead
 * of the n inputs, the inputs seeded with one given direction (their derivatives along
 * the trajectory) and the implicit unknowns with unit directions 1, 2, 3
 * (docs/vehicle-model.md 9).  Nothing allocates after ro_ad_tape_alloc. */
#ifndef RAILOPT_AD_H
#define RAILOPT_AD_H

#include <math.h>
#include <string.h>

/* Largest number of local inputs of one pass (a multiple of 4). */
#define RO_AD_MAXN 40
/* Largest number of parents of a node, and of second-partial terms. */
#define RO_AD_MAXP 12
#define RO_AD_MAXH 4

/* Modes of a pass. */
enum { RO_AD_VAL = 0, RO_AD_GRAD = 1, RO_AD_HESS = 2, RO_AD_TAN = 3 };
/* Stride of a tangent pass: the direction and up to RO_AD_TAN_IMP implicit unknowns. */
#define RO_AD_TAN_LD 4
#define RO_AD_TAN_IMP 3

/* A value and its node: i >= 0 a node of the tape, i = -1 a constant (or any value in
 * RO_AD_VAL mode), i <= -2 an alias: s times node b of the alias table (al, at -2 - i).
 * Aliases make c a and a + c free of nodes: any result linear in a single node is that
 * node with a scale (docs/vehicle-model.md 14). */
typedef struct ro_ad {
  double v;
  int i;
} ro_ad;

/* An alias: derivatives s times those of node b. */
typedef struct ro_ad_alias {
  int b;
  double s;
} ro_ad_alias;

/* A tape: per node its parents and partials, recorded as the pass runs; the gradients
 * are computed when first asked for, in one forward sweep over the recorded nodes
 * (ro_ad_forward).  Gradients are dense over the padded stride ld: the kernels are
 * compiled for each stride, unrolled and vectorised (ad.c). */
typedef struct ro_ad_tape {
  int mode;           /* RO_AD_VAL, RO_AD_GRAD or RO_AD_HESS */
  int n;              /* local inputs of the pass (<= RO_AD_MAXN) */
  int ld;             /* gradient stride: n rounded up to a multiple of 4 (zero padding) */
  int len, cap;       /* nodes used, allocated */
  int done;           /* nodes whose gradients are computed */
  int overflow;       /* 1 once a pass needed more than cap nodes */
  double *g;          /* [cap * RO_AD_MAXN] gradients, node k at g + k * ld */
  unsigned char *np;  /* [cap] number of parents (0: an input) */
  unsigned char *nh;  /* [cap] number of second-partial terms */
  int *par;           /* [cap * RO_AD_MAXP] parents */
  double *dp;         /* [cap * RO_AD_MAXP] first partials */
  unsigned char *hs;  /* [cap * RO_AD_MAXH * 2] parent slots (i, j) of each term */
  double *hv;         /* [cap * RO_AD_MAXH] second partial d2v/dpi dpj of each term
                         (i < j: the term stands for both (i, j) and (j, i)) */
  double *adj;        /* [cap] adjoints of the reverse sweep */
  double *gd;         /* [cap * RO_AD_MAXN] second-order adjoints d adj / dP (stride ld) */
  unsigned char *gon; /* [cap] 1 once a node's second-order adjoint holds a value */
  int in[RO_AD_MAXN]; /* node of each input of the pass (-1: none yet) */
  ro_ad_alias *al;    /* [cap] aliases */
  int nal;            /* aliases used */
  int nexp;           /* RO_AD_TAN: inputs 0..nexp-1 are seeded from tin, the others
                         (implicit unknowns) with unit directions 1, 2, 3 */
  const double *tin;  /* RO_AD_TAN: [nexp] the direction's component of each input */
} ro_ad_tape;

/* Allocate a tape of cap nodes; NULL without memory. */
ro_ad_tape *ro_ad_tape_alloc(int cap);
/* Free (NULL allowed). */
void ro_ad_tape_free(ro_ad_tape *T);
/* Start a pass of n local inputs in mode (RO_AD_VAL, RO_AD_GRAD or RO_AD_HESS). */
void ro_ad_begin(ro_ad_tape *T, int mode, int n);
/* Start a tangent pass (RO_AD_TAN) of n local inputs: the gradients have stride
 * RO_AD_TAN_LD; entry 0 is the derivative along the direction whose component on input
 * k < nexp is tin[k] (borrowed for the pass), entry 1 + j the derivative with respect to
 * input nexp + j (n - nexp <= RO_AD_TAN_IMP). */
void ro_ad_begin_tan(ro_ad_tape *T, int n, int nexp, const double *tin);
/* The gradients of the nodes recorded since the last call. */
void ro_ad_forward(ro_ad_tape *T);
/* Reverse sweep from the adjoints set on the nodes (ro_ad_seed) and accumulation of the
 * Hessian into H, the packed lower triangle of the n x n matrix (H[i(i+1)/2 + j], j <= i). */
void ro_ad_hessian(ro_ad_tape *T, double *H);
/* 1 if a is a constant (no derivatives). */
static inline int ro_ad_const(ro_ad a) { return a.i == -1; }
/* a's node and the scale of its derivatives to that node's (-1 for a constant). */
static inline int ro_ad_base(const ro_ad_tape *T, ro_ad a, double *s)
{
  *s = 1.0;
  if (a.i >= -1) return a.i;
  const ro_ad_alias *A = &T->al[-2 - a.i];
  *s = A->s;
  return A->b;
}
/* Add w to the adjoint of a (constants ignored); RO_AD_HESS mode only. */
static inline void ro_ad_seed(ro_ad_tape *T, ro_ad a, double w)
{
  double s;
  int k = ro_ad_base(T, a, &s);
  if (k >= 0) T->adj[k] += w * s;
}
/* a's gradient (stride ld) and the scale *s to apply to it; NULL for a constant. */
static inline const double *ro_ad_gptr(ro_ad_tape *T, ro_ad a, double *s)
{
  int k = ro_ad_base(T, a, s);
  if (k < 0) return NULL;
  if (T->done < T->len) ro_ad_forward(T);
  return T->g + (size_t)k * (size_t)T->ld;
}
/* Entry j of a's gradient (0 for a constant). */
static inline double ro_ad_dj(ro_ad_tape *T, ro_ad a, int j)
{
  double s;
  const double *g = ro_ad_gptr(T, a, &s);
  return g ? s * g[j] : 0.0;
}
/* a's gradient into out[n] (zeros for a constant; out[RO_AD_TAN_LD] in a tangent pass). */
void ro_ad_grad(ro_ad_tape *T, ro_ad a, double *out);

/* ---- node construction ------------------------------------------------------------ */

static inline ro_ad ro_ad_mk(double v, int i)
{
  ro_ad r = {v, i};
  return r;
}

/* A constant. */
static inline ro_ad ro_ad_c(double v) { return ro_ad_mk(v, -1); }

/* The value v with derivatives c times a's (an alias; a constant when c = 0). */
ro_ad ro_ad_alias_of(ro_ad_tape *T, double v, double c, ro_ad a);
static inline ro_ad ro_ad_like(ro_ad_tape *T, double v, double c, ro_ad a)
{
  if (a.i == -1 || c == 0.0) return ro_ad_c(v);
  if (c == 1.0) return ro_ad_mk(v, a.i);
  return ro_ad_alias_of(T, v, c, a);
}

/* A node v = phi(a, b) with partials da, db and second partials haa, hab, hbb; in
 * value mode, or when both parents are constants, just the value. */
ro_ad ro_ad_node_slow(ro_ad_tape *T, double v, ro_ad a, double da, ro_ad b, double db,
                      double haa, double hab, double hbb);
static inline ro_ad ro_ad_node(ro_ad_tape *T, double v, ro_ad a, double da, ro_ad b,
                               double db, double haa, double hab, double hbb)
{
  if (T->mode == RO_AD_VAL || (a.i == -1 && b.i == -1)) return ro_ad_c(v);
  return ro_ad_node_slow(T, v, a, da, b, db, haa, hab, hbb);
}

/* v = ca a + cb b: a node of two parents, or a scaled one. */
ro_ad ro_ad_lin2_slow(ro_ad_tape *T, double v, ro_ad a, double ca, ro_ad b, double cb);
static inline ro_ad ro_ad_lin2(ro_ad_tape *T, double v, ro_ad a, double ca, ro_ad b, double cb)
{
  if (T->mode == RO_AD_VAL || (a.i == -1 && b.i == -1)) return ro_ad_c(v);
  if (b.i == -1 || cb == 0.0) return ro_ad_like(T, v, ca, a);
  if (a.i == -1 || ca == 0.0) return ro_ad_like(T, v, cb, b);
  return ro_ad_lin2_slow(T, v, a, ca, b, cb);
}

/* Input k of the pass with value v (unit gradient e_k). */
ro_ad ro_ad_in_slow(ro_ad_tape *T, double v, int k);
static inline ro_ad ro_ad_in(ro_ad_tape *T, double v, int k)
{
  if (T->mode == RO_AD_VAL) return ro_ad_c(v);
  return ro_ad_in_slow(T, v, k);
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
  if (T->mode == RO_AD_VAL) return ro_ad_c(v);
  return ro_ad_sop_slow(T, v, np, c, a, b, nl, l, u);
}

/* ---- arithmetic -------------------------------------------------------------------- */

static inline ro_ad ro_ad_add(ro_ad_tape *T, ro_ad a, ro_ad b)
{
  return ro_ad_lin2(T, a.v + b.v, a, 1.0, b, 1.0);
}
static inline ro_ad ro_ad_sub(ro_ad_tape *T, ro_ad a, ro_ad b)
{
  return ro_ad_lin2(T, a.v - b.v, a, 1.0, b, -1.0);
}
/* c a */
static inline ro_ad ro_ad_scale(ro_ad_tape *T, double c, ro_ad a)
{
  return ro_ad_like(T, c * a.v, c, a);
}
/* a + c */
static inline ro_ad ro_ad_addc(ro_ad_tape *T, ro_ad a, double c)
{
  return ro_ad_like(T, a.v + c, 1.0, a);
}
/* ca a + cb b */
static inline ro_ad ro_ad_lin(ro_ad_tape *T, double ca, ro_ad a, double cb, ro_ad b)
{
  return ro_ad_lin2(T, ca * a.v + cb * b.v, a, ca, b, cb);
}
static inline ro_ad ro_ad_neg(ro_ad_tape *T, ro_ad a) { return ro_ad_scale(T, -1.0, a); }
/* a b, and f(a) with f' = d1, f'' = d2: the common nodes' shorter recording paths. */
ro_ad ro_ad_mul_slow(ro_ad_tape *T, double v, ro_ad a, ro_ad b);
ro_ad ro_ad_f1_slow(ro_ad_tape *T, double v, ro_ad a, double d1, double d2);
static inline ro_ad ro_ad_mul(ro_ad_tape *T, ro_ad a, ro_ad b)
{
  double v = a.v * b.v;
  if (T->mode == RO_AD_VAL || (a.i == -1 && b.i == -1)) return ro_ad_c(v);
  return ro_ad_mul_slow(T, v, a, b);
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
  if (T->mode == RO_AD_VAL || a.i == -1) return ro_ad_c(f);
  return ro_ad_f1_slow(T, f, a, d1, d2);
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
/* cos a and sin a from one evaluation of each (sin and cos of the same argument). */
static inline void ro_ad_cossin(ro_ad_tape *T, ro_ad a, ro_ad *c, ro_ad *s)
{
  double sv = sin(a.v), cv = cos(a.v);
  *c = ro_ad_f1(T, a, cv, -sv, -cv);
  *s = ro_ad_f1(T, a, sv, cv, -sv);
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
