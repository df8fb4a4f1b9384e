/* railopt pareto FILE (--param NAME=FROM:TO:STEP | --epsilon Q=FROM:TO:STEP) [-o DIR]
 * [--cold] [--predictor] [--json] [--no-plot] [--format F] [--gnuplot PROGRAM]
 * [--vehicle FILE] [--quiet] (docs/cli.md): a front of optima, each point warm-started
 * from its neighbour, its table and its figure. */
#include "cli.h"

#include <signal.h>
#include <stdio.h>

#include "railopt/alloc.h"
#include "railopt/pareto.h"
#include "railopt/report.h"
#include "railopt/solver.h"

static const char usage[] =
    "usage: railopt pareto FILE (--param NAME=FROM:TO:STEP | --epsilon Q=FROM:TO:STEP)\n"
    "                      [-o DIR] [--cold] [--predictor] [--json] [--no-plot] [--format F]\n"
    "                      [--gnuplot PROGRAM] [--vehicle FILE] [--quiet]\n"
    "\n"
    "Solves the problem at every point of a range, each solve warm-started from the last\n"
    "converged point's optimum, and writes DIR/pareto.csv, DIR/pareto.json and the figure\n"
    "DIR/pareto.{png,svg} (with DIR/plot.gp).  A line per point on stderr.\n"
    "  --param NAME=FROM:TO:STEP  a problem parameter (section.key, as --sensitivity of\n"
    "                       `railopt solve`: vehicle.speed, route.radius, wagon2.KEY, ...)\n"
    "                       at FROM, FROM+STEP, ... up to TO\n"
    "  --epsilon Q=FROM:TO:STEP   the epsilon constraint: the objective minimised subject\n"
    "                       to max |Q| <= eps on the whole route (Q a model output, state\n"
    "                       or geometry field: dh, u_1, ...; replaces the file's bound on\n"
    "                       Q), eps > 0 at FROM, FROM+STEP, ... up to TO\n"
    "  -o, --output DIR     output folder (default out/pareto-<problem name>)\n"
    "  --cold               every point from the problem's starting curve (no warm start)\n"
    "  --predictor          a warm point from the secant through the last two points'\n"
    "                       curves, not its neighbour's curve\n"
    "  --json               print pareto.json on stdout instead of the table\n"
    "  --no-plot            no figure (gnuplot not run)\n"
    CLI_PLOT_HELP CLI_VEHICLE_HELP
    "  --quiet              no line per point\n"
    "Exit status: 0 every point converged and was verified (and the figure drawn), 1 a\n"
    "point failed, 2 bad usage, range or problem, 3 input/output error or gnuplot failed,\n"
    "4 gnuplot not found (the table and plot.gp are written).\n";

static void on_sigint(int sig)
{
  (void)sig;
  ro_solver_request_stop();
}

static const char *point_status(const ro_pareto_point *pt)
{
  const ro_solve_outcome *o = &pt->outcome;
  return pt->error != RO_OK ? "error" : o->converged ? "converged" : ro_solve_status_name(o->status);
}

static void point_done(void *ctx, const ro_pareto *f, int k)
{
  (void)ctx;
  const ro_pareto_point *pt = &f->pt[k];
  const ro_solve_outcome *o = &pt->outcome;
  fprintf(stderr, "pareto: point %d/%d %s = %.10g (%s): %s, %d iterations, objective %.10g, "
          "CVODES %.10g, %.2f s%s%s\n", k + 1, ro_pareto_npoints(&f->spec), f->spec.name,
          pt->value, pt->warm ? "warm" : "cold", point_status(pt), o->iterations,
          o->objective, o->objective_sim, pt->wall_s, pt->error ? ": " : "", pt->message);
}

static void print_table(const ro_pareto *f, const char *dir)
{
  printf("pareto      %s over %d points (%s), %.2f s\n", f->spec.name, f->npoints,
         f->spec.mode == RO_PARETO_EPSILON ? "epsilon bound max |q| <= value" : "parameter",
         f->t_total);
  printf("%5s %16s %-12s %4s %5s %18s %18s %14s %8s\n", "point", "value", "status", "warm",
         "iter", "objective", "objective CVODES", "max |q|", "time/s");
  for (int k = 0; k < f->npoints; k++) {
    const ro_pareto_point *pt = &f->pt[k];
    const ro_solve_outcome *o = &pt->outcome;
    printf("%5d %16.10g %-12s %4s %5d %18.12g %18.12g %14.6g %8.2f\n", k + 1, pt->value,
           point_status(pt), pt->warm ? "yes" : "no", o->iterations, o->objective,
           o->objective_sim, pt->max_abs, pt->wall_s);
    if (pt->error != RO_OK) printf("      error: %s\n", pt->message);
  }
  printf("outputs     %s/{pareto.csv,pareto.json}\n", dir);
}

/* The mode and range of the two options (exactly one given). */
static int parse_range(const char *param, const char *eps, int cold, ro_pareto_spec *s)
{
  if (!param == !eps)
    return cli_usage_error("pareto", "give exactly one of --param NAME=FROM:TO:STEP and "
                           "--epsilon Q=FROM:TO:STEP");
  ro_error err;
  s->mode = param ? RO_PARETO_PARAM : RO_PARETO_EPSILON;
  s->cold = cold;
  if (ro_pareto_spec_parse(param ? param : eps, s, &err) != RO_OK)
    return cli_usage_error("pareto", "--%s %s", param ? "param" : "epsilon", err.msg);
  return CLI_GO;
}

static int all_converged(const ro_pareto *f)
{
  int ok = f->npoints == ro_pareto_npoints(&f->spec);
  for (int k = 0; k < f->npoints; k++) ok &= f->pt[k].outcome.converged;
  return ok;
}

/* The table, the report and the figure of a finished front. */
static int finish(const ro_problem *p, const ro_pareto *f, const char *dir, int json, int plot,
                  const ro_plot_options *o)
{
  ro_error err;
  if (ro_pareto_write(dir, p, f, &err) != RO_OK) return cli_fail(&err);
  if (json) {
    char *txt = ro_pareto_json(p, f);
    if (txt) printf("%s\n", txt);
    ro_free(txt);
  } else {
    print_table(f, dir);
  }
  int rc = all_converged(f) ? CLI_EXIT_OK : CLI_EXIT_FAILED;
  if (!plot) return rc;
  ro_plot_result res;
  ro_status st = ro_plot_pareto(dir, p, f, o, &res, &err);
  int prc = cli_plot_report(json ? stderr : stdout, st, o, &res, &err);
  return rc != CLI_EXIT_OK || prc == CLI_GO ? rc : prc;
}

int cli_cmd_pareto(int argc, char **argv)
{
  const char *pos[8], *param = NULL, *eps = NULL, *out = NULL, *veh = NULL, *fmt = NULL;
  int npos = 0, cold = 0, json = 0, noplot = 0, quiet = 0, pred = 0;
  ro_plot_options o = ro_plot_options_default();
  const cli_opt opts[] = {{"param", 0, &param, NULL}, {"epsilon", 0, &eps, NULL},
                          {"output", 'o', &out, NULL}, {"cold", 0, NULL, &cold},
                          {"json", 0, NULL, &json}, {"no-plot", 0, NULL, &noplot},
                          {"format", 0, &fmt, NULL}, {"gnuplot", 0, &o.gnuplot, NULL},
                          {"vehicle", 0, &veh, NULL}, {"quiet", 0, NULL, &quiet},
                          {"predictor", 0, NULL, &pred}};
  const cli_spec spec = {"pareto", usage, opts, 11, 1, 1};
  int rc = cli_parse(&spec, argc, argv, pos, &npos);
  if (rc != CLI_GO) return rc;
  static ro_pareto_spec s;
  if ((rc = parse_range(param, eps, cold, &s)) != CLI_GO) return rc;
  s.predictor = pred;
  if (cli_plot_format("pareto", fmt, &o) != CLI_GO) return CLI_EXIT_USAGE;
  static ro_problem p;
  if ((rc = cli_load_problem(pos[0], veh, &p)) != CLI_GO) return rc;
  char def[RO_PATH_LEN];
  snprintf(def, sizeof def, "out/pareto-%s", p.name);
  const char *dir = out ? out : def;
  ro_error err;
  int lock = -1;                                  /* held to the end of the process */
  if (ro_outdir_check(dir, &err) != RO_OK || ro_outdir_lock(dir, &lock, &err) != RO_OK)
    return cli_fail(&err);
  static ro_pareto f;
  signal(SIGINT, on_sigint);
  int saved = cli_stdout_divert();
  ro_status st = ro_pareto_run(&p, &s, quiet ? NULL : point_done, NULL, &f, &err);
  cli_stdout_restore(saved);
  signal(SIGINT, SIG_DFL);
  if (st != RO_OK) return cli_fail(&err);
  return finish(&p, &f, dir, json, !noplot, &o);
}
