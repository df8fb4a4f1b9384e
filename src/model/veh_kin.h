/* Kinematics with rates for the vehicle models (docs/vehicle-model.md sections 2-4).
 *
 * A kv is a quantity and its time rate, both on the derivative tape; the product rule,
 * the rotations and the small rotation vectors below differentiate in time exactly, so
 * that a damper's deflection rate is the time derivative of its deflection as coded,
 * not a separate formula. */
#ifndef RAILOPT_VEH_KIN_H
#define RAILOPT_VEH_KIN_H

#include "ad.h"

/* A quantity x and its rate dx/dt. */
typedef struct kv {
  ro_ad x, d;
} kv;

/* A vector (x, y, z) with rates. */
typedef struct kv3 {
  kv c[3];
} kv3;

/* A roll angle with its cosine and sine (all with rates). */
typedef struct kvrot {
  kv a, c, s;
} kvrot;

static inline kv kv_const(double x)
{
  kv r = {ro_ad_c(x), ro_ad_c(0.0)};
  return r;
}
static inline kv kv_make(ro_ad x, ro_ad d)
{
  kv r = {x, d};
  return r;
}
static inline kv kv_add(ro_ad_tape *T, kv a, kv b)
{
  return kv_make(ro_ad_add(T, a.x, b.x), ro_ad_add(T, a.d, b.d));
}
static inline kv kv_sub(ro_ad_tape *T, kv a, kv b)
{
  return kv_make(ro_ad_sub(T, a.x, b.x), ro_ad_sub(T, a.d, b.d));
}
static inline kv kv_scale(ro_ad_tape *T, double c, kv a)
{
  return kv_make(ro_ad_scale(T, c, a.x), ro_ad_scale(T, c, a.d));
}
static inline kv kv_lin(ro_ad_tape *T, double ca, kv a, double cb, kv b)
{
  return kv_make(ro_ad_lin(T, ca, a.x, cb, b.x), ro_ad_lin(T, ca, a.d, cb, b.d));
}
static inline kv kv_neg(ro_ad_tape *T, kv a) { return kv_scale(T, -1.0, a); }
/* (a b)' = a' b + a b' */
static inline kv kv_mul(ro_ad_tape *T, kv a, kv b)
{
  return kv_make(ro_ad_mul(T, a.x, b.x), ro_ad_dot2(T, a.d, b.x, a.x, b.d));
}
/* ca a b + cb c d with its rate (one node each). */
static inline kv kv_sop2(ro_ad_tape *T, double ca, kv a, kv b, double cb, kv c, kv d)
{
  const double k2[2] = {ca, cb}, k4[4] = {ca, ca, cb, cb};
  const ro_ad x1[2] = {a.x, c.x}, y1[2] = {b.x, d.x};
  const ro_ad x2[4] = {a.d, a.x, c.d, c.x}, y2[4] = {b.x, b.d, d.x, d.d};
  return kv_make(ro_ad_sop(T, 2, k2, x1, y1, 0, NULL, NULL),
                 ro_ad_sop(T, 4, k4, x2, y2, 0, NULL, NULL));
}
/* (a / b)' = (a' - (a/b) b') / b */
static inline kv kv_div(ro_ad_tape *T, kv a, kv b)
{
  ro_ad q = ro_ad_div(T, a.x, b.x);
  ro_ad d = ro_ad_div(T, ro_ad_sub(T, a.d, ro_ad_mul(T, q, b.d)), b.x);
  return kv_make(q, d);
}
/* A roll angle: cos and sin with rates -sin a', cos a'. */
static inline kvrot kv_angle(ro_ad_tape *T, kv a)
{
  kvrot r;
  r.a = a;
  ro_ad_cossin(T, a.x, &r.c.x, &r.s.x);
  r.c.d = ro_ad_neg(T, ro_ad_mul(T, r.s.x, a.d));
  r.s.d = ro_ad_mul(T, r.c.x, a.d);
  return r;
}

/* R_x(phi) v = (v_x, c v_y - s v_z, s v_y + c v_z) (MODEL.md 1). */
static inline kv3 kv_rotx(ro_ad_tape *T, const kvrot *r, kv3 v)
{
  kv3 o;
  o.c[0] = v.c[0];
  o.c[1] = kv_sop2(T, 1.0, r->c, v.c[1], -1.0, r->s, v.c[2]);
  o.c[2] = kv_sop2(T, 1.0, r->s, v.c[1], 1.0, r->c, v.c[2]);
  return o;
}
/* R_x(phi)^T v = (v_x, c v_y + s v_z, -s v_y + c v_z). */
static inline kv3 kv_rotx_t(ro_ad_tape *T, const kvrot *r, kv3 v)
{
  kv3 o;
  o.c[0] = v.c[0];
  o.c[1] = kv_sop2(T, 1.0, r->c, v.c[1], 1.0, r->s, v.c[2]);
  o.c[2] = kv_sop2(T, 1.0, r->c, v.c[2], -1.0, r->s, v.c[1]);
  return o;
}
/* a x b */
static inline kv3 kv_cross(ro_ad_tape *T, kv3 a, kv3 b)
{
  kv3 o;
  o.c[0] = kv_sop2(T, 1.0, a.c[1], b.c[2], -1.0, a.c[2], b.c[1]);
  o.c[1] = kv_sop2(T, 1.0, a.c[2], b.c[0], -1.0, a.c[0], b.c[2]);
  o.c[2] = kv_sop2(T, 1.0, a.c[0], b.c[1], -1.0, a.c[1], b.c[0]);
  return o;
}
static inline kv3 kv3_add(ro_ad_tape *T, kv3 a, kv3 b)
{
  for (int i = 0; i < 3; i++) a.c[i] = kv_add(T, a.c[i], b.c[i]);
  return a;
}
static inline kv3 kv3_sub(ro_ad_tape *T, kv3 a, kv3 b)
{
  for (int i = 0; i < 3; i++) a.c[i] = kv_sub(T, a.c[i], b.c[i]);
  return a;
}
static inline kv3 kv3_scale(ro_ad_tape *T, double c, kv3 a)
{
  for (int i = 0; i < 3; i++) a.c[i] = kv_scale(T, c, a.c[i]);
  return a;
}
static inline kv3 kv3_const(const double *p)
{
  kv3 o;
  for (int i = 0; i < 3; i++) o.c[i] = kv_const(p[i]);
  return o;
}

/* An orientation relative to a reference heading frame H: (I + eps^) R_x(phi), eps a
 * small rotation vector (first order), phi the exact roll (docs/vehicle-model.md 3). */
typedef struct kvori {
  kv3 eps;
  kvrot r;
} kvori;

/* Component i of w + sg (a x w) (+ c_i when c is given), sg = +-1, and its rate: one
 * node each.  The sums are formed in the order of kv_cross then kv3_add (or kv3_sub for
 * sg = -1), so the values are those of the separate operations to the last bit: the
 * products first (negated exactly for sg = -1), then w_i, then c_i. */
static inline kv kv_cross_add(ro_ad_tape *T, kv3 a, kv3 w, int i, double sg, const kv3 *c)
{
  int j = (i + 1) % 3, k = (i + 2) % 3, nl = c ? 2 : 1;
  const double k2[2] = {sg, -sg}, k4[4] = {sg, sg, -sg, -sg}, l[2] = {1.0, 1.0};
  const ro_ad x1[2] = {a.c[j].x, a.c[k].x}, y1[2] = {w.c[k].x, w.c[j].x};
  const ro_ad x2[4] = {a.c[j].d, a.c[j].x, a.c[k].d, a.c[k].x};
  const ro_ad y2[4] = {w.c[k].x, w.c[k].d, w.c[j].x, w.c[j].d};
  const ro_ad ux[2] = {w.c[i].x, c ? c->c[i].x : ro_ad_c(0.0)};
  const ro_ad ud[2] = {w.c[i].d, c ? c->c[i].d : ro_ad_c(0.0)};
  return kv_make(ro_ad_sop(T, 2, k2, x1, y1, nl, l, ux),
                 ro_ad_sop(T, 4, k4, x2, y2, nl, l, ud));
}

/* Vector from the oriented frame to H: R_x(phi) v + eps x (R_x(phi) v), plus c when
 * given (a point: its position in H and velocity). */
static inline kv3 kv_ori_apply_at(ro_ad_tape *T, const kvori *o, kv3 v, const kv3 *c)
{
  kv3 w = kv_rotx(T, &o->r, v), out;
  for (int i = 0; i < 3; i++) out.c[i] = kv_cross_add(T, o->eps, w, i, 1.0, c);
  return out;
}
static inline kv3 kv_ori_apply(ro_ad_tape *T, const kvori *o, kv3 v)
{
  return kv_ori_apply_at(T, o, v, NULL);
}
/* Vector from H to the oriented frame: R_x(phi)^T (v - eps x v). */
static inline kv3 kv_ori_inv(ro_ad_tape *T, const kvori *o, kv3 v)
{
  kv3 u;
  for (int i = 0; i < 3; i++) u.c[i] = kv_cross_add(T, o->eps, v, i, -1.0, NULL);
  return kv_rotx_t(T, &o->r, u);
}

#endif
