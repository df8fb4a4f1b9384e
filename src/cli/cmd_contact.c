/* railopt contact [FILE] [--csv] [--step MM] [--plot [DIR]] (docs/cli.md, docs/contact.md
 * section 6). */
#include "cli.h"

#include "railopt/contact.h"
#include "railopt/plot.h"

/* Figure folder of `--plot` without DIR. */
#define CONTACT_PLOT_DIR "contact-plots"

static const char usage[] =
    "usage: railopt contact [FILE] [--csv] [--step MM] [--plot [DIR]] [--format F]\n"
    "                       [--gnuplot PROGRAM]\n"
    "\n"
    "Rigid 2-D wheel-rail contact tables against the wheelset's lateral shift u, and the\n"
    "equivalent conicity at amplitudes 1..6 mm (docs/contact.md).  FILE is a contact\n"
    "file (INI, section [contact]); without it: S1002 on UIC60 inclined 1:40.\n"
    "  --step MM   grid step of u, mm (default 0.05; allowed (0, umax])\n"
    "  --csv       print the whole table as CSV instead of the summary\n"
    "  --plot [DIR]  also draw contact_geometry, contact_patch and conicity by gnuplot\n"
    "              into DIR (default " CONTACT_PLOT_DIR "), beside their data contact.csv,\n"
    "              conicity.csv and the script plot.gp (the word after --plot is DIR\n"
    "              unless it starts with '-': give FILE before --plot)\n"
    CLI_PLOT_HELP
    "\n"
    "Exit status: 0 ok, 1 contact search failed, 2 bad input or usage, 3 input/output error\n"
    "or gnuplot failed (DIR/gnuplot.log), 4 gnuplot not found (the data and plot.gp are\n"
    "written: run `cd DIR && gnuplot plot.gp` where it is).\n";

/* The figures of table t; the list goes to stderr when stdout holds the CSV. */
static int plot(const char *file, const ro_contact_table *t, ro_plot_options *o, int csv)
{
  char title[160];
  snprintf(title, sizeof title, "%s", file ? file : "S1002 on UIC60 1:40");
  ro_plot_result res;
  ro_error err;
  ro_error_clear(&err);
  ro_status st = ro_plot_contact(title, t, o, &res, &err);
  int rc = cli_plot_report(csv ? stderr : stdout, st, o, &res, &err);
  return rc == CLI_GO ? CLI_EXIT_OK : rc;
}

int cli_cmd_contact(int argc, char **argv)
{
  const char *step_text = NULL, *pos[1] = {NULL}, *fmt = NULL;
  int csv = 0, npos, want_plot = 0;
  ro_plot_options o = ro_plot_options_default();
  o.out_dir = CONTACT_PLOT_DIR;
  const cli_opt opts[] = {{"step", 0, &step_text, NULL}, {"csv", 0, NULL, &csv},
                          {"plot", 0, &o.out_dir, &want_plot}, {"format", 0, &fmt, NULL},
                          {"gnuplot", 0, &o.gnuplot, NULL}};
  const cli_spec spec = {"contact", usage, opts, 5, 0, 1};
  int rc = cli_parse(&spec, argc, argv, pos, &npos);
  if (rc != CLI_GO || (rc = cli_plot_format("contact", fmt, &o)) != CLI_GO) return rc;
  if ((fmt || o.gnuplot) && !want_plot)
    return cli_usage_error("contact", "--%s without --plot (allowed with it only)", fmt ? "format" : "gnuplot");
  ro_contact_setup s;
  ro_error err;
  ro_error_clear(&err);
  if (npos == 1 && ro_contact_setup_load(pos[0], &s, &err) != RO_OK) return cli_fail(&err);
  if (npos == 0) ro_contact_setup_default(&s);
  double step = 0.05;
  if (step_text &&
      (rc = cli_number("contact", "step", step_text, ro_range_left_open(0, s.umax), &step))
          != CLI_GO) {
    ro_contact_setup_clear(&s);
    return rc;
  }
  ro_contact_table t;
  ro_status st = ro_contact_table_build(&s, step, &t, &err);
  if (st == RO_OK && csv) ro_contact_write_csv(stdout, &t);
  else if (st == RO_OK) ro_contact_write_text(stdout, &s, &t, (ro_int)(0.5 / step + 0.5));
  rc = st != RO_OK ? cli_fail(&err) : CLI_EXIT_OK;
  if (st == RO_OK && want_plot) {
    fflush(stdout);
    rc = plot(npos ? pos[0] : NULL, &t, &o, csv);
  }
  ro_contact_table_clear(&t);
  ro_contact_setup_clear(&s);
  return rc;
}
