/* railopt solve FILE --multistart N [--seed S] (docs/cli.md; docs/collocation.md section
 * 16): the starts one after the other, a line per start on stderr, the best optimum
 * written as a normal solve, the table of starts and their distinct local optima. */
#include "cli.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>

#include "railopt/alloc.h"
#include "railopt/pipeline.h"
#include "railopt/report.h"
#include "railopt/solver.h"

static void on_sigint(int sig)
{
  (void)sig;
  ro_solver_request_stop();
}

/* After each start: one line on stderr. */
static void start_done(void *ctx, const ro_multistart *ms, int k)
{
  (void)ctx;
  const ro_multistart_start *s = &ms->start[k];
  const ro_solve_outcome *o = &s->outcome;
  fprintf(stderr, "multistart: start %d (%s): %s, %d iterations, objective %.10g, %.2f s%s%s\n",
          k + 1, s->kind_name, o->converged ? "converged"
          : ro_solve_status_name(o->status), o->iterations, o->objective, s->wall_s,
          s->error != RO_OK ? ": " : "", s->message);
}

static void print_table(const ro_multistart *ms)
{
  printf("\nmultistart  %d starts (seed %llu): %d distinct local optima among the converged "
         "ones\n", ms->nstarts, ms->seed, ms->nclusters);
  printf("            same optimum: objectives within %g relative and coefficients within "
         "%g x max(1, max|A|)\n", RO_MULTISTART_OBJ_RTOL, RO_MULTISTART_COEF_RTOL);
  printf("%5s %-9s %-14s %5s %18s %18s %7s %8s\n", "start", "kind", "status", "iter",
         "QF1", "QF1 re-simulated", "cluster", "time/s");
  for (int k = 0; k < ms->nstarts; k++) {
    const ro_multistart_start *s = &ms->start[k];
    const ro_solve_outcome *o = &s->outcome;
    printf("%5d %-9s %-14s %5d %18.12g %18.12g", k + 1, s->kind_name,
           o->converged ? "converged" : ro_solve_status_name(o->status), o->iterations,
           o->objective, o->qf1_sim);
    if (s->cluster) printf(" %7d", s->cluster);
    else printf(" %7s", "-");
    printf(" %8.2f%s\n", s->wall_s, k == ms->best ? "  best" : "");
    if (s->error != RO_OK) printf("      error: %s\n", s->message);
  }
  printf("            total %.2f s\n", ms->t_total);
}

static ro_status write_all(const char *dir, const ro_problem *p, const ro_multistart *ms,
                           ro_error *err)
{
  ro_status st = ro_design_write_files(dir, &ms->result, err); /* summary.json last */
  if (st == RO_OK && ms->result.warm) st = ro_warm_start_write(dir, ms->result.warm, err);
  if (st == RO_OK) st = ro_multistart_write_summary(dir, p, ms, err);
  return st;
}

int cli_solve_multistart(const ro_problem *p, const char *dir, int nstarts,
                         unsigned long long seed, int json, int quiet)
{
  static ro_multistart ms;
  ro_error err;
  signal(SIGINT, on_sigint);
  int saved = cli_stdout_divert();
  ro_status st = ro_design_multistart(p, nstarts, seed, NULL, NULL, quiet ? NULL : start_done,
                                      NULL, &ms, &err);
  cli_stdout_restore(saved);
  signal(SIGINT, SIG_DFL);
  if (st != RO_OK) {
    ro_multistart_clear(&ms);
    return cli_fail(&err);
  }
  ro_status wst = write_all(dir, p, &ms, &err);
  if (json) {
    char *txt = ro_multistart_json(p, &ms);
    if (txt) printf("%s\n", txt);
    ro_free(txt);
  } else {
    cli_solve_print_report(p, &ms.result);
    printf("outputs     %s/{summary.json,solution.csv,simulation.csv,history.csv}\n", dir);
    print_table(&ms);
  }
  int ok = ms.best >= 0 && ms.result.converged && ms.result.sim_opt.ok;
  ro_multistart_clear(&ms);
  if (wst != RO_OK) return cli_fail(&err);
  return ok ? CLI_EXIT_OK : CLI_EXIT_FAILED;
}
