/* railopt contact [FILE] [--csv] [--step MM] (docs/cli.md, docs/contact.md section 6). */
#include "cli.h"

#include "railopt/contact.h"

static const char usage[] =
    "usage: railopt contact [FILE] [--csv] [--step MM]\n"
    "\n"
    "Rigid 2-D wheel-rail contact tables against the wheelset's lateral shift u, and the\n"
    "equivalent conicity at amplitudes 1..6 mm (docs/contact.md).  FILE is a contact\n"
    "file (INI, section [contact]); without it: S1002 on UIC60 inclined 1:40.\n"
    "  --step MM   grid step of u, mm (default 0.05; allowed (0, umax])\n"
    "  --csv       print the whole table as CSV instead of the summary\n"
    "\n"
    "Exit status: 0 ok, 1 contact search failed, 2 bad input or usage, 3 input/output error.\n";

int cli_cmd_contact(int argc, char **argv)
{
  const char *step_text = NULL, *pos[1] = {NULL};
  int csv = 0, npos;
  const cli_opt opts[] = {{"step", 0, &step_text, NULL}, {"csv", 0, NULL, &csv}};
  const cli_spec spec = {"contact", usage, opts, 2, 0, 1};
  int rc = cli_parse(&spec, argc, argv, pos, &npos);
  if (rc != CLI_GO) return rc;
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
  ro_contact_table_clear(&t);
  ro_contact_setup_clear(&s);
  return st == RO_OK ? CLI_EXIT_OK : cli_fail(&err);
}
