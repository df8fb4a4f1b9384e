/* wagon2 as a vehicle specification: the car body on two wheelsets joined by four
 * axlebox springs (MODEL.md 5 and 10), in the contract's physics (to reproduce wagon2)
 * or the consistent one (docs/vehicle-model.md section 8). */
#include "veh_build.h"
#include "railopt/wagon2.h"

#include <stdio.h>
#include <string.h>

static void add_body(ro_vehicle_spec *s, const char *name, int kind, double m, double Ix,
                     double Iy, double Iz, double x, double h, int dofs)
{
  veh_body *B = &s->body[s->nbody++];
  memset(B, 0, sizeof *B);
  snprintf(B->name, sizeof B->name, "%s", name);
  B->kind = kind, B->m = m, B->I[0] = Ix, B->I[1] = Iy, B->I[2] = Iz, B->x = x, B->h = h;
  B->dofs = dofs, B->contact = kind == VB_WHEELSET ? 0 : -1;
}

/* Axlebox (wheelset j, side sigma): a spring between the car (a) and the wheelset (b)
 * meeting at (x_j, sigma d, H_p). */
static void add_axlebox(ro_vehicle_spec *s, const ro_wagon2_params *p, int ws, double sig)
{
  veh_elem *E = &s->elem[s->nelem++];
  const veh_body *A = &s->body[0], *B = &s->body[ws];
  memset(E, 0, sizeof *E);
  snprintf(E->name, sizeof E->name, "axlebox_%d.%s", ws, sig > 0 ? "p" : "m");
  E->type = VE_SPRING, E->a = 0, E->b = ws, E->axes = AX_MEAN, E->mirror = sig < 0;
  double at[3] = {B->x, sig * p->d, p->H_p};
  E->pa[0] = at[0] - A->x, E->pa[1] = at[1], E->pa[2] = A->h - at[2];
  E->pb[0] = at[0] - B->x, E->pb[1] = at[1], E->pb[2] = B->h - at[2];
  E->k[0] = p->kx, E->k[1] = p->ky, E->k[2] = p->kz;
  E->c[0] = p->cx, E->c[1] = p->cy, E->c[2] = p->cz;
}

void veh_spec_wagon2(const ro_wagon2_params *p, int physics, ro_vehicle_spec *s)
{
  memset(s, 0, sizeof *s);
  snprintf(s->name, sizeof s->name, "%s", physics == VP_CONTRACT ? "wagon2-elements" : "wagon2c");
  s->physics = physics;
  s->car = 0;
  int cdofs = physics == VP_CONTRACT ? DOF_Y | DOF_ROLL | DOF_YAW : DOF_Y | DOF_Z | DOF_ROLL | DOF_YAW;
  /* MODEL.md gives no pitch or wheelset roll inertia: pitch = yaw, wheelset roll = yaw
   * (they enter only the consistent physics' gyroscopic terms) */
  add_body(s, "car", VB_CARBODY, p->m_b, p->I_bx, p->I_bz, p->I_bz, 0.0, p->H_b, cdofs);
  add_body(s, "ws1", VB_WHEELSET, p->m_w, p->I_wz, p->I_wy, p->I_wz, p->a, p->r0, DOF_Y | DOF_YAW);
  add_body(s, "ws2", VB_WHEELSET, p->m_w, p->I_wz, p->I_wy, p->I_wz, -p->a, p->r0, DOF_Y | DOF_YAW);
  veh_contact *C = &s->contact[s->ncontact++];
  snprintf(C->name, sizeof C->name, "cone");
  C->b0 = p->b0, C->lambda = p->lambda, C->gamma_f = p->gamma_f, C->delta_f = p->delta_f;
  C->w_f = p->w_f, C->f11 = p->f11, C->f22 = p->f22, C->f23 = p->f23, C->f33 = p->f33;
  C->mu = p->mu;
  for (int j = 1; j <= 2; j++) add_axlebox(s, p, j, 1.0), add_axlebox(s, p, j, -1.0);
}

size_t veh_spec_size(void) { return sizeof(ro_vehicle_spec); }
