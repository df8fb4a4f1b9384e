/* Pieces shared by the shooting and refinement benchmarks (shootkit.h). */
#include "shootkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

double bk_cpu_now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

const run *bk_solve(const ro_problem *p, const char *label)
{
  static run r;
  memset(&r, 0, sizeof r);
  r.label = label, r.J = r.t_reach = NAN;
  ro_design_result d;
  ro_error err;
  double c0 = bk_cpu_now();
  if (ro_design_solve(p, NULL, NULL, NULL, &d, &err) != RO_OK) {
    fprintf(stderr, "%s\n", err.msg);
    snprintf(r.status, sizeof r.status, "error");
    ro_design_result_clear(&d);
    return &r;
  }
  r.cpu = bk_cpu_now() - c0;
  r.ok = 1, r.converged = d.converged, r.iters = d.info.iterations, r.sims = d.n_sim;
  r.wall = d.t_total, r.J = d.objective_sim;
  snprintf(r.status, sizeof r.status, "%s", d.converged ? "converged" : ro_solve_status_name(d.info.status));
  r.nhist = 1, r.t_hist[0] = r.wall, r.J_hist[0] = r.J;  /* known only at the end */
  ro_design_result_clear(&d);
  return &r;
}

/* History CSV and the first time the objective is within reach_rel of Jc: the time
 * before the optimizer started plus the iterate's wall time in it. */
static double history(const char *dir, const ro_problem *p, const char *tag,
                      const ro_design_result *d, double Jc, double reach_rel, run *r)
{
  char path[1024];
  snprintf(path, sizeof path, "%s/history_%s_%s.csv", dir, p->name, tag);
  FILE *fp = fopen(path, "w");
  double t_before = d->t_total - d->t_verify - d->info.t_total, reach = NAN;
  if (fp) fprintf(fp, "iter,objective,wall_s\n");
  for (int k = 0; k < d->info.nhist; k++) {
    const ro_iter *it = &d->info.hist[k];
    double t = t_before + it->wall_s;
    if (fp) fprintf(fp, "%d,%.12g,%.4f\n", it->iter, it->obj, t);
    r->t_hist[r->nhist] = t, r->J_hist[r->nhist++] = it->obj;
    if (isnan(reach) && it->obj <= Jc * (1 + reach_rel)) reach = t;
  }
  if (fp) fclose(fp);
  return reach;
}

const run *bk_shoot(const ro_problem *p, ro_shoot_options o, const char *label,
                    const char *dir, double Jc, double reach)
{
  static run r;
  memset(&r, 0, sizeof r);
  r.label = label, r.J = r.t_reach = NAN;
  ro_design_result d;
  ro_error err;
  double c0 = bk_cpu_now();
  if (ro_shoot_solve(p, &o, NULL, NULL, &d, &err) != RO_OK) {
    fprintf(stderr, "%s\n", err.msg);
    snprintf(r.status, sizeof r.status, "error");
    ro_design_result_clear(&d);
    return &r;
  }
  r.cpu = bk_cpu_now() - c0;
  r.ok = 1, r.converged = d.converged, r.iters = d.info.iterations;
  r.sims = d.n_sim, r.sens = d.n_sim_sens, r.wall = d.t_total, r.J = d.objective_sim;
  snprintf(r.status, sizeof r.status, "%s", d.converged ? "converged" : ro_solve_status_name(d.info.status));
  r.t_reach = history(dir, p, label, &d, Jc, reach, &r);
  ro_design_result_clear(&d);
  return &r;
}

run *bk_copy(const run *r)
{
  run *c = malloc(sizeof *c);
  if (c) *c = *r;
  return c;
}

double bk_reach(const run *r, double J, double rel)
{
  for (int i = 0; i < r->nhist; i++)
    if (r->J_hist[i] <= J * (1 + rel)) return r->t_hist[i];
  return NAN;
}
