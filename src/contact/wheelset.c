/* The wheelset on its track (docs/contact.md section 2): the rails placed by the gauge,
 * the roll with which both wheels touch, and the contact quantities of each wheel. */
#include "contact/contact_impl.h"

#include <math.h>

#define PHI_MAX 0.05   /* roll bracket, rad */

/* Height (up) of the inclined rail's point y above the crown origin. */
static double rail_Z(const ro_contact_setup *s, int k, double y)
{
  double f[3];
  ro_profile_eval(&s->rail[k], y, f);
  return y * sin(s->incline) - f[0] * cos(s->incline);
}

double ro_rail_axis(const ro_contact_setup *s, int k)
{
  const ro_profile *r = &s->rail[k];
  /* the top: golden section (the head's height is unimodal in y) */
  const double gr = 0.5 * (sqrt(5.0) - 1);
  double f[3], a = r->lo, b = r->hi;
  while (b - a > 1e-10) {
    double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
    if (rail_Z(s, k, x1) >= rail_Z(s, k, x2)) b = x2;
    else a = x1;
  }
  double ytop = 0.5 * (a + b), ztop = rail_Z(s, k, ytop);
  double lo = r->lo, hi = ytop, target = ztop - s->gauge_depth;
  if (rail_Z(s, k, lo) > target) return NAN;
  while (hi - lo > 1e-12) {
    double mid = 0.5 * (lo + hi);
    if (rail_Z(s, k, mid) < target) lo = mid;
    else hi = mid;
  }
  ro_profile_eval(r, lo, f);
  return 0.5 * s->gauge - (lo * cos(s->incline) + f[0] * sin(s->incline));
}

/* Side k of the setup, seen from outside. */
static ro_side side_of(const ro_contact_setup *s, int k)
{
  ro_side sd = {&s->wheel[k], &s->rail[k], 0.5 * s->flange_back - s->s_back, s->r0,
                ro_rail_axis(s, k), cos(s->incline), sin(s->incline)};
  return sd;
}

/* The roll search of one shift u: the gaps of both sides, either global (cand NULL) or
 * near the candidates cand[2]; the last evaluation's results. */
typedef struct roll_ctx {
  const ro_side *sd;   /* [2] sides */
  double u;            /* shift, mm */
  ro_cands *cand;      /* [2] candidates of the local search, or NULL: global */
  ro_cands full[2];    /* the candidates of the last global search */
  double s[2], g[2];   /* contact coordinates and gaps, left and right */
} roll_ctx;

/* Gap difference left - right at roll phi. */
static double gap_diff(roll_ctx *q, double phi)
{
  for (int k = 0; k < 2; k++) {
    double uk = k ? -q->u : q->u, pk = k ? -phi : phi;
    q->g[k] = q->cand ? ro_side_gap_near(&q->sd[k], uk, pk, &q->cand[k], &q->s[k])
                      : ro_side_gap(&q->sd[k], uk, pk, &q->s[k], &q->full[k]);
  }
  return q->g[0] - q->g[1];
}

/* The root of gap_diff in [a, b] (fa < 0 < fb) by Illinois regula falsi; 0 on success. */
static int illinois(roll_ctx *q, double a, double fa, double b, double fb, double *phi)
{
  int side = 0;
  for (int it = 0; it < 200; it++) {
    double c = (a * fb - b * fa) / (fb - fa), fc = gap_diff(q, c);
    *phi = c;
    if (!isfinite(fc)) return -1;
    if (fabs(fc) < 1e-11 || b - a < 1e-15) return 0;
    if (fc < 0) {
      a = c, fa = fc;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = c, fb = fc;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return 0;
}

/* Roll phi in [-PHI_MAX, PHI_MAX] with equal gaps, bracketed from phi0 outwards (the
 * difference increases with phi); 0 on success. */
static int solve_roll(roll_ctx *q, double phi0, double *phi)
{
  double d = 1e-4, a = fmax(phi0 - d, -PHI_MAX), b = fmin(phi0 + d, PHI_MAX);
  double fa = gap_diff(q, a), fb = gap_diff(q, b);
  while (!(fa < 0 && fb > 0)) {
    d *= 8;
    if (fa >= 0 && a > -PHI_MAX && fb > 0)
      b = a, fb = fa, a = fmax(phi0 - d, -PHI_MAX), fa = gap_diff(q, a);
    else if (fb <= 0 && b < PHI_MAX && fa < 0)
      a = b, fa = fb, b = fmin(phi0 + d, PHI_MAX), fb = gap_diff(q, b);
    else
      return -1;
  }
  return illinois(q, a, fa, b, fb, phi);
}

/* The local search's result at roll phi checked by the global one: 1 when both gaps
 * agree to 1e-9 mm and are equal to 1e-9 mm (q then holds the global results), else 0
 * (q->cand replaced by the global candidates). */
static int verified(roll_ctx *q, double phi)
{
  double g[2] = {q->g[0], q->g[1]};
  ro_cands *near = q->cand;
  q->cand = NULL;
  gap_diff(q, phi);
  q->cand = near;
  int ok = fabs(q->g[0] - g[0]) <= 1e-9 && fabs(q->g[1] - g[1]) <= 1e-9
           && fabs(q->g[0] - q->g[1]) <= 1e-9;
  if (!ok) near[0] = q->full[0], near[1] = q->full[1];
  return ok;
}

/* The roll from the hint's candidates (at most 3 rounds of local search + check); 0 on
 * success, q holding the global results at *phi. */
static int roll_from_hint(roll_ctx *q, const ro_contact_hint *h, double *phi)
{
  ro_cands cand[2] = {h->cand[0], h->cand[1]};
  double phi0 = h->phi;
  q->cand = cand;
  for (int round = 0; round < 3; round++) {
    if (solve_roll(q, phi0, phi)) break;
    if (verified(q, *phi)) return q->cand = NULL, 0;
    phi0 = *phi;
  }
  q->cand = NULL;
  return -1;
}

/* The contact quantities of one side (side frame: shift us, roll ps) at wheel coordinate s. */
static void point_of(const ro_contact_setup *cs, const ro_side *sd, double us, double ps,
                     double s, ro_contact_point *p)
{
  double f[3], g[3];
  ro_profile_eval(sd->w, s, f);
  p->s = s;
  p->r = sd->r0 + f[0];
  p->Y = us + cos(ps) * (sd->b + s) + sin(ps) * p->r;
  p->gamma = atan(-f[1]) + ps;
  p->kw = -f[2] / pow(1 + f[1] * f[1], 1.5);
  /* rail coordinate of the contact: invert Y = Yc + y cd + z sd by Newton */
  double y = (p->Y - sd->Yc) / sd->cd;
  for (int it = 0; it < 30 && !ro_profile_eval(sd->r, y, g); it++)
    y -= (sd->Yc + y * sd->cd + g[0] * sd->sd - p->Y) / (sd->cd + g[1] * sd->sd);
  ro_profile_eval(sd->r, y, g);
  p->y = y;
  p->kr = g[2] / pow(1 + g[1] * g[1], 1.5);
  p->a = p->b = NAN;
  p->c11 = p->c22 = p->c23 = NAN;
  double c[3];
  if (ro_hertz(0.5 / p->r, 0.5 * (p->kw + p->kr), cs->load, cs->E, cs->nu, &p->a, &p->b)
      == RO_OK) {
    ro_kalker(p->a, p->b, cs->nu, c);
    p->c11 = c[0], p->c22 = c[1], p->c23 = c[2];
  }
}

ro_status ro_contact_at_hint(const ro_contact_setup *s, double u, ro_contact_hint *h,
                             ro_contact_row *row, ro_error *err)
{
  ro_side sd[2] = {side_of(s, 0), side_of(s, 1)};
  if (isnan(sd[0].Yc) || isnan(sd[1].Yc))
    return ro_error_set(err, RO_ERR_INPUT, "contact: a rail profile does not reach %g mm "
                        "below its top (gauge_depth)", s->gauge_depth);
  roll_ctx q = {.sd = sd, .u = u};
  double phi = 0;
  if (!(h && h->valid && roll_from_hint(&q, h, &phi) == 0)
      && (solve_roll(&q, 0.0, &phi) || !isfinite(q.g[0])))
    return ro_error_set(err, RO_ERR_NUMERIC, "contact: u = %g mm: no roll in [-%g, %g] rad "
                        "lets both wheels touch their rails", u, PHI_MAX, PHI_MAX);
  if (h) *h = (ro_contact_hint){1, phi, {q.full[0], q.full[1]}};
  row->u = u, row->phi = phi, row->z = -q.g[0];
  point_of(s, &sd[0], u, phi, q.s[0], &row->side[0]);
  point_of(s, &sd[1], -u, -phi, q.s[1], &row->side[1]);
  row->dr = row->side[0].r - row->side[1].r;
  return RO_OK;
}

ro_status ro_contact_at(const ro_contact_setup *s, double u, ro_contact_row *row,
                        ro_error *err)
{
  return ro_contact_at_hint(s, u, NULL, row, err);
}
