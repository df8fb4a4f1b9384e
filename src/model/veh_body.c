/* Bodies of the consistent vehicle physics: the loads on a body as right-hand-side rows
 * and outputs, and each body's own group (kinematics, transport terms, body outputs)
 * (docs/vehicle-model.md sections 3 and 6). */
#include "veh_phys.h"

/* Row index of output k (-1: none). */
static int orow(const veh_model *m, int k) { return k >= 0 ? m->nx + k : -1; }

static void emit(veh_ctx *c, int r, ro_ad v)
{
  if (r >= 0) veh_emit_row(c, r, v);
}

/* The body's specific force per unit mass in body axes (lateral, vertical) from a
 * track-axes force: (c F_y + s F_z, -s F_y + c F_z)/m (docs/vehicle-model.md 6.2). */
static void body_axes(ro_ad_tape *T, const veh_bst *b, double m, const ro_ad F[3],
                      ro_ad *ly, ro_ad *lz)
{
  ro_ad c = b->r.c.x, s = b->r.s.x;
  *ly = ro_ad_scale(T, 1.0 / m, ro_ad_add(T, ro_ad_mul(T, c, F[1]), ro_ad_mul(T, s, F[2])));
  *lz = ro_ad_scale(T, 1.0 / m, ro_ad_sub(T, ro_ad_mul(T, c, F[2]), ro_ad_mul(T, s, F[1])));
}

/* Measuring points of body b: a_sf += ly + (dOm x rho)_y, a_z += lz + (dOm x rho)_z,
 * with dOm = (dOx, 0, dOz) the angular acceleration part of the load. */
static void points(veh_ctx *c, int body, ro_ad ly, ro_ad lz, ro_ad dOx, ro_ad dOz)
{
  veh_model *m = c->m;
  ro_ad_tape *T = c->T;
  for (int p = 0; p < m->spec.npoint; p++) {
    const veh_point *P = &m->spec.point[p];
    if (P->body != body) continue;
    /* (dOm x rho)_y = dOz rho_x - dOx rho_z, (dOm x rho)_z = dOx rho_y */
    ro_ad ay = ro_ad_add(T, ly, ro_ad_lin(T, P->p[0], dOz, -P->p[2], dOx));
    ro_ad az = ro_ad_add(T, lz, ro_ad_scale(T, P->p[1], dOx));
    emit(c, orow(m, m->po_asf[p]), ay);
    emit(c, orow(m, m->po_az[p]), az);
  }
}

void veh_load_emit(veh_ctx *c, const veh_bst *b, const veh_load *l)
{
  veh_model *m = c->m;
  ro_ad_tape *T = c->T;
  const veh_body *B = &m->spec.body[b->body];
  const veh_layout *L = &m->lay[b->body];
  ro_ad fy = ro_ad_scale(T, 1.0 / B->m, l->F[1]), fz = ro_ad_scale(T, 1.0 / B->m, l->F[2]);
  ro_ad ox = ro_ad_scale(T, 1.0 / B->I[0], l->M[0]), oz = ro_ad_scale(T, 1.0 / B->I[2], l->M[2]);
  emit(c, L->w[0], fy), emit(c, L->w[1], fz), emit(c, L->w[2], ox), emit(c, L->w[3], oz);
  if (B->kind == VB_WHEELSET) return;
  const veh_body_out *o = &m->bo[b->body];
  ro_ad ly, lz;
  body_axes(T, b, B->m, l->F, &ly, &lz);
  /* a_b: (c_t F_y - s_t F_z)/m (the lateral force in the unrolled frame) */
  emit(c, orow(m, o->ab), ro_ad_sub(T, ro_ad_mul(T, b->tr.t.c.x, fy), ro_ad_mul(T, b->tr.t.s.x, fz)));
  emit(c, orow(m, o->at), fy);
  emit(c, orow(m, o->asf), ly);
  emit(c, orow(m, o->az), lz);
  emit(c, orow(m, o->roll_acc), ox);
  points(c, b->body, ly, lz, ox, oz);
}

/* Omega x (Omega x rho), body axes. */
static void centripetal(ro_ad_tape *T, const ro_ad Om[3], const double *rho, ro_ad o[3])
{
  ro_ad r[3] = {ro_ad_c(rho[0]), ro_ad_c(rho[1]), ro_ad_c(rho[2])}, a[3];
  a[0] = ro_ad_sub(T, ro_ad_mul(T, Om[1], r[2]), ro_ad_mul(T, Om[2], r[1]));
  a[1] = ro_ad_sub(T, ro_ad_mul(T, Om[2], r[0]), ro_ad_mul(T, Om[0], r[2]));
  a[2] = ro_ad_sub(T, ro_ad_mul(T, Om[0], r[1]), ro_ad_mul(T, Om[1], r[0]));
  o[0] = ro_ad_sub(T, ro_ad_mul(T, Om[1], a[2]), ro_ad_mul(T, Om[2], a[1]));
  o[1] = ro_ad_sub(T, ro_ad_mul(T, Om[2], a[0]), ro_ad_mul(T, Om[0], a[2]));
  o[2] = ro_ad_sub(T, ro_ad_mul(T, Om[0], a[1]), ro_ad_mul(T, Om[1], a[0]));
}

/* Transport terms of the translational equations in track axes:
 * g_T - A_O - omega_T x w (docs/vehicle-model.md 3.3). */
void veh_transport(veh_ctx *c, const veh_bst *b, double g, ro_ad *ay, ro_ad *az)
{
  ro_ad_tape *T = c->T;
  const veh_trk *t = &b->tr;
  double v2 = c->m->v * c->m->v;
  ro_ad v2k = ro_ad_scale(T, v2, t->k);
  /* (omega x w)_y = om_z w_x - om_x w_z; (omega x w)_z = om_x w_y - om_y w_x */
  ro_ad cy = ro_ad_c(0.0), cz = ro_ad_c(0.0);
  if (c->m->spec.transport == VT_FULL) {
    cy = ro_ad_det2(T, t->om[2], b->w[0], t->om[0], b->w[2]);
    cz = ro_ad_det2(T, t->om[0], b->w[1], t->om[1], b->w[0]);
  }
  *ay = ro_ad_sub(T, ro_ad_sub(T, ro_ad_scale(T, g, t->t.s.x), ro_ad_mul(T, v2k, t->t.c.x)), cy);
  *az = ro_ad_sub(T, ro_ad_add(T, ro_ad_scale(T, g, t->t.c.x), ro_ad_mul(T, v2k, t->t.s.x)), cz);
}

/* Gyroscopic parts of the roll and yaw accelerations (Euler, principal axes, pitch
 * constrained): -(I_z - I_y) Om_y Om_z / I_x, -(I_y - I_x) Om_x Om_y / I_z. */
static void gyro(ro_ad_tape *T, const veh_body *B, const veh_bst *b, int full, ro_ad *gx,
                 ro_ad *gz)
{
  *gx = *gz = ro_ad_c(0.0);
  if (!full) return;
  *gx = ro_ad_scale(T, -(B->I[2] - B->I[1]) / B->I[0], ro_ad_mul(T, b->Om[1], b->Om[2]));
  *gz = ro_ad_scale(T, -(B->I[1] - B->I[0]) / B->I[2], ro_ad_mul(T, b->Om[0], b->Om[1]));
}

/* Outputs of the body's own terms: a_b, a_t, a_z (+g: zero at rest), roll rate and
 * acceleration, y and the measuring points' rotational terms and +g (docs/vehicle-model.md 6). */
static void body_outputs(veh_ctx *c, const veh_bst *b, ro_ad ay, ro_ad gx, ro_ad gz)
{
  veh_model *m = c->m;
  ro_ad_tape *T = c->T;
  const veh_trk *t = &b->tr;
  const veh_body_out *o = &m->bo[b->body];
  double v = m->v;
  /* a_b: -v^2 k + (v k)^2 y_H, y_H = c_t y - s_t z */
  ro_ad yH = ro_ad_sub(T, ro_ad_mul(T, t->t.c.x, b->y.x), ro_ad_mul(T, t->t.s.x, b->z.x));
  ro_ad cen = m->spec.transport == VT_FULL ? ro_ad_mul(T, ro_ad_sq(T, t->Psid), yH) : ro_ad_c(0.0);
  emit(c, orow(m, o->ab), ro_ad_sub(T, cen, ro_ad_scale(T, v * v, t->k)));
  /* a_t: the transport part + v^2 phi_t'' z + v phi_t' z' */
  ro_ad at = ro_ad_add(T, ro_ad_add(T, ay, ro_ad_scale(T, v * v, ro_ad_mul(T, t->ddphi, b->z.x))),
                       ro_ad_mul(T, t->om[0], b->z.d));
  emit(c, orow(m, o->at), at);
  emit(c, orow(m, o->az), ro_ad_c(m->g[b->body]));
  emit(c, orow(m, o->roll_rate), b->Om[0]);
  emit(c, orow(m, o->roll_acc), gx);
  emit(c, orow(m, o->y), b->y.x);
  for (int p = 0; p < m->spec.npoint; p++) {
    const veh_point *P = &m->spec.point[p];
    if (P->body != b->body) continue;
    ro_ad cp[3] = {ro_ad_c(0.0), ro_ad_c(0.0), ro_ad_c(0.0)};
    if (m->spec.transport == VT_FULL) centripetal(T, b->Om, P->p, cp);
    emit(c, orow(m, m->po_asf[p]), ro_ad_add(T, cp[1], ro_ad_lin(T, P->p[0], gz, -P->p[2], gx)));
    ro_ad az = ro_ad_add(T, cp[2], ro_ad_scale(T, P->p[1], gx));
    emit(c, orow(m, m->po_az[p]), ro_ad_add(T, az, ro_ad_c(m->g[b->body])));
  }
}

void veh_body_group(veh_ctx *c)
{
  veh_model *m = c->m;
  ro_ad_tape *T = c->T;
  veh_bst b;
  veh_body_state(c, 0, &b);
  const veh_body *B = &m->spec.body[b.body];
  const veh_layout *L = &m->lay[b.body];
  /* kinematic rows: y', z', phi', psi' */
  emit(c, L->q[0], b.y.d), emit(c, L->q[1], b.z.d);
  emit(c, L->q[2], b.r.a.d), emit(c, L->q[3], b.psi.d);
  ro_ad ay, az, gx, gz;
  veh_transport(c, &b, m->g[b.body], &ay, &az);
  gyro(T, B, &b, m->spec.transport == VT_FULL, &gx, &gz);
  emit(c, L->w[0], ay), emit(c, L->w[1], az), emit(c, L->w[2], gx), emit(c, L->w[3], gz);
  body_outputs(c, &b, ay, gx, gz);
}

void veh_link_group(veh_ctx *c)
{
  veh_bst st[2];
  veh_place pl[2];
  veh_load acc[2];
  veh_body_state(c, 0, &st[0]);
  veh_body_state(c, 1, &st[1]);
  for (int k = 0; k < 2; k++) veh_place_in(c, &st[0], &st[k], &pl[k]), veh_load_zero(&acc[k]);
  veh_elements(c, st, pl, acc);
  for (int k = 0; k < 2; k++) veh_load_emit(c, &st[k], &acc[k]);
}
