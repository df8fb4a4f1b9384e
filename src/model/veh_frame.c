/* Track frames and body states of the consistent vehicle physics
 * (docs/vehicle-model.md sections 2 and 3).
 *
 * Every body has a track frame T(s_b) on the centre line at its own route position,
 * following the heading Psi and the cant phi_t.  Positions are relative to it (lateral y,
 * normal z down, relative roll phi, yaw psi about the track normal); the velocity states
 * are quasi-velocities: w = velocity of the centre of mass minus that of the frame's
 * origin, in track axes, and the absolute angular velocity in body axes.  They stay
 * continuous where the cant rate jumps, so no state jumps at a breakpoint. */
#include "veh_phys.h"

ro_ad veh_q(veh_ctx *c, int slot, int d, int vel)
{
  int k = c->G->qi[slot][d + 4 * vel];
  return k >= 0 ? c->P[k] : ro_ad_c(0.0);
}

ro_ad veh_s(veh_ctx *c, int slot, int q)
{
  int k = c->G->si[slot][q];
  return k >= 0 ? c->P[k] : ro_ad_c(0.0);
}

void veh_track(veh_ctx *c, int slot, veh_trk *t)
{
  ro_ad_tape *T = c->T;
  double v = c->m->v;
  t->k = veh_s(c, slot, RO_GS_K), t->dk = veh_s(c, slot, RO_GS_DK);
  t->psi = veh_s(c, slot, RO_GS_PSI), t->y = veh_s(c, slot, RO_GS_Y);
  t->phi = veh_s(c, slot, RO_GS_PHI), t->dphi = veh_s(c, slot, RO_GS_DPHI);
  t->ddphi = veh_s(c, slot, RO_GS_DDPHI);
  t->t = kv_angle(T, kv_make(t->phi, ro_ad_scale(T, v, t->dphi)));
  t->Psid = ro_ad_scale(T, v, t->k);
  /* omega_T = (phi_t', Psi' sin phi_t, Psi' cos phi_t) (docs/vehicle-model.md 2.3) */
  t->om[0] = t->t.a.d;
  t->om[1] = ro_ad_mul(T, t->Psid, t->t.s.x);
  t->om[2] = ro_ad_mul(T, t->Psid, t->t.c.x);
}

/* Absolute roll, relative roll, yaw rate and angular velocity from the roll and yaw
 * positions and rates (docs/vehicle-model.md 3.2). */
static void angular(veh_ctx *c, veh_bst *b, kv phi, ro_ad psi, ro_ad Omz, int has_yaw)
{
  ro_ad_tape *T = c->T;
  const veh_trk *t = &b->tr;
  b->r = kv_angle(T, phi);
  b->ra = kv_angle(T, kv_add(T, t->t.a, phi));
  /* Omega_z = Psi' cos phi_a + phi_t' s psi + psi' c */
  ro_ad base = ro_ad_add(T, ro_ad_mul(T, t->Psid, b->ra.c.x),
                         ro_ad_mul(T, ro_ad_mul(T, t->t.a.d, b->r.s.x), psi));
  ro_ad psid = has_yaw ? ro_ad_div(T, ro_ad_sub(T, Omz, base), b->r.c.x) : ro_ad_c(0.0);
  b->psi = kv_make(psi, psid);
  b->Om[2] = has_yaw ? Omz : base;
  /* Omega_y = Psi' sin phi_a - phi_t' c psi + psi' s */
  b->Om[1] = ro_ad_add(T, ro_ad_sub(T, ro_ad_mul(T, t->Psid, b->ra.s.x),
                                    ro_ad_mul(T, ro_ad_mul(T, t->t.a.d, b->r.c.x), psi)),
                       ro_ad_mul(T, psid, b->r.s.x));
}

/* Kinematic rates of y and z from the quasi-velocities, or the quasi-velocities of an
 * absent DOF from its constraint (docs/vehicle-model.md 3.1). */
static void translation(veh_ctx *c, veh_bst *b, ro_ad y, ro_ad zc, int has_y, int has_z,
                        int slot)
{
  ro_ad_tape *T = c->T;
  const veh_trk *t = &b->tr;
  ro_ad pz = ro_ad_mul(T, t->om[0], zc), py = ro_ad_mul(T, t->om[0], y);
  /* ydot = w_y + phi_t' z, zdot = w_z - phi_t' y */
  ro_ad wy = has_y ? veh_q(c, slot, 0, 1) : ro_ad_neg(T, pz);
  ro_ad yd = has_y ? ro_ad_add(T, wy, pz) : ro_ad_c(0.0);
  ro_ad wz = has_z ? veh_q(c, slot, 1, 1) : py;
  ro_ad zd = has_z ? ro_ad_sub(T, wz, py) : ro_ad_c(0.0);
  b->y = kv_make(y, yd);
  b->z = kv_make(zc, zd);
  b->w[1] = wy, b->w[2] = wz;
  /* w_x = Psi' (s_t z - c_t y) */
  b->w[0] = ro_ad_mul(T, t->Psid, ro_ad_sub(T, ro_ad_mul(T, t->t.s.x, zc),
                                            ro_ad_mul(T, t->t.c.x, y)));
}

/* A body other than a wheelset. */
static void rigid_body(veh_ctx *c, int slot, veh_bst *b, const veh_body *B)
{
  ro_ad_tape *T = c->T;
  const veh_trk *t = &b->tr;
  ro_ad y = veh_q(c, slot, 0, 0), z = veh_q(c, slot, 1, 0);
  ro_ad phi = veh_q(c, slot, 2, 0), psi = veh_q(c, slot, 3, 0);
  translation(c, b, y, ro_ad_addc(T, z, -B->h), B->dofs & DOF_Y, B->dofs & DOF_Z, slot);
  /* phi' = Omega_x - phi_t' - Psi' psi s_t */
  ro_ad Omx = (B->dofs & DOF_ROLL) ? veh_q(c, slot, 2, 1)
                                   : ro_ad_add(T, t->om[0], ro_ad_mul(T, t->om[1], psi));
  ro_ad phid = (B->dofs & DOF_ROLL)
                   ? ro_ad_sub(T, ro_ad_sub(T, Omx, t->om[0]), ro_ad_mul(T, t->om[1], psi))
                   : ro_ad_c(0.0);
  b->Om[0] = Omx;
  angular(c, b, kv_make(phi, phid), psi, veh_q(c, slot, 3, 1), B->dofs & DOF_YAW);
}

/* A wheelset: lateral u and yaw are the states; its height and roll follow the contact
 * geometry, r - r0 = rho_sigma(u) of the cone + flange (MODEL.md 4;
 * docs/vehicle-model.md 5.1). */
static void wheelset(veh_ctx *c, int slot, veh_bst *b, const veh_body *B)
{
  ro_ad_tape *T = c->T;
  const veh_trk *t = &b->tr;
  const veh_contact *k = &c->m->spec.contact[B->contact];
  ro_ad u = veh_q(c, slot, 0, 0), psi = veh_q(c, slot, 3, 0);
  ro_ad wy = veh_q(c, slot, 0, 1), rho[2], drho[2];
  for (int w = 0; w < 2; w++) {
    double sig = w == 0 ? 1.0 : -1.0, d[4], g[3];
    veh_contact_geom(k, w, u.v, d, g);
    rho[w] = ro_ad_f1(T, u, d[0], d[1], d[2]);
    drho[w] = ro_ad_f1(T, u, d[1], d[2], d[3]);
    ro_ad tg = k->model == VC_CONE ? ro_ad_scale(T, sig, drho[w])  /* tan gamma = sigma r' */
                                   : ro_ad_f1(T, u, g[0], g[1], g[2]);
    b->tg[w] = kv_make(tg, ro_ad_c(0.0));
  }
  /* z = -(r0 + (rho_+ + rho_-)/2), or the profile table's rise; u' = w_y + phi_t' z */
  ro_ad rise[2];
  veh_contact_rise(T, k, u, rho, rise);
  ro_ad zc = ro_ad_sub(T, ro_ad_neg(T, rise[0]), ro_ad_c(B->h));
  ro_ad ud = ro_ad_add(T, wy, ro_ad_mul(T, t->om[0], zc));
  for (int w = 0; w < 2; w++) b->rho[w] = kv_make(rho[w], ro_ad_mul(T, drho[w], ud));
  /* phi_r = -(rho_+ - rho_-)/(2 b0), or the profile table's */
  kv rsum = kv_add(T, b->rho[0], b->rho[1]), rdif = kv_sub(T, b->rho[0], b->rho[1]);
  kv phi = veh_contact_roll(T, k, u, ud, rdif);
  b->y = kv_make(u, ud);
  b->z = kv_make(zc, k->model == VC_CONE ? ro_ad_scale(T, -0.5, rsum.d)
                                         : ro_ad_neg(T, ro_ad_mul(T, rise[1], ud)));
  b->w[1] = wy;
  b->w[2] = ro_ad_add(T, b->z.d, ro_ad_mul(T, t->om[0], u));
  b->w[0] = ro_ad_mul(T, t->Psid, ro_ad_sub(T, ro_ad_mul(T, t->t.s.x, zc),
                                            ro_ad_mul(T, t->t.c.x, u)));
  /* the mean rolling radius (5.3), the centre's height on the cone */
  b->rref = k->model == VC_CONE ? ro_ad_neg(T, zc) : ro_ad_addc(T, ro_ad_scale(T, 0.5, rsum.x), B->h);
  /* Omega_x = phi_r' + phi_t' + Psi' psi s_t */
  b->Om[0] = ro_ad_add(T, ro_ad_add(T, phi.d, t->om[0]), ro_ad_mul(T, t->om[1], psi));
  angular(c, b, phi, psi, veh_q(c, slot, 3, 1), B->dofs & DOF_YAW);
}

void veh_body_state(veh_ctx *c, int slot, veh_bst *b)
{
  const veh_body *B = &c->m->spec.body[c->G->bod[slot]];
  b->body = c->G->bod[slot];
  veh_track(c, slot, &b->tr);
  if (B->kind == VB_WHEELSET) wheelset(c, slot, b, B);
  else rigid_body(c, slot, b, B);
}

void veh_place_in(veh_ctx *c, const veh_bst *a, const veh_bst *b, veh_place *p)
{
  ro_ad_tape *T = c->T;
  const veh_body *A = &c->m->spec.body[a->body], *B = &c->m->spec.body[b->body];
  double v = c->m->v, o = B->x - A->x;
  kv dpsi = kv_const(0.0), e = kv_const(0.0);
  if (a != b && o != 0.0) {
    /* Dpsi = Psi_b - Psi_a, e = Y_b - Y_a - o Psi_a; rates v (k_b - k_a),
     * v (Psi_b - Psi_a - o k_a) (docs/vehicle-model.md 2.2) */
    ro_ad dp = ro_ad_sub(T, b->tr.psi, a->tr.psi);
    dpsi = kv_make(dp, ro_ad_scale(T, v, ro_ad_sub(T, b->tr.k, a->tr.k)));
    e = kv_make(ro_ad_sub(T, ro_ad_sub(T, b->tr.y, a->tr.y), ro_ad_scale(T, o, a->tr.psi)),
                ro_ad_scale(T, v, ro_ad_sub(T, dp, ro_ad_scale(T, o, a->tr.k))));
  }
  /* track axes of b: (I + Dpsi z^) R_x(phi_t); body axes: eps = Dpsi z + psi n_t,
   * n_t = (0, -s_t, c_t) */
  p->t.r = b->tr.t;
  p->t.eps.c[0] = kv_const(0.0), p->t.eps.c[1] = kv_const(0.0), p->t.eps.c[2] = dpsi;
  p->o.r = b->ra;
  p->o.eps.c[0] = kv_const(0.0);
  p->o.eps.c[1] = kv_neg(T, kv_mul(T, b->psi, b->tr.t.s));
  p->o.eps.c[2] = kv_add(T, dpsi, kv_mul(T, b->psi, b->tr.t.c));
  /* centre of mass: (o, e, 0) + (I + Dpsi z^) R_x(phi_t) (0, y, z) */
  kv3 rT;
  rT.c[0] = kv_const(0.0), rT.c[1] = b->y, rT.c[2] = b->z;
  kv3 rH = kv_rotx(T, &b->tr.t, rT);
  p->c.c[0] = kv_sub(T, kv_const(o), kv_mul(T, dpsi, rH.c[1]));
  p->c.c[1] = kv_add(T, e, rH.c[1]);
  p->c.c[2] = rH.c[2];
}

kv3 veh_point_at(veh_ctx *c, const veh_place *p, const double *rho)
{
  return kv_ori_apply_at(c->T, &p->o, kv3_const(rho), &p->c);
}
