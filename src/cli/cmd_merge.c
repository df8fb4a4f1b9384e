/* railopt merge OUT1 OUT2 ... -o OUT (docs/cli.md, docs/cluster.md): the records of the
 * shards of one sweep joined into one folder and one report, identical to the report of
 * an unsharded sweep. */
#include "cli.h"

#include <stdio.h>
#include <string.h>

#include "railopt/alloc.h"
#include "railopt/sweep.h"

static const char usage[] =
    "usage: railopt merge OUT1 [OUT2 ...] -o OUT\n"
    "\n"
    "Joins the sweep folders OUT1, OUT2, ... (the shards of one `railopt sweep --shard K/N`\n"
    "split, in any order) into OUT: OUT/cases/<case>/record.json for every case, OUT/shard.json\n"
    "and the report (report.md, table1.csv, table2.csv, table3.csv, qf1.csv, sweep.json,\n"
    "timings.csv), identical to the report of the same sweep run unsharded.  The workers'\n"
    "other outputs stay in the shard folders.\n"
    "  -o, --output OUT  output folder (required)\n"
    "Exit status: 0 every case of the split present, converged and verified; 1 some case\n"
    "failed, was not run, or is missing (a shard absent: a warning names how many); 2 bad\n"
    "usage, a folder that is not a sweep folder, folders of different splits, a case in two\n"
    "folders; 3 input/output error.\n";

/* Options: -o OUT / --output OUT / --output=OUT, --help; every other word is a folder
 * (any number of them, unlike cli_parse's eight). */
static int parse(int argc, char **argv, const char **dirs, int *ndirs, const char **out)
{
  int only_pos = 0;
  *ndirs = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!only_pos && (!strcmp(a, "--help") || !strcmp(a, "-h"))) {
      fputs(usage, stdout);
      return CLI_EXIT_OK;
    }
    if (!only_pos && !strcmp(a, "--")) only_pos = 1;
    else if (!only_pos && (!strcmp(a, "-o") || !strcmp(a, "--output"))) {
      if (i + 1 >= argc) return cli_usage_error("merge", "option '%s' needs a value", a);
      *out = argv[++i];
    } else if (!only_pos && !strncmp(a, "--output=", 9)) *out = a + 9;
    else if (!only_pos && a[0] == '-' && a[1]) return cli_usage_error("merge", "unknown option '%s'", a);
    else dirs[(*ndirs)++] = a;
  }
  if (*ndirs == 0) return cli_usage_error("merge", "missing argument");
  if (!*out) return cli_usage_error("merge", "missing -o OUT");
  return CLI_GO;
}

int cli_cmd_merge(int argc, char **argv)
{
  const char **dirs = ro_calloc((size_t)argc + 1, sizeof(char *)), *out = NULL;
  int ndirs = 0;
  if (!dirs) return CLI_EXIT_ERROR;
  int rc = parse(argc, argv, dirs, &ndirs, &out);
  ro_sweep_info info;
  ro_error err;
  if (rc == CLI_GO && ro_sweep_merge(dirs, ndirs, out, &info, &err) != RO_OK) rc = cli_fail(&err);
  ro_free(dirs);
  if (rc != CLI_GO) return rc;
  printf("%d cases: %d converged and verified, %d failed, %d not run or missing\n"
         "report      %s/report.md\n", (int)info.total, (int)info.ok, (int)info.failed,
         (int)info.not_run, out);
  if (info.not_run)
    fprintf(stderr, "railopt merge: warning: %d case(s) not run or missing (see %s/report.md)\n",
            (int)info.not_run, out);
  return info.ok == info.total ? CLI_EXIT_OK : CLI_EXIT_FAILED;
}
