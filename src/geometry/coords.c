/* True plane coordinates of the centre line: x = int cos Psi, y = int sin Psi over the arc
 * length, by composite Gauss-Legendre quadrature on the transition and in closed form on
 * the straight and the arc (docs/geometry.md section 10). */
#include "geometry/geometry_impl.h"

#include <math.h>

/* Gauss-Legendre nodes t[0..m) on [-1, 1] and weights w by Newton's method on P_m
 * (three-term recurrence), m <= RO_XY_NODES; symmetric pairs are set together. */
static void gauss_legendre(int m, double *t, double *w)
{
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < (m + 1) / 2; i++) {
    double z = cos(pi * (i + 0.75) / (m + 0.5)), dp = 1.0, dz = 1.0;
    for (int it = 0; it < 100 && fabs(dz) > 1e-16; it++) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= m; k++) {
        double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1, p1 = p2;
      }
      dp = m * (z * p1 - p0) / (z * z - 1.0); /* P_m'(z) */
      dz = p1 / dp;
      z -= dz;
    }
    t[i] = -z, t[m - 1 - i] = z;
    w[i] = w[m - 1 - i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

/* int_a^b (cos Psi, sin Psi) dl on one smooth interval of the transition, added to
 * *x, *y: panels of at most RO_XY_PANEL m and 0.1 R, RO_XY_NODES nodes each. */
static void transition_xy(const ro_route *r, double a, double b, double *x, double *y)
{
  double t[RO_XY_NODES], w[RO_XY_NODES];
  gauss_legendre(RO_XY_NODES, t, w);
  double hmax = fmin(RO_XY_PANEL, 0.1 * r->R);
  long np = (long)ceil((b - a) / hmax);
  double h = (b - a) / (double)(np > 0 ? np : 1), sx = 0.0, sy = 0.0;
  for (long p = 0; p < np; p++) {
    double c = a + (p + 0.5) * h;
    for (int q = 0; q < RO_XY_NODES; q++) {
      ro_geom g;
      ro_route_eval(r, c + 0.5 * h * t[q], +1, &g);
      sx += w[q] * cos(g.psi), sy += w[q] * sin(g.psi);
    }
  }
  *x += 0.5 * h * sx, *y += 0.5 * h * sy;
}

/* Coordinates at s <= Le: the straight exactly, the transition from Ls split at its
 * interior junctions (Helmert joint). */
static void up_to(const ro_route *r, double s, double *x, double *y)
{
  double J[RO_MAX_JUNCTIONS];
  ro_int nj = ro_route_junctions(r, J);
  *x = fmin(s, r->Ls), *y = 0.0;
  double a = r->Ls;
  for (ro_int j = 1; j < nj && a < s; j++) { /* J[nj - 1] is Le */
    double b = fmin(s, J[j]);
    transition_xy(r, a, b, x, y);
    a = b;
  }
}

void ro_route_point(const ro_route *r, double s, ro_point *pt)
{
  double Le = r->Ls + r->l0;
  ro_geom g;
  ro_route_eval(r, s, +1, &g);
  pt->psi = g.psi;
  pt->y_small = g.y;
  if (s <= Le) {
    up_to(r, s, &pt->x, &pt->y);
    return;
  }
  ro_geom e;
  ro_route_eval(r, Le, -1, &e);
  up_to(r, Le, &pt->x, &pt->y);
  /* arc: chord 2 R sin(d/2R) in the direction Psi_e + d/2R (exact) */
  double d = s - Le, c = 2.0 * r->R * sin(d / (2.0 * r->R)), mid = e.psi + d / (2.0 * r->R);
  pt->x += c * cos(mid), pt->y += c * sin(mid);
}

double ro_geom_graph_curvature(const ro_geom *g)
{
  double q = 1.0 + g->psi * g->psi;
  return g->k / (q * sqrt(q)); /* y''/(1 + y'^2)^(3/2), y' = Psi, y'' = k */
}
