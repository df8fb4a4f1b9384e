/* railopt geometry FILE [--ds STEP] [-o OUT.csv] [--summary] (docs/cli.md). */
#include "cli.h"

#include "railopt/problem.h"
#include "railopt/report.h"

static const char usage[] =
    "usage: railopt geometry FILE [--ds STEP] [-o OUT.csv] [--summary]\n"
    "\n"
    "The route geometry of problem FILE (with its starting curve) along s as CSV.\n"
    "  --ds STEP             sample spacing, m (default 0.5; allowed (0, 100])\n"
    "  -o, --output OUT.csv  write OUT.csv atomically, creating its folder\n"
    "                        (default: standard output)\n"
    "  --summary             print a summary of the problem instead of the CSV\n"
    "\n"
    "Columns: s (m), piece (0 straight, 1 transition, 2 arc), k (1/m), dk (1/m^2),\n"
    "ddk (1/m^3), psi (rad), y (m), h (m), dh (-), phi (rad), dphi (rad/m), ddphi (rad/m^2).\n"
    "Rows: s = 0, STEP, 2 STEP, ..., Lc; at each junction two rows at the same s: the\n"
    "limit from the left, then from the right.\n"
    "Exit status: 0 ok, 2 bad input or usage, 3 input/output error.\n";

int cli_cmd_geometry(int argc, char **argv)
{
  const char *ds_text = NULL, *out = NULL, *pos[1];
  int summary = 0, npos;
  const cli_opt opts[] = {{"ds", 0, &ds_text, NULL}, {"output", 'o', &out, NULL},
                          {"summary", 0, NULL, &summary}};
  const cli_spec spec = {"geometry", usage, opts, 3, 1, 1};
  int rc = cli_parse(&spec, argc, argv, pos, &npos);
  if (rc != CLI_GO) return rc;
  double ds = 0.5;
  if (ds_text && (rc = cli_number("geometry", "ds", ds_text, ro_range_left_open(0, 100), &ds))
                     != CLI_GO)
    return rc;
  ro_problem p;
  ro_error err;
  if (ro_problem_load(pos[0], &p, &err) != RO_OK) return cli_fail(&err);
  FILE *fp;
  ro_afile *af;
  if (cli_output_open(out, &fp, &af, &err) != RO_OK) return cli_fail(&err);
  ro_status st = RO_OK;
  if (summary) ro_problem_write_summary(fp, &p);
  else st = ro_route_write_csv(fp, &p.route, ds, &err);
  if (st != RO_OK) {
    ro_afile_abort(af);
    return cli_fail(&err);
  }
  if (cli_output_close(fp, af, &err) != RO_OK) return cli_fail(&err);
  return CLI_EXIT_OK;
}
