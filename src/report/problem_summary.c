/* A problem file summarised for people (report.h, ro_problem_write_summary;
 * `railopt geometry --summary`). */
#include "railopt/report.h"

#include <math.h>

/* Intervals on which the peak cant rate is sampled over the transition. */
#define RAMP_SAMPLES 2000

static void summary_curve(FILE *fp, const ro_problem *p)
{
  const ro_curve *c = &p->route.curve;
  static const char *const init[] = {"standard", "parabola", "coefficients"};
  fprintf(fp, "curve       %s", ro_family_name(c->family));
  if (c->family == RO_FAM_POLY) fprintf(fp, " of degree %d, initial = %s", c->degree,
                                        init[p->initial]);
  else if (c->family == RO_FAM_STANDARD) fprintf(fp, " of degree %d", c->degree);
  else if (c->family == RO_FAM_SPLINE) fprintf(fp, " on %d knots, initial = parabola",
                                               (int)c->nknot);
  fprintf(fp, "\n");
  if (c->family == RO_FAM_SPLINE) {
    fprintf(fp, "            knots (fractions of l0)");
    for (ro_int j = 0; j < c->nknot; j++) fprintf(fp, " %.10g", c->knot[j]);
    fprintf(fp, "\n");
  }
  for (ro_int i = c->ncoef - 1; i >= 0; i--) {
    char name[16];
    fprintf(fp, "            %-3s = %.10g\n", ro_curve_coef_name(c, i, name, sizeof name), c->A[i]);
  }
  for (ro_int i = 0; i < p->nbc; i++) {
    char name[32];
    fprintf(fp, "boundary    %s = %.10g\n", ro_bc_cond_name(&p->bc[i], name, sizeof name),
            p->bc[i].value);
  }
}

/* Peak of |dh/ds| over the transition, sampled at RAMP_SAMPLES intervals. */
static double peak_ramp(const ro_route *r)
{
  double peak = 0.0;
  for (int i = 0; i <= RAMP_SAMPLES; i++) {
    ro_geom g;
    ro_route_eval(r, r->Ls + r->l0 * i / RAMP_SAMPLES, i == RAMP_SAMPLES ? -1 : 1, &g);
    if (fabs(g.dh) > peak) peak = fabs(g.dh);
  }
  return peak;
}

static void summary_route(FILE *fp, const ro_problem *p)
{
  const ro_route *r = &p->route;
  fprintf(fp, "route       straight %g m + transition %.4f m + arc %g m = %.4f m\n", r->Ls,
          r->l0, r->La, ro_route_length(r));
  if (p->length_free) /* docs/problem-file.md, "Free length" */
    fprintf(fp, "length      free in [%g, %g] m, the transition above its start; length cost "
            "%g per m; arc %g m + (length_max - l0)", p->l0_min, p->l0_max, p->length_cost,
            p->arc_min);
  else fprintf(fp, "length      %s", p->length_from_rule ? "rule" : "given");
  if (p->l0_rule > 0) fprintf(fp, ", rule c H v / f_adm = %.4f m (f_adm %g m/s)", p->l0_rule,
                              p->f_adm);
  if (p->l0_printed > 0) fprintf(fp, ", printed %.2f m%s", p->l0_printed,
                                 ro_problem_l0_flagged(p) ? "  FLAGGED: differs from the rule" : "");
  fprintf(fp, "\narc         R %g m, cant H %g m, rail spacing 2 b0 %g m\n", r->R, r->H,
          2 * r->b0);
}

/* The vehicle and a_unb lines: one of each per scenario with [scenario NAME] sections. */
static void summary_vehicles(FILE *fp, const ro_problem *p)
{
  for (ro_int i = 0; i < p->nscen; i++) {
    const ro_scenario *c = &p->scen[i];
    fprintf(fp, "scenario    %s: %s at v %g m/s, %s, weight %g, parameters %s\n", c->name,
            c->model, c->v, c->role == RO_ROLE_OBJECTIVE ? "objective" : "constraint",
            c->weight, c->vehicle_file[0] ? c->vehicle_file : "(model defaults)");
    fprintf(fp, "a_unb       %s: v^2/R - g H/(2 b0) = %.4f m/s^2\n", c->name,
            ro_problem_a_unb_at(p, c->v));
  }
  if (p->nscen) {
    fprintf(fp, "design v    %g m/s, the highest: the length rule and cant_rate\n", p->v);
    return;
  }
  fprintf(fp, "vehicle     %s at v %g m/s, parameters %s\n", p->model, p->v,
          p->vehicle_file[0] ? p->vehicle_file : "(model defaults)");
  fprintf(fp, "a_unb       v^2/R - g H/(2 b0) = %.4f m/s^2\n", ro_problem_a_unb(p));
}

void ro_problem_write_summary(FILE *fp, const ro_problem *p)
{
  const ro_route *r = &p->route;
  ro_geom g;
  ro_route_eval(r, r->Ls + r->l0, -1, &g);
  fprintf(fp, "problem     %s (%s)", p->name, p->path);
  if (p->case_number) fprintf(fp, ", seed case %d", p->case_number);
  fprintf(fp, "\n");
  summary_route(fp, p);
  summary_vehicles(fp, p);
  summary_curve(fp, p);
  fprintf(fp, "end         k(l0) R = %.10g, peak cant rate v |dh/ds| = %.6f m/s\n", g.k * r->R,
          p->v * peak_ramp(r));
  char text[1024];
  fprintf(fp, "objective   %s; %d path bounds\n",
          ro_objective_describe(&p->objective, text, sizeof text), (int)p->nbounds);
  fprintf(fp, "output      %s\n", p->output_dir);
}
