/* Counts and totals of a vehicle specification (vehicle.h, `railopt vehicle`). */
#include "veh_impl.h"

#include <math.h>

void ro_vehicle_spec_info(const ro_vehicle_spec *s, ro_vehicle_info *out)
{
  ro_vehicle_info r = {0};
  double xlo = INFINITY, xhi = -INFINITY;
  for (int b = 0; b < s->nbody; b++) {
    const veh_body *B = &s->body[b];
    r.mass += B->m;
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
