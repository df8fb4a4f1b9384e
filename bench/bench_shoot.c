/* Benchmark of shooting against collocation (docs/shooting.md section 8):
 *   bench_shoot [--quick] [--mesh] [--out DIR] [CASE.ini ...]
 * For every problem (default: the seed's cases 2, 4 and 14) it runs `solve`
 * (ro_design_solve), gradient shooting (sensitivities outside and inside the error
 * test) and Nelder-Mead shooting in one process, and prints for each: status,
 * iterations, simulations, wall and CPU time, the final objective by CVODES at
 * verify_rtol; for the shooting runs the time at which they first reach the collocation
 * optimum's CVODES objective within 1e-5 relative (or how far above or below it they
 * end) and the ratio of that time to the collocation's.  --mesh adds collocation on the
 * mesh halved and quartered.  A last table gives, for every run, how far its objective
 * ends above the best one found and when it first came within 1e-5 of it.  The history
 * of every shooting run (objective of each accepted iterate against wall time) goes to
 * DIR/history_<problem>_<method>.csv (DIR default bench_shoot_out).  --quick: shooting
 * at rtol 1e-6 (a faster, less accurate run of the same code). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "railopt/pipeline.h"
#include "railopt/problem.h"
#include "railopt/shoot.h"
#include "shootkit.h"

#define REACH_RTOL 1e-5  /* "equal QF1": within 1e-5 relative (brief, issue 5) */

static void row(const char *name, const run *r, double Jc, double t_solve)
{
  char reach[96] = "";
  if (t_solve > 0 && isfinite(r->t_reach))
    snprintf(reach, sizeof reach, "%.2f s, %.1fx solve", r->t_reach, r->t_reach / t_solve);
  else if (t_solve > 0)
    snprintf(reach, sizeof reach, "never: ends %+.2e relative", r->J / Jc - 1);
  printf("| %s | %s | %s | %d | %ld | %ld | %.2f | %.2f | %.10f | %+.2e | %s |\n", name, r->label,
         r->status, r->iters, r->sims, r->sens, r->wall, r->cpu, r->J, r->J / Jc - 1,
         t_solve > 0 ? reach : "-");
  fflush(stdout);
}

/* When a run first came within REACH_RTOL of the best objective of all runs. */
static void best_table(const char *name, run *const *rs, int n)
{
  double best = HUGE_VAL;
  for (int k = 0; k < n; k++)
    if (rs[k]->ok) best = fmin(best, rs[k]->J);
  for (int k = 0; k < n; k++) {
    const run *r = rs[k];
    double t = bk_reach(r, best, REACH_RTOL);
    char reach[64] = "never";
    if (isfinite(t)) snprintf(reach, sizeof reach, "%.2f s", t);
    printf("| %s | %s | %.10f | %+.2e | %s | %.2f |\n", name, r->label, r->J, r->J / best - 1,
           reach, r->wall);
  }
}

static void bench_problem(const char *file, int quick, int mesh, const char *dir)
{
  static ro_problem p, q;
  ro_error err;
  if (ro_problem_load(file, &p, &err) != RO_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return;
  }
  p.solver.progress = 0;
  run *rs[8];
  int n = 0;
  rs[n++] = bk_copy(bk_solve(&p, "collocation"));
  const run *c = rs[0];
  row(p.name, c, c->J, 0);
  ro_shoot_options o = ro_shoot_options_default();
  if (quick) o.rtol = 1e-6;
  rs[n++] = bk_copy(bk_shoot(&p, o, "gradient", dir, c->J, REACH_RTOL));
  o.sens_errcon = 1;
  rs[n++] = bk_copy(bk_shoot(&p, o, "gradient-errcon", dir, c->J, REACH_RTOL));
  o.sens_errcon = 0;
  o.method = RO_SHOOT_NELDER_MEAD;
  rs[n++] = bk_copy(bk_shoot(&p, o, "nelder-mead", dir, c->J, REACH_RTOL));
  for (int k = 1; k < n; k++) row(p.name, rs[k], c->J, c->wall);
  static const char *const lab[] = {"collocation h/2", "collocation h/4"};
  for (int k = 0; mesh && k < 2; k++) {
    q = p;
    q.mesh.h_max = p.mesh.h_max * (k ? 0.25 : 0.5), q.mesh.h_min = p.mesh.h_min * (k ? 0.25 : 0.5);
    rs[n] = bk_copy(bk_solve(&q, lab[k]));
    row(p.name, rs[n], c->J, 0);
    n++;
  }
  printf("\n| problem | run | objective | above the best | within 1e-5 of the best at | "
         "wall s |\n| --- | --- | --- | --- | --- | --- |\n");
  best_table(p.name, rs, n);
  printf("\n");
  for (int k = 0; k < n; k++) free(rs[k]);
}

static void table_head(void)
{
  printf("| problem | method | status | iterations | simulations | with sensitivities | wall s | "
         "CPU s | objective (CVODES, verify_rtol) | vs collocation | reaches collocation's "
         "objective (1e-5 rel.) |\n");
  printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
}

int main(int argc, char **argv)
{
  const char *files[16], *dir = "bench_shoot_out";
  int nf = 0, quick = 0, mesh = 0;
  for (int k = 1; k < argc; k++) {
    if (strcmp(argv[k], "--quick") == 0) quick = 1;
    else if (strcmp(argv[k], "--mesh") == 0) mesh = 1;
    else if (strcmp(argv[k], "--out") == 0 && k + 1 < argc) dir = argv[++k];
    else if (nf < 16) files[nf++] = argv[k];
  }
  if (nf == 0) {
    files[nf++] = "problems/zboinski2021/case02.ini";
    files[nf++] = "problems/zboinski2021/case04.ini";
    files[nf++] = "problems/zboinski2021/case14.ini";
  }
  mkdir(dir, 0755);
  for (int k = 0; k < nf; k++) {
    table_head();
    bench_problem(files[k], quick, mesh, dir);
  }
  return 0;
}
