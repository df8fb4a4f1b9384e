/* railopt setout FILE|DIR [--step STEP] [--csv|--json] [--problem FILE] (docs/cli.md):
 * the setting-out table of a problem's curve or of a solve folder's optimum. */
#include "cli.h"

#include <stdio.h>

#include "railopt/report.h"
#include "railopt/setout.h"

static const char usage[] =
    "usage: railopt setout FILE|DIR [--step STEP] [--csv|--json] [--problem FILE]\n"
    "                              [-o OUT]\n"
    "\n"
    "Setting-out table of a route in true plane coordinates (x along the main tangent from\n"
    "chainage 0, y towards the curve's centre; docs/setout.md): chainage, x, y, heading,\n"
    "curvature, radius, cant, cant rate (at the problem's speed), ramp gradient and offset\n"
    "from the main tangent at every STEP and at the start (TS) and end (SC) of the\n"
    "transition, then the arc's centre, shift and new tangent point.\n"
    "FILE a problem file: its curve as given (the starting curve of the polynomial family).\n"
    "DIR a solve folder (summary.json of `railopt solve`): the optimum's coefficients.\n"
    "  --step STEP         station spacing, m (default 5; allowed [0.01, 1000])\n"
    "  --csv               CSV (a '#' line with the arc, a header, one line per row)\n"
    "  --json              JSON (route, arc, rows)\n"
    "  --problem FILE      DIR only: the problem file (default: the \"file\" of summary.json)\n"
    "  -o, --output OUT    write OUT atomically, creating its folder (default: standard output)\n"
    "Exit status: 0 ok, 2 bad input or usage, 3 input/output error.\n";

int cli_cmd_setout(int argc, char **argv)
{
  const char *step_text = NULL, *problem = NULL, *out = NULL, *pos[1];
  int csv = 0, json = 0, npos;
  const cli_opt opts[] = {{"step", 0, &step_text, NULL}, {"csv", 0, NULL, &csv},
                          {"json", 0, NULL, &json}, {"problem", 0, &problem, NULL},
                          {"output", 'o', &out, NULL}};
  const cli_spec spec = {"setout", usage, opts, 5, 1, 1};
  int rc = cli_parse(&spec, argc, argv, pos, &npos);
  if (rc != CLI_GO) return rc;
  if (csv && json) return cli_usage_error("setout", "--csv and --json: give one of them");
  double step = 5.0;
  ro_range r = {RO_SETOUT_STEP_MIN, RO_SETOUT_STEP_MAX, 0, 0};
  if (step_text && (rc = cli_number("setout", "step", step_text, r, &step)) != CLI_GO) return rc;
  ro_problem p;
  char label[700];
  if ((rc = cli_load_route("setout", pos[0], problem, &p, label, sizeof label)) != CLI_GO)
    return rc;
  ro_error err;
  FILE *fp;
  ro_afile *af;
  if (cli_output_open(out, &fp, &af, &err) != RO_OK) return cli_fail(&err);
  ro_setout_format f = csv ? RO_SETOUT_CSV : json ? RO_SETOUT_JSON : RO_SETOUT_TEXT;
  if (ro_setout_write(fp, &p.route, p.v, step, f, label, &err) != RO_OK) {
    ro_afile_abort(af);
    return cli_fail(&err);
  }
  if (cli_output_close(fp, af, &err) != RO_OK) return cli_fail(&err);
  return CLI_EXIT_OK;
}
