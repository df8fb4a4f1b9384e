/* The geometry of a route as CSV (report.h, ro_route_write_csv; `railopt geometry`):
 * rows on a grid of spacing ds and both limits at every junction. */
#include "railopt/report.h"

#include <math.h>

static void write_row(FILE *fp, const ro_route *r, double s, int side)
{
  ro_geom g;
  ro_route_eval(r, s, side, &g);
  fprintf(fp, "%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", s,
          g.piece, g.k, g.dk, g.ddk, g.psi, g.y, g.h, g.dh, g.phi, g.dphi, g.ddphi);
}

/* Both limits at junction s: from the left, then from the right. */
static void write_junction(FILE *fp, const ro_route *r, double s)
{
  write_row(fp, r, s, -1);
  write_row(fp, r, s, +1);
}

ro_status ro_route_write_csv(FILE *fp, const ro_route *r, double ds, ro_error *err)
{
  double Lc = ro_route_length(r);
  if (!(ds > 0 && ds <= 100))
    return ro_error_set(err, RO_ERR_INPUT, "geometry: ds = %g m (allowed (0, 100])", ds);
  if (Lc / ds > RO_ROUTE_CSV_MAX_ROWS)
    return ro_error_set(err, RO_ERR_INPUT, "geometry: ds = %g m gives more than %.0f rows "
                        "(allowed ds >= %g m)", ds, RO_ROUTE_CSV_MAX_ROWS, Lc / RO_ROUTE_CSV_MAX_ROWS);
  double J[RO_MAX_JUNCTIONS];
  ro_int nj = ro_route_junctions(r, J), j = 0;
  long n = (long)floor(Lc / ds + 1e-9);
  fprintf(fp, "s,piece,k,dk,ddk,psi,y,h,dh,phi,dphi,ddphi\n");
  for (long i = 0; i <= n + 1; i++) {
    double s = i <= n ? (double)i * ds : Lc;
    if (i == n + 1 && fabs(s - (double)n * ds) <= 1e-9) break; /* Lc already written */
    for (; j < nj && J[j] < s - 1e-9; j++) write_junction(fp, r, J[j]);
    if (j < nj && fabs(J[j] - s) <= 1e-9) continue; /* written as a junction next turn */
    write_row(fp, r, s, +1);
  }
  for (; j < nj; j++) write_junction(fp, r, J[j]);
  return RO_OK;
}
