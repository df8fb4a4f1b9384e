/* Counts and totals of a vehicle specification (vehicle.h, `railopt vehicle`). */
#include "veh_impl.h"

#include <math.h>
#include <stdio.h>

void ro_vehicle_spec_info(const ro_vehicle_spec *s, ro_vehicle_info *out)
{
  ro_vehicle_info r = {0};
  double xlo = INFINITY, xhi = -INFINITY;
  r.front = -INFINITY;
  for (int b = 0; b < s->nbody; b++) {
    const veh_body *B = &s->body[b];
    r.mass += B->m;
    r.front = fmax(r.front, B->x);
    if (B->kind == VB_CARBODY) r.ncarbody++;
    else if (B->kind == VB_FRAME) r.nframe++;
    else {
      r.nwheelset++;
      xlo = fmin(xlo, B->x), xhi = fmax(xhi, B->x);
    }
  }
  r.nelement = s->nelem;
  r.npoint = s->npoint;
  r.length = r.nwheelset ? xhi - xlo : 0.0;
  *out = r;
}

int ro_vehicle_spec_b0_mismatch(const ro_vehicle_spec *s, double b0, double *found,
                                char *name, size_t nname)
{
  for (int k = 0; k < s->ncontact; k++) {
    const veh_contact *C = &s->contact[k];
    if (fabs(C->b0 - b0) <= 1e-9 * b0) continue;
    *found = C->b0;
    snprintf(name, nname, "%s", C->name);
    return C->line > 0 ? C->line : 1;
  }
  return 0;
}
