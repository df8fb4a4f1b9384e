/* Sizes that the problem's numbers imply, bounded at load (docs/problem-file.md, "Sizes"):
 * the first mesh and the stored trajectory, each refused naming its key before any
 * count is cast to an integer or allocated. */
#include "problem_impl.h"

#include <math.h>

/* Intervals of the first mesh over the route's three pieces. */
static double mesh_intervals(const ro_problem *p)
{
  const ro_route *r = &p->route;
  const double piece[3] = {r->Ls, r->l0, r->La};
  double n = 0.0;
  for (int i = 0; i < 3; i++)
    if (piece[i] > 0.0) n += ro_mesh_piece_intervals(piece[i], &p->mesh);
  return n;
}

/* The key that set the mesh's smallest intervals: h_min when given, else h_max (both
 * absent: the route keys, whose ranges bound the defaults' count; then NULL). */
static const ro_ini_entry *mesh_key(const ro_ini *ini)
{
  const ro_ini_entry *e = ro_ini_find(ini, "collocation", "h_min");
  if (!e) e = ro_ini_find(ini, "collocation", "h_max");
  if (!e) e = ro_ini_find(ini, "collocation", "growth");
  return e;
}

static ro_status check_mesh(ro_pb_reader *rd)
{
  double n = mesh_intervals(rd->p);
  const ro_ini_entry *e = mesh_key(rd->ini);
  if (n <= RO_MESH_MAX_INTERVALS || !e) return RO_OK;
  return ro_ini_error(rd->ini, e, rd->err,
                      "%s: the first mesh over the %g m route would need %.3g intervals "
                      "(allowed at most %d)", e->value, ro_route_length(&rd->p->route), n,
                      RO_MESH_MAX_INTERVALS);
}

static ro_status check_trajectory(ro_pb_reader *rd)
{
  const ro_ini_entry *e = ro_ini_find(rd->ini, "simulation", "ds_out");
  double ds = rd->p->sim.ds_out, L = ro_route_length(&rd->p->route);
  if (!(ds > 0.0) || !e || L / ds <= RO_SIM_MAX_ROWS) return RO_OK;
  /* a lower bound: s, jerk and the geometry per row; the states and outputs add more */
  double gb = L / ds * (2.0 * sizeof(double) + sizeof(ro_geom)) / 1e9;
  return ro_ini_error(rd->ini, e, rd->err,
                      "%s m over the %g m route would need %.3g trajectory rows, more than "
                      "%.3g GB (allowed at most %d rows, i.e. ds_out >= %.3g m here; 0: none)",
                      e->value, L, L / ds, gb, RO_SIM_MAX_ROWS, L / RO_SIM_MAX_ROWS);
}

ro_status ro_pb_check_sizes(ro_pb_reader *rd)
{
  ro_status st = check_mesh(rd);
  if (st == RO_OK) st = check_trajectory(rd);
  return st;
}
