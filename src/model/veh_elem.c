/* Suspension elements of the consistent vehicle physics: linear springs and dampers
 * along three axes, rotational (roll, yaw) springs and dampers, lateral bump stops
 * with free play (docs/vehicle-model.md section 4). */
#include "veh_phys.h"

/* ---- force vectors (no rates) ------------------------------------------------------- */

static void cross_ad(ro_ad_tape *T, const ro_ad a[3], const ro_ad b[3], ro_ad o[3])
{
  o[0] = ro_ad_det2(T, a[1], b[2], a[2], b[1]);
  o[1] = ro_ad_det2(T, a[2], b[0], a[0], b[2]);
  o[2] = ro_ad_det2(T, a[0], b[1], a[1], b[0]);
}

static void eps_of(const kvori *o, ro_ad e[3])
{
  for (int i = 0; i < 3; i++) e[i] = o->eps.c[i].x;
}

/* v_H = R_x(phi) v + eps x (R_x(phi) v) */
static void ori_apply(ro_ad_tape *T, const kvori *o, const ro_ad v[3], ro_ad out[3])
{
  ro_ad w[3], e[3], x[3];
  w[0] = v[0];
  w[1] = ro_ad_det2(T, o->r.c.x, v[1], o->r.s.x, v[2]);
  w[2] = ro_ad_dot2(T, o->r.s.x, v[1], o->r.c.x, v[2]);
  eps_of(o, e);
  cross_ad(T, e, w, x);
  for (int i = 0; i < 3; i++) out[i] = ro_ad_add(T, w[i], x[i]);
}

/* v_B = R_x(phi)^T (v - eps x v) */
static void ori_inv(ro_ad_tape *T, const kvori *o, const ro_ad v[3], ro_ad out[3])
{
  ro_ad e[3], x[3], w[3];
  eps_of(o, e);
  cross_ad(T, e, v, x);
  for (int i = 0; i < 3; i++) w[i] = ro_ad_sub(T, v[i], x[i]);
  out[0] = w[0];
  out[1] = ro_ad_dot2(T, o->r.c.x, w[1], o->r.s.x, w[2]);
  out[2] = ro_ad_det2(T, o->r.c.x, w[2], o->r.s.x, w[1]);
}

/* Loads on a placed body of a force F_H (in H) at body point rho and a moment M_H. */
static void load_on(ro_ad_tape *T, const veh_place *p, const ro_ad F_H[3], const double *rho,
                    const ro_ad M_H[3], veh_load *l)
{
  ro_ad Fb[3], r[3];
  ori_inv(T, &p->t, F_H, l->F);
  ori_inv(T, &p->o, F_H, Fb);
  for (int i = 0; i < 3; i++) r[i] = ro_ad_c(rho ? rho[i] : 0.0);
  cross_ad(T, r, Fb, l->M);
  if (!M_H) return;
  ro_ad Mb[3];
  ori_inv(T, &p->o, M_H, Mb);
  for (int i = 0; i < 3; i++) l->M[i] = ro_ad_add(T, l->M[i], Mb[i]);
}

/* ---- element axes --------------------------------------------------------------------- */

/* The mean of two placements' body axes (roll and small rotation vector averaged;
 * docs/vehicle-model.md 4.1): the same for every element of a group (the mean is
 * symmetric to the last bit), so computed once per group. */
static kvori mean_axes(ro_ad_tape *T, const veh_place *pa, const veh_place *pb)
{
  kvori E;
  for (int i = 0; i < 3; i++) E.eps.c[i] = kv_lin(T, 0.5, pa->o.eps.c[i], 0.5, pb->o.eps.c[i]);
  E.r = kv_angle(T, kv_lin(T, 0.5, pa->o.r.a, 0.5, pb->o.r.a));
  return E;
}

/* Axes of element e: those of body a, of body b, or their mean Em. */
static const kvori *element_axes(const veh_elem *e, const veh_place *pa, const veh_place *pb,
                                 const kvori *Em)
{
  return e->axes == AX_A ? &pa->o : e->axes == AX_B ? &pb->o : Em;
}

/* ---- force laws ---------------------------------------------------------------------- */

/* Bump stop: magnitude f(d) = sum_i dk_i w sp((d - x_i)/w) of the table read as
 * piecewise linear from (gap, 0), corners rounded; force -(f(d) - f(-d)) (odd). */
static double bump_mag(const veh_elem *e, double d, double *d1, double *d2)
{
  double f = 0.0, w = e->wsm;
  *d1 = *d2 = 0.0;
  for (int i = 0; i < e->nb; i++) {
    double z = (d - e->bx[i]) / w, ez = exp(-fabs(z));
    double sg = z >= 0 ? 1.0 / (1.0 + ez) : ez / (1.0 + ez);
    double sp = fmax(z, 0.0) + log1p(ez);
    f += e->bk[i] * w * sp;
    *d1 += e->bk[i] * sg;
    *d2 += e->bk[i] * sg * (1.0 - sg) / w;
  }
  return f;
}

static ro_ad bump_force(ro_ad_tape *T, const veh_elem *e, ro_ad d)
{
  double p1, p2, m1, m2, fp = bump_mag(e, d.v, &p1, &p2), fm = bump_mag(e, -d.v, &m1, &m2);
  return ro_ad_f1(T, d, -(fp - fm), -(p1 + m1), -(p2 - m2));
}

/* ---- elements ------------------------------------------------------------------------- */

static void emit_out(veh_ctx *c, int e, int k, ro_ad v)
{
  veh_emit_row(c, c->m->nx + c->m->eo[e] + k, v);
}

/* Spring, damper and bump stop: deflection D of b's point from a's in the element axes,
 * minus its rest value; F = pre - K D - C D' on b (docs/vehicle-model.md 4.2). */
static void spring(veh_ctx *c, int ie, const veh_place *pa, const veh_place *pb,
                   const kvori *Em, veh_load *la, veh_load *lb)
{
  ro_ad_tape *T = c->T;
  const veh_elem *e = &c->m->spec.elem[ie];
  kv3 D = kv3_sub(T, veh_point_at(c, pb, e->pb), veh_point_at(c, pa, e->pa));
  const kvori *E = element_axes(e, pa, pb, Em);
  kv3 DE = kv_ori_inv(T, E, D);
  ro_ad F[3], FH[3], FHm[3];
  if (c->m->capture)
    for (int i = 0; i < 3; i++) c->m->spec.elem[ie].drest[i] = DE.c[i].x.v;
  for (int i = 0; i < 3; i++) {
    ro_ad d = ro_ad_addc(T, DE.c[i].x, -e->drest[i]);
    ro_ad f = ro_ad_addc(T, ro_ad_lin(T, -e->k[i], d, -e->c[i], DE.c[i].d), e->pre[i]);
    if (e->type == VE_BUMPSTOP && i == 1) f = ro_ad_add(T, f, bump_force(T, e, d));
    F[i] = f;
    if (e->type == VE_SPRING) emit_out(c, ie, i, d);
    if (e->type == VE_BUMPSTOP && i == 1) emit_out(c, ie, 0, d), emit_out(c, ie, 1, f);
  }
  ori_apply(T, E, F, FH);
  for (int i = 0; i < 3; i++) FHm[i] = ro_ad_neg(T, FH[i]);
  load_on(T, pb, FH, e->pb, NULL, lb);
  load_on(T, pa, FHm, e->pa, NULL, la);
}

/* Rotational spring and damper about the element's x (roll) or z (yaw) axis: the
 * relative rotation of b from a, M = -k theta - c theta' on b. */
static void rotational(veh_ctx *c, int ie, const veh_place *pa, const veh_place *pb,
                       const kvori *Em, veh_load *la, veh_load *lb)
{
  ro_ad_tape *T = c->T;
  const veh_elem *e = &c->m->spec.elem[ie];
  const kvori *E = element_axes(e, pa, pb, Em);
  kv3 rel;
  rel.c[0] = kv_sub(T, pb->o.r.a, pa->o.r.a);
  for (int i = 1; i < 3; i++) rel.c[i] = kv_sub(T, pb->o.eps.c[i], pa->o.eps.c[i]);
  rel.c[0] = kv_add(T, rel.c[0], kv_sub(T, pb->o.eps.c[0], pa->o.eps.c[0]));
  kv3 relE = kv_ori_inv(T, E, rel);
  kv th = relE.c[e->axis];
  ro_ad Mv = ro_ad_lin(T, -e->kr, th.x, -e->cr, th.d), ME[3], MH[3], MHm[3];
  emit_out(c, ie, 0, th.x);
  for (int i = 0; i < 3; i++) ME[i] = i == e->axis ? Mv : ro_ad_c(0.0);
  ori_apply(T, E, ME, MH);
  for (int i = 0; i < 3; i++) MHm[i] = ro_ad_neg(T, MH[i]);
  ro_ad zero[3] = {ro_ad_c(0.0), ro_ad_c(0.0), ro_ad_c(0.0)};
  load_on(T, pb, zero, NULL, MH, lb);
  load_on(T, pa, zero, NULL, MHm, la);
}

void veh_load_zero(veh_load *l)
{
  for (int i = 0; i < 3; i++) l->F[i] = l->M[i] = ro_ad_c(0.0);
}

void veh_load_add(ro_ad_tape *T, veh_load *l, const veh_load *a)
{
  for (int i = 0; i < 3; i++) {
    l->F[i] = ro_ad_add(T, l->F[i], a->F[i]);
    l->M[i] = ro_ad_add(T, l->M[i], a->M[i]);
  }
}

/* Element ie with the group's mean axes Em (NULL: computed here). */
static void element(veh_ctx *c, int ie, const veh_place pl[2], const kvori *Em, veh_load out[2])
{
  const veh_elem *e = &c->m->spec.elem[ie];
  int sa = c->G->bod[0] == e->a ? 0 : 1, sb = 1 - sa;
  kvori E;
  if (!Em && e->axes == AX_MEAN) E = mean_axes(c->T, &pl[0], &pl[1]), Em = &E;
  veh_load_zero(&out[0]);
  veh_load_zero(&out[1]);
  if (e->type == VE_ROTATIONAL) rotational(c, ie, &pl[sa], &pl[sb], Em, &out[sa], &out[sb]);
  else spring(c, ie, &pl[sa], &pl[sb], Em, &out[sa], &out[sb]);
}

void veh_element(veh_ctx *c, int ie, const veh_bst st[2], const veh_place pl[2],
                 veh_load out[2])
{
  (void)st;
  element(c, ie, pl, NULL, out);
}

void veh_elements(veh_ctx *c, const veh_bst st[2], const veh_place pl[2], veh_load acc[2])
{
  const veh_group *G = c->G;
  kvori Em;
  int mean = 0;
  (void)st;
  for (int k = 0; k < G->nelem; k++) mean |= c->m->spec.elem[G->elem[k]].axes == AX_MEAN;
  if (mean) Em = mean_axes(c->T, &pl[0], &pl[1]);
  for (int k = 0; k < G->nelem; k++) {
    veh_load l[2], l2[2];
    element(c, G->elem[k], pl, mean ? &Em : NULL, l);
    /* a mirror twin follows its element: add the pair first, then to the sums */
    if (k + 1 < G->nelem && c->m->twin[G->elem[k]] == G->elem[k + 1]) {
      element(c, G->elem[++k], pl, mean ? &Em : NULL, l2);
      for (int s = 0; s < 2; s++) veh_load_add(c->T, &l[s], &l2[s]);
    }
    for (int s = 0; s < 2; s++) veh_load_add(c->T, &acc[s], &l[s]);
  }
}
