/* railopt sweep DIR [-j N] [--shard K/N] [-o OUT] [--quiet] (docs/cli.md, docs/study.md,
 * docs/cluster.md): every problem file of a folder solved by worker processes, with
 * progress on stderr and the report beside the seed's tables. */
#include "cli.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "railopt/sweep.h"

static const char usage[] =
    "usage: railopt sweep DIR [-j N] [--shard K/N] [-o OUT] [--solve-timeout S]\n"
    "                         [--sim-timeout S] [--quiet]\n"
    "\n"
    "Solves every problem file DIR/*.ini (sorted by name) in worker processes of railopt\n"
    "itself: `solve`, then `simulate --curve parabola` (also the standard curve when it is\n"
    "not the starting curve, and the seed's printed optimum when DIR/table3.csv has one).\n"
    "A failing case is recorded with its status; the others go on.  Writes\n"
    "OUT/cases/<case>/ (the workers' outputs and record.json), OUT/shard.json and the\n"
    "report: OUT/report.md, table1.csv, table2.csv, table3.csv, qf1.csv, sweep.json and\n"
    "timings.csv.  Progress on stderr: one line per finished case with the cases done,\n"
    "the elapsed time and the estimated time left.\n"
    "  -j, --jobs N      worker processes at a time (default: the online processors)\n"
    "  --shard K/N       only the cases whose index in the sorted list is K-1 mod N: one\n"
    "                    share of a cluster job array; join the shards with `railopt merge`\n"
    "  -o, --output OUT  output folder (default out/sweep-<name of DIR>, with --shard\n"
    "                    out/sweep-<name of DIR>-K-of-N)\n"
    "  --solve-timeout S wall-time limit of one solve, s (default 900; 0: none): then\n"
    "                    SIGINT (Ipopt stops, the last iterate is written), SIGKILL 30 s\n"
    "                    later; the case is reported \"timeout\"\n"
    "  --sim-timeout S   the same for one comparison simulation (default 120; 0: none);\n"
    "                    its QF1 is then absent and the report says why\n"
    "  --quiet           no progress lines\n"
    "Exit status: 0 every case converged and was verified, 1 some case failed or was not\n"
    "run (see OUT/report.md), 2 bad usage or no problem files, 3 input/output error.\n"
    "Ctrl-C starts no further case; running solves stop at their next Ipopt iteration.\n";

static void on_sigint(int sig)
{
  (void)sig;
  ro_sweep_request_stop();
  signal(SIGINT, SIG_DFL);  /* a second Ctrl-C ends the sweep at once */
}

/* "1:05:09" or "3:07" for seconds. */
static const char *hms(char *buf, size_t len, double s)
{
  if (!isfinite(s) || s < 0) return "?";
  long t = lround(s);
  if (t >= 3600) snprintf(buf, len, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else snprintf(buf, len, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

static void progress(void *ctx, const ro_sweep_progress *p)
{
  FILE *fp = ctx;
  const ro_sweep_case *c = p->last;
  char e[32], l[32], q[48] = "", f[32] = "", it[16] = "-";
  if (isfinite(c->qf1_opt)) snprintf(q, sizeof q, "QF1 %.6g", c->qf1_opt);
  if (c->iterations >= 0) snprintf(it, sizeof it, "%d", c->iterations);  /* -1: no solve */
  if (p->failed) snprintf(f, sizeof f, ", %d failed", (int)p->failed);
  fprintf(fp, "[%*d/%d] %-12s %-12s %4s it  %-15s %6.1f s | elapsed %s, left ~%s%s\n",
          p->total >= 100 ? 3 : 2, (int)p->done, (int)p->total, c->id, c->status, it,
          q, c->wall_s, hms(e, sizeof e, p->elapsed_s), hms(l, sizeof l, p->eta_s), f);
  fflush(fp);
}

/* Default output folder: out/sweep-<last component of dir>[-K-of-N]. */
static void default_out(const char *dir, int k, int n, char *out, size_t len)
{
  size_t m = strlen(dir);
  while (m > 1 && dir[m - 1] == '/') m--;
  size_t b = m;
  while (b > 0 && dir[b - 1] != '/') b--;
  if (n > 1) snprintf(out, len, "out/sweep-%.*s-%d-of-%d", (int)(m - b), dir + b, k, n);
  else snprintf(out, len, "out/sweep-%.*s", (int)(m - b), dir + b);
}

int cli_cmd_sweep(int argc, char **argv)
{
  const char *pos[8], *jobs = NULL, *shard = NULL, *out = NULL, *tsolve = NULL, *tsim = NULL;
  int npos = 0, quiet = 0;
  const cli_opt opts[] = {{"jobs", 'j', &jobs, NULL}, {"shard", 0, &shard, NULL},
                          {"output", 'o', &out, NULL}, {"quiet", 0, NULL, &quiet},
                          {"solve-timeout", 0, &tsolve, NULL}, {"sim-timeout", 0, &tsim, NULL}};
  const cli_spec spec = {"sweep", usage, opts, 6, 1, 1};
  int rc = cli_parse(&spec, argc, argv, pos, &npos);
  if (rc != CLI_GO) return rc;
  ro_sweep_settings s = ro_sweep_settings_default();
  ro_error err;
  double j = s.jobs;
  if (jobs && cli_number("sweep", "jobs", jobs, (ro_range){1, 1024, 0, 0}, &j) != CLI_GO) return CLI_EXIT_USAGE;
  if (j != floor(j)) return cli_usage_error("sweep", "--jobs: %s is not an integer (allowed [1, 1024])", jobs);
  s.jobs = (int)j;
  const ro_range nonneg = {0, HUGE_VAL, 0, 1};
  if (tsolve && cli_number("sweep", "solve-timeout", tsolve, nonneg, &s.solve_timeout) != CLI_GO) return CLI_EXIT_USAGE;
  if (tsim && cli_number("sweep", "sim-timeout", tsim, nonneg, &s.sim_timeout) != CLI_GO) return CLI_EXIT_USAGE;
  if (shard && ro_shard_parse(shard, &s.shard_k, &s.shard_n, &err) != RO_OK)
    return cli_usage_error("sweep", "--%s", err.msg);
  char def[600];
  default_out(pos[0], s.shard_k, s.shard_n, def, sizeof def);
  ro_sweep_info info;
  signal(SIGINT, on_sigint);
  ro_status st = ro_sweep_run(pos[0], out ? out : def, &s, quiet ? NULL : progress, stderr, &info, &err);
  signal(SIGINT, SIG_DFL);
  if (st != RO_OK) return cli_fail(&err);
  printf("%d cases: %d converged and verified, %d failed, %d not run; %.1f s with %d worker%s\n"
         "report      %s/report.md\n", (int)info.total, (int)info.ok, (int)info.failed,
         (int)info.not_run, info.wall_s, s.jobs, s.jobs == 1 ? "" : "s", out ? out : def);
  return info.ok == info.total ? CLI_EXIT_OK : CLI_EXIT_FAILED;
}
