/* The UIC60 (60E1) rail head, analytic from its arcs (docs/contact.md section 1.2): the
 * radii R300 / R80 / R13 of PROFILES.md section 2 [derived], the junctions from the
 * CONTACT benchmark point file [derived]: R300 crown for |y| <= 10.5 (sin t1 = 0.035),
 * R80 to |y| = 25.988 (sin t2 = 0.2286), R13 to the flank, flanks 1:20 from the vertical.
 * y lateral from the rail's axis, z depth below the crown top, both mm; upright rail. */
#include "contact/contact_impl.h"

#include <math.h>

#define UIC_S1 0.035        /* sine of the R300/R80 junction angle */
#define UIC_S2 0.2286       /* sine of the R80/R13 junction angle */
#define UIC_FLANK 20.0      /* flank slope dz/dy: 1:20 from the vertical */
#define UIC_DEPTH 40.0      /* depth to which the head is modelled, mm */

/* Centres (y, z) of the three arcs, and the start of the flank. */
typedef struct uic_geom {
  double y80, z80, y13, z13, yf, zf;
} uic_geom;

static uic_geom uic(void)
{
  uic_geom g;
  g.y80 = 220.0 * UIC_S1;
  g.z80 = 300.0 - 220.0 * sqrt(1 - UIC_S1 * UIC_S1);
  g.y13 = g.y80 + 67.0 * UIC_S2;
  g.z13 = g.z80 - 67.0 * sqrt(1 - UIC_S2 * UIC_S2);
  double s3 = UIC_FLANK / sqrt(1 + UIC_FLANK * UIC_FLANK);
  g.yf = g.y13 + 13.0 * s3;
  g.zf = g.z13 - 13.0 * sqrt(1 - s3 * s3);
  return g;
}

/* z = zc - sqrt(R^2 - (t - yc)^2): a convex arc of centre (yc, zc), and derivatives. */
static void arc(double yc, double zc, double R, double t, double f[3])
{
  double w = t - yc, q = sqrt(fmax(R * R - w * w, 1e-300));
  f[0] = zc - q;
  f[1] = w / q;
  f[2] = R * R / (q * q * q);
}

void ro_uic60_eval(double y, double f[3])
{
  uic_geom g = uic();
  double t = fabs(y), sg = y < 0 ? -1.0 : 1.0;
  if (t <= 300.0 * UIC_S1) arc(0.0, 300.0, 300.0, t, f);
  else if (t <= g.y80 + 80.0 * UIC_S2) arc(g.y80, g.z80, 80.0, t, f);
  else if (t <= g.yf) arc(g.y13, g.z13, 13.0, t, f);
  else f[0] = g.zf + UIC_FLANK * (t - g.yf), f[1] = UIC_FLANK, f[2] = 0;
  f[1] *= sg;
}

void ro_profile_uic60(ro_profile *p)
{
  uic_geom g = uic();
  double h = g.yf + (UIC_DEPTH - g.zf) / UIC_FLANK;
  *p = (ro_profile){.kind = RO_PROFILE_UIC60, .lo = -h, .hi = h};
}
