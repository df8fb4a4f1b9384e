/* railopt plot DIR [-o FIGDIR] [--format F] [--problem FILE] [--gnuplot PROGRAM] [--ds STEP]
 * (docs/cli.md): figures of a solve folder (the seed's Figs. 6-8, the designer's plan,
 * curvature, cant, cant rate and ramp figures, Ipopt convergence) or
 * of a sweep folder (curvatures of all optima, QF1 ratios) by gnuplot. */
#include "cli.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "railopt/plot.h"

static const char usage[] =
    "usage: railopt plot DIR [-o FIGDIR] [--format png|svg|png,svg] [--problem FILE]\n"
    "                        [--gnuplot PROGRAM] [--ds STEP] [--rtol TOL]\n"
    "\n"
    "Figures by gnuplot (PNG with the pngcairo terminal, or png without cairo, and SVG).\n"
    "DIR a solve folder (summary.json of `railopt solve`): re-simulates the starting curve,\n"
    "the optimum and the parabola of the same length and draws fig6_curves (offsets,\n"
    "curvatures, offsets relative to the parabola; the seed's Fig. 6), fig7_body (car-body\n"
    "lateral displacement y_b and acceleration a_b; Fig. 7), fig8_roll (body roll\n"
    "acceleration; Fig. 8), plan (the optimum in true coordinates: x-y and the offset from\n"
    "the main tangent against chainage), curvature_cant, cant_rate_ramp (against chainage,\n"
    "with the [constraints] bounds on k, h, dh) and convergence (history.csv; its axis\n"
    "names the objective).  DIR a sweep folder (shard.json of\n"
    "`railopt sweep` or `railopt merge`): curvatures (g(x) - x of every optimum) and\n"
    "qf1_ratios.  The data (CSV) and the script plot.gp are written first, atomically.\n"
    "  -o, --output FIGDIR  figure folder (default DIR/plots)\n"
    CLI_PLOT_HELP
    "  --problem FILE       the problem file (default: the \"file\" of summary.json)\n"
    "  --ds STEP            output spacing of the simulations, m (default 0.1)\n"
    "  --rtol TOL           CVODES rtol of the simulations (default 1e-6: figures need no\n"
    "                       more; the QF1 values are those of the solve)\n"
    "Exit status: 0 figures written, 1 a simulation failed, 2 bad input or usage, 3\n"
    "input/output error or gnuplot failed (FIGDIR/gnuplot.log), 4 gnuplot not found (the\n"
    "data and plot.gp are written: run `cd FIGDIR && gnuplot plot.gp` where it is).\n";

static int has_file(const char *dir, const char *name)
{
  char path[1200];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return access(path, R_OK) == 0;
}

int cli_cmd_plot(int argc, char **argv)
{
  const char *pos[8], *fmt = NULL, *ds = NULL, *rtol = NULL;
  int npos = 0;
  ro_plot_options o = ro_plot_options_default();
  const cli_opt opts[] = {{"output", 'o', &o.out_dir, NULL}, {"format", 0, &fmt, NULL},
                          {"problem", 0, &o.problem, NULL}, {"gnuplot", 0, &o.gnuplot, NULL},
                          {"ds", 0, &ds, NULL}, {"rtol", 0, &rtol, NULL}};
  const cli_spec spec = {"plot", usage, opts, 6, 1, 1};
  int rc = cli_parse(&spec, argc, argv, pos, &npos);
  if (rc != CLI_GO) return rc;
  if (cli_plot_format("plot", fmt, &o) != CLI_GO) return CLI_EXIT_USAGE;
  if (ds && cli_number("plot", "ds", ds, (ro_range){0, 10, 1, 0}, &o.ds) != CLI_GO) return CLI_EXIT_USAGE;
  if (rtol && cli_number("plot", "rtol", rtol, (ro_range){1e-12, 1e-3, 0, 0}, &o.rtol) != CLI_GO)
    return CLI_EXIT_USAGE;
  int solve = has_file(pos[0], "summary.json"), sweep = has_file(pos[0], "shard.json");
  if (!solve && !sweep)
    return cli_usage_error("plot", "%s: neither a solve folder (summary.json) nor a sweep folder (shard.json)", pos[0]);
  ro_plot_result res;
  ro_error err;
  ro_status st = solve ? ro_plot_solve_dir(pos[0], &o, &res, &err) : ro_plot_sweep_dir(pos[0], &o, &res, &err);
  if ((rc = cli_plot_report(stdout, st, &o, &res, &err)) != CLI_GO) return rc;
  if (res.sim_failed)
    fprintf(stderr, "railopt plot: %d simulation(s) stopped early, drawn up to there: %s\n",
            res.sim_failed, res.sim_message);
  return res.sim_failed ? CLI_EXIT_FAILED : CLI_EXIT_OK;
}
