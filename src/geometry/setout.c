/* Setting-out of a route: rows by chainage and the arc's shift and new tangent point
 * (setout.h; docs/setout.md). */
#include "railopt/setout.h"

#include <math.h>

void ro_setout_eval(const ro_route *r, double v, double s, int side, ro_setout_row *row)
{
  ro_geom g;
  ro_point pt;
  ro_route_eval(r, s, side, &g);
  ro_route_point(r, s, &pt);
  row->s = s;
  row->point = RO_SETOUT_STATION;
  row->piece = g.piece;
  row->x = pt.x, row->y = pt.y, row->psi = g.psi;
  row->k = g.k;
  row->radius = g.k != 0.0 ? 1.0 / g.k : INFINITY;
  row->h = g.h;
  row->ramp = g.dh;           /* dh/ds (docs/setout.md section 1) */
  row->cant_rate = v * g.dh;  /* dh/dt = v dh/ds */
  row->offset_small = g.y;
}

void ro_setout_arc_eval(const ro_route *r, ro_setout_arc *a)
{
  double Le = r->Ls + r->l0, R = r->R;
  ro_point e;
  ro_route_point(r, Le, &e);
  a->s_sc = Le, a->x_sc = e.x, a->y_sc = e.y, a->psi_sc = e.psi;
  a->xc = e.x - R * sin(e.psi); /* centre: R along the normal at SC (section 2) */
  a->yc = e.y + R * cos(e.psi);
  a->shift = a->yc - R;
  a->s_tp = Le - R * e.psi;     /* arc continued back to heading 0 */
  a->x_tp = a->xc, a->y_tp = a->shift;
}

/* Side of a row at a junction: the transition's own limit (setout.h). */
static int junction_side(ro_setout_point p) { return p == RO_SETOUT_SC ? -1 : +1; }

/* Add a row (or only count it). */
static void put(const ro_route *r, double v, double s, ro_setout_point p, ro_setout_row *rows,
                ro_int max, ro_int *n)
{
  if (*n < max) {
    ro_setout_eval(r, v, s, junction_side(p), &rows[*n]);
    rows[*n].point = p;
  }
  (*n)++;
}

/* Kind of junction j of n (TS first, SC last, the joint between). */
static ro_setout_point junction_kind(ro_int j, ro_int n)
{
  return j == 0 ? RO_SETOUT_TS : j == n - 1 ? RO_SETOUT_SC : RO_SETOUT_JOINT;
}

ro_int ro_setout_table(const ro_route *r, double v, double step, ro_setout_row *rows,
                       ro_int max, ro_error *err)
{
  double Lc = ro_route_length(r), J[RO_MAX_JUNCTIONS];
  if (!(step >= RO_SETOUT_STEP_MIN && step <= RO_SETOUT_STEP_MAX))
    return ro_error_set(err, RO_ERR_INPUT, "step: %g is out of range (allowed [%g, %g] m)", step,
                        RO_SETOUT_STEP_MIN, RO_SETOUT_STEP_MAX), -1;
  if (Lc / step > RO_SETOUT_MAX_ROWS)
    return ro_error_set(err, RO_ERR_INPUT, "step: %g m gives more than %d rows (allowed "
                        ">= %g m)", step, RO_SETOUT_MAX_ROWS, Lc / RO_SETOUT_MAX_ROWS), -1;
  ro_int nj = ro_route_junctions(r, J), j = 0, n = 0;
  long ns = (long)floor(Lc / step + 1e-9);
  for (long i = 0; i <= ns; i++) {
    double s = (double)i * step;
    for (; j < nj && J[j] < s - RO_GEOM_SNAP; j++) put(r, v, J[j], junction_kind(j, nj), rows, max, &n);
    if (j < nj && fabs(J[j] - s) <= RO_GEOM_SNAP) {
      put(r, v, J[j], junction_kind(j, nj), rows, max, &n);
      j++;
    } else if (fabs(s - Lc) > RO_GEOM_SNAP) {
      put(r, v, s, RO_SETOUT_STATION, rows, max, &n);
    }
  }
  for (; j < nj; j++) put(r, v, J[j], junction_kind(j, nj), rows, max, &n);
  if (!(n > 0 && fabs(J[nj - 1] - Lc) <= RO_GEOM_SNAP)) put(r, v, Lc, RO_SETOUT_END, rows, max, &n);
  return n;
}
