/* Validation of a vehicle specification: ranges, references, the topology the model
 * supports (docs/vehicle-file.md, "Validation").  Every message names the file, the
 * line of the section and the key. */
#include "veh_build.h"

#include <math.h>
#include <stdio.h>

static ro_status bad(const ro_vehicle_spec *s, int line, const char *sec, const char *name,
                     const char *key, ro_error *err, const char *what)
{
  return ro_error_set(err, RO_ERR_INPUT, "%s:%d: [%s%s%s] %s: %s", s->path[0] ? s->path : "(vehicle)",
                      line, sec, name[0] ? " " : "", name, key, what);
}

static int pos(double v) { return isfinite(v) && v > 0.0; }
static int nonneg(double v) { return isfinite(v) && v >= 0.0; }

static ro_status check_body(const ro_vehicle_spec *s, int b, ro_error *err)
{
  const veh_body *B = &s->body[b];
  if (!pos(B->m)) return bad(s, B->line, "body", B->name, "mass", err, "must be > 0 kg (allowed (0, inf))");
  static const char *const ik[3] = {"Ixx", "Iyy", "Izz"};
  for (int i = 0; i < 3; i++)
    if (!(B->kind == VB_WHEELSET && i == 1 ? nonneg(B->I[i]) : pos(B->I[i])))
      return bad(s, B->line, "body", B->name, ik[i], err, "inertia must be > 0 kg m^2 (wheelset spin inertia Iyy >= 0)");
  if (!isfinite(B->x) || fabs(B->x) > 100.0)
    return bad(s, B->line, "body", B->name, "x", err, "must lie in [-100, 100] m");
  if (!pos(B->h) || B->h > 10.0)
    return bad(s, B->line, "body", B->name, B->kind == VB_WHEELSET ? "r0" : "height", err,
               "must lie in (0, 10] m");
  if (B->kind == VB_WHEELSET) {
    if (!(B->dofs & DOF_Y) || (B->dofs & (DOF_Z | DOF_ROLL)))
      return bad(s, B->line, "body", B->name, "dofs", err, "a wheelset has y and optionally yaw (allowed: y, y yaw)");
    if (B->contact < 0 || B->contact >= s->ncontact)
      return bad(s, B->line, "body", B->name, "contact", err, "names no [contact] section");
  } else if (B->dofs == 0 || (B->dofs & ~(DOF_Y | DOF_Z | DOF_ROLL | DOF_YAW))) {
    return bad(s, B->line, "body", B->name, "dofs", err, "allowed: any of y z roll yaw");
  }
  return RO_OK;
}

static ro_status check_contact(const ro_vehicle_spec *s, int k, ro_error *err)
{
  const veh_contact *C = &s->contact[k];
  const char *n = C->name;
  if (!pos(C->b0) || C->b0 > 2.0) return bad(s, C->line, "contact", n, "b0", err, "allowed (0, 2] m");
  if (C->model == VC_CONE && !(C->lambda > 0 && C->lambda < 1)) return bad(s, C->line, "contact", n, "lambda", err, "allowed (0, 1)");
  if (!(C->gamma_f > 0 && C->gamma_f <= 89 * RO_PI / 180 && (C->model != VC_CONE || tan(C->gamma_f) > C->lambda)))
    return bad(s, C->line, "contact", n, "gamma_f_deg", err, "allowed (0, 89] with tan(gamma_f) > lambda");
  if (!pos(C->delta_f) || C->delta_f > 0.1) return bad(s, C->line, "contact", n, "delta_f", err, "allowed (0, 0.1] m");
  if (C->model == VC_CONE && (!pos(C->w_f) || C->w_f > 0.01)) return bad(s, C->line, "contact", n, "w_f", err, "allowed (0, 0.01] m");
  if (!nonneg(C->f11) || !nonneg(C->f22) || !nonneg(C->f23) || !nonneg(C->f33))
    return bad(s, C->line, "contact", n, "f11", err, "Kalker coefficients must be >= 0");
  if (!pos(C->mu) || C->mu > 2) return bad(s, C->line, "contact", n, "mu", err, "allowed (0, 2]");
  return RO_OK;
}

static ro_status check_bump(const ro_vehicle_spec *s, const veh_elem *E, ro_error *err)
{
  if (!pos(E->gap)) return bad(s, E->line, "element", E->name, "gap", err, "free play must be > 0 m");
  if (E->ntab < 1) return bad(s, E->line, "element", E->name, "force", err, "needs at least one point 'deflection force'");
  double d0 = E->gap, f0 = 0.0;
  for (int i = 0; i < E->ntab; i++) {
    if (!(E->td[i] > d0) || !(E->tf[i] >= f0) || !isfinite(E->tf[i]))
      return bad(s, E->line, "element", E->name, "force", err,
                 "deflections must increase from the gap and forces must not decrease");
    d0 = E->td[i], f0 = E->tf[i];
  }
  if (!pos(E->wsm) || E->wsm > 0.01)
    return bad(s, E->line, "element", E->name, "smoothing", err, "allowed (0, 0.01] m");
  return RO_OK;
}

static ro_status check_elem(const ro_vehicle_spec *s, int e, ro_error *err)
{
  const veh_elem *E = &s->elem[e];
  if (E->a < 0 || E->b < 0 || E->a >= s->nbody || E->b >= s->nbody || E->a == E->b)
    return bad(s, E->line, "element", E->name, "bodies", err, "two different bodies of the file");
  if (s->body[E->a].kind == VB_WHEELSET && s->body[E->b].kind == VB_WHEELSET)
    return bad(s, E->line, "element", E->name, "bodies", err, "an element between two wheelsets is not supported");
  for (int i = 0; i < 3; i++)
    if (!nonneg(E->k[i]) || !nonneg(E->c[i]))
      return bad(s, E->line, "element", E->name, "kx", err, "stiffness and damping must be >= 0");
  if (E->type == VE_ROTATIONAL && (!nonneg(E->kr) || !nonneg(E->cr) || (E->axis != 0 && E->axis != 2)))
    return bad(s, E->line, "element", E->name, "k", err, "rotational: k, c >= 0 about axis roll or yaw");
  if (E->type == VE_BUMPSTOP) return check_bump(s, E, err);
  /* an element off the centre line needs its mirror twin (the rest state is symmetric) */
  int has_twin = (e + 1 < s->nelem && s->elem[e + 1].mirror) || E->mirror;
  if (!has_twin && E->type != VE_ROTATIONAL && (E->pa[1] != 0.0 || E->pb[1] != 0.0))
    return bad(s, E->line, "element", E->name, "mirror", err,
               "an element off the centre line (y != 0) needs its mirror twin: mirror = yes");
  return RO_OK;
}

/* The contract describes one car body on two wheelsets joined by springs (MODEL.md). */
static ro_status check_contract(const ro_vehicle_spec *s, ro_error *err)
{
  const veh_body *C = &s->body[s->car];
  if (C->dofs != (DOF_Y | DOF_ROLL | DOF_YAW))
    return bad(s, C->line, "body", C->name, "dofs", err, "physics = contract needs the car body's y roll yaw");
  for (int b = 0; b < s->nbody; b++) {
    const veh_body *B = &s->body[b];
    if (b != s->car && (B->kind != VB_WHEELSET || B->dofs != (DOF_Y | DOF_YAW)))
      return bad(s, B->line, "body", B->name, "kind", err, "physics = contract: only the car body and wheelsets with y yaw");
  }
  for (int e = 0; e < s->nelem; e++)
    if (s->elem[e].type != VE_SPRING)
      return bad(s, s->elem[e].line, "element", s->elem[e].name, "type", err, "physics = contract: springs only");
  return RO_OK;
}

ro_status veh_spec_check(const ro_vehicle_spec *s, ro_error *err)
{
  if (s->nbody < 2) return bad(s, 0, "body", "", "kind", err, "a vehicle needs a car body and wheelsets");
  if (s->car < 0 || s->car >= s->nbody || s->body[s->car].kind != VB_CARBODY)
    return bad(s, 0, "vehicle", "", "car_body", err, "exactly one body of kind carbody");
  ro_status st = RO_OK;
  int nws = 0;
  for (int k = 0; k < s->ncontact && st == RO_OK; k++) st = check_contact(s, k, err);
  for (int b = 0; b < s->nbody && st == RO_OK; b++) {
    st = check_body(s, b, err);
    nws += s->body[b].kind == VB_WHEELSET;
    if (st == RO_OK && b != s->car && s->body[b].kind == VB_CARBODY)
      st = bad(s, s->body[b].line, "body", s->body[b].name, "kind", err, "only one carbody");
  }
  if (st == RO_OK && nws < 1) st = bad(s, 0, "body", "", "kind", err, "no wheelset");
  for (int e = 0; e < s->nelem && st == RO_OK; e++) st = check_elem(s, e, err);
  for (int p = 0; p < s->npoint && st == RO_OK; p++)
    if (s->point[p].body < 0 || s->point[p].body >= s->nbody || s->body[s->point[p].body].kind == VB_WHEELSET)
      st = bad(s, s->point[p].line, "point", s->point[p].name, "body", err, "a body of the file (not a wheelset)");
  if (st == RO_OK && s->physics == VP_CONTRACT) st = check_contract(s, err);
  return st;
}
