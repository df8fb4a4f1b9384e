/* Helpers shared by the subcommands (cli.h). */
#include "cli.h"

#include "railopt/report.h"

#include <math.h>
#include <stdarg.h>
#include <sys/stat.h>
#include <string.h>
#include <unistd.h>

int cli_exit_code(ro_status st)
{
  switch (st) {
  case RO_OK: return CLI_EXIT_OK;
  case RO_ERR_INPUT:
  case RO_ERR_UNSUPPORTED: return CLI_EXIT_USAGE;
  case RO_ERR_NUMERIC:
  case RO_ERR_SOLVER: return CLI_EXIT_FAILED;
  default: return CLI_EXIT_ERROR;
  }
}

int cli_fail(const ro_error *err)
{
  fprintf(stderr, "%s\n", err->msg[0] ? err->msg : ro_status_str(err->status));
  return err->status == RO_OK ? CLI_EXIT_ERROR : cli_exit_code(err->status);
}

int cli_usage_error(const char *cmd, const char *fmt, ...)
{
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  fprintf(stderr, "railopt %s: %s (see 'railopt %s --help')\n", cmd, msg, cmd);
  return CLI_EXIT_USAGE;
}

/* The option argv[i] names, or NULL; *inline_val gets the text after '=' if any. */
static const cli_opt *find_opt(const cli_spec *spec, const char *arg, const char **inline_val)
{
  *inline_val = NULL;
  for (int k = 0; k < spec->nopt; k++) {
    const cli_opt *o = &spec->opts[k];
    if (arg[1] != '-') {
      if (o->shrt && arg[1] == o->shrt && arg[2] == '\0') return o;
      continue;
    }
    size_t n = strlen(o->name);
    if (strncmp(arg + 2, o->name, n) != 0) continue;
    if (arg[2 + n] == '\0') return o;
    if (arg[2 + n] == '=' && o->value) {
      *inline_val = arg + 3 + n;
      return o;
    }
  }
  return NULL;
}

int cli_allow_ipopt_files = 0;

int cli_parse(const cli_spec *spec, int argc, char **argv, const char **pos, int *npos)
{
  *npos = 0;
  int only_pos = 0;
  unsigned char seen[64] = {0}; /* options given so far, by index in spec->opts */
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (only_pos || a[0] != '-' || strcmp(a, "-") == 0) {
      if (*npos >= spec->max_pos)
        return cli_usage_error(spec->cmd, "unexpected argument '%s'", a);
      pos[(*npos)++] = a;
      continue;
    }
    if (strcmp(a, "--") == 0) {
      only_pos = 1;
      continue;
    }
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      fputs(spec->usage, stdout);
      return CLI_EXIT_OK;
    }
    if (strcmp(a, "--allow-ipopt-files") == 0) {
      cli_allow_ipopt_files = 1;
      continue;
    }
    const char *val;
    const cli_opt *o = find_opt(spec, a, &val);
    if (!o) return cli_usage_error(spec->cmd, "unknown option '%s'", a);
    size_t k = (size_t)(o - spec->opts);
    if (k < sizeof seen && seen[k]++)
      return cli_usage_error(spec->cmd, "option --%s given twice (allowed once)", o->name);
    if (!o->value) {
      *o->flag = 1;
      continue;
    }
    if (o->flag) { /* optional value */
      *o->flag = 1;
      if (!val && i + 1 < argc && argv[i + 1][0] != '-') val = argv[++i];
      if (val) *o->value = val;
      continue;
    }
    if (!val && i + 1 >= argc) return cli_usage_error(spec->cmd, "option '%s' needs a value", a);
    *o->value = val ? val : argv[++i];
  }
  if (*npos < spec->min_pos) return cli_usage_error(spec->cmd, "missing argument");
  return CLI_GO;
}

int cli_plot_format(const char *cmd, const char *f, ro_plot_options *o)
{
  if (!f) return CLI_GO;
  o->png = !strcmp(f, "png") || !strcmp(f, "png,svg") || !strcmp(f, "svg,png");
  o->svg = !strcmp(f, "svg") || !strcmp(f, "png,svg") || !strcmp(f, "svg,png");
  if (o->png || o->svg) return CLI_GO;
  return cli_usage_error(cmd, "--format: '%s' is not allowed (allowed: png, svg, png,svg)", f);
}

int cli_plot_report(FILE *out, ro_status st, const ro_plot_options *o, const ro_plot_result *res,
                    const ro_error *err)
{
  if (st != RO_OK) {
    int code = cli_fail(err);
    return res->gnuplot_missing ? CLI_EXIT_NO_GNUPLOT : code;
  }
  for (int k = 0; k < res->nfig; k++)
    fprintf(out, "%s/%s.{%s%s%s}\n", res->dir, res->fig[k], o->png ? "png" : "",
            o->png && o->svg ? "," : "", o->svg ? "svg" : "");
  fprintf(out, "(PNG terminal: %s; data and script: %s/plot.gp)\n",
          res->terminal[0] ? res->terminal : "-", res->dir);
  return CLI_GO;
}

int cli_number(const char *cmd, const char *opt, const char *text, ro_range r, double *x)
{
  char allowed[96];
  ro_range_format(r, allowed, sizeof allowed);
  double v;
  if (ro_parse_double(text, &v) != 0)
    return cli_usage_error(cmd, "--%s: '%s' is not a number (allowed %s)", opt, text, allowed);
  int ok = (r.lo_open ? v > r.lo : v >= r.lo) && (r.hi_open ? v < r.hi : v <= r.hi);
  if (!ok) return cli_usage_error(cmd, "--%s: %s is out of range (allowed %s)", opt, text, allowed);
  *x = v;
  return CLI_GO;
}

/* Create the folder part of path, if it has one. */
static ro_status make_parent(const char *path, ro_error *err)
{
  const char *slash = strrchr(path, '/');
  if (!slash || slash == path) return RO_OK;
  char dir[1024];
  if ((size_t)(slash - path) >= sizeof dir)
    return ro_error_set(err, RO_ERR_INPUT, "%s: path too long", path);
  memcpy(dir, path, (size_t)(slash - path));
  dir[slash - path] = '\0';
  return ro_mkdir_p(dir, err);
}

/* The previous run's file at path and the temporary files a killed run left beside it
 * (ro_outdir_clean). */
static ro_status remove_stale(const char *path, ro_error *err)
{
  const char *slash = strrchr(path, '/');
  char dir[1024];
  snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - path) : 1, slash ? path : ".");
  const char *name = slash ? slash + 1 : path;
  return ro_outdir_clean(slash == path ? "/" : dir, &name, 1, err);
}

ro_status cli_output_open(const char *path, FILE **fp, ro_afile **af, ro_error *err)
{
  *af = NULL;
  *fp = stdout;
  if (!path || strcmp(path, "-") == 0) return RO_OK;
  ro_status st = make_parent(path, err);
  if (st == RO_OK) st = remove_stale(path, err);
  if (st == RO_OK) st = ro_afile_open(path, af, err);
  if (st == RO_OK) *fp = (*af)->fp;
  return st;
}

ro_status cli_output_close(FILE *fp, ro_afile *af, ro_error *err)
{
  if (af) return ro_afile_commit(af, err);
  if (fflush(fp) != 0 || ferror(fp))
    return ro_error_set(err, RO_ERR_IO, "standard output: write failed");
  return RO_OK;
}

int cli_load_problem(const char *path, const char *vehicle, ro_problem *p)
{
  ro_error err;
  unsigned flags = cli_allow_ipopt_files ? RO_LOAD_ALLOW_IPOPT_FILES : 0u;
  if (ro_problem_load_flags(path, flags, p, &err) != RO_OK) return cli_fail(&err);
  if (vehicle && ro_problem_set_vehicle(p, vehicle, &err) != RO_OK) return cli_fail(&err);
  return CLI_GO;
}

int cli_stdout_divert(void)
{
  fflush(stdout);
  int saved = dup(STDOUT_FILENO);
  if (saved >= 0 && dup2(STDERR_FILENO, STDOUT_FILENO) < 0) {
    close(saved);
    saved = -1;
  }
  return saved;
}

void cli_stdout_restore(int saved)
{
  fflush(stdout);
  if (saved < 0) return;
  dup2(saved, STDOUT_FILENO);
  close(saved);
}

static int is_dir(const char *path)
{
  struct stat st;
  return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

int cli_load_route(const char *cmd, const char *arg, const char *problem, ro_problem *p,
                   char *label, size_t nlabel)
{
  ro_error err;
  if (!is_dir(arg)) {
    if (problem) return cli_usage_error(cmd, "--problem: only with a solve folder DIR");
    snprintf(label, nlabel, "%s", arg);
    return cli_load_problem(arg, NULL, p);
  }
  ro_curve opt;
  char status[64];
  if (ro_solve_dir_load(arg, problem, p, NULL, &opt, status, sizeof status, &err) != RO_OK)
    return cli_fail(&err);
  p->route.curve = opt;
  snprintf(label, nlabel, "the optimum of %s (%s)", arg, status);
  return CLI_GO;
}

void cli_print_objective(const ro_objective_spec *o, double j, const char *tail)
{
  char text[1024];
  printf("objective   %s = %.10g%s\n", ro_objective_describe(o, text, sizeof text), j, tail);
}

void cli_print_resim(const ro_problem *p, const ro_sim_result *s, const char *indent)
{
  const char *state = s->ok ? "completed" : s->message;
  if (p->nscen)
    printf("%sCVODES re-simulation (stacked model of %d scenarios): %s; max|u| %.4g m, "
           "min N %.4g N, max Y/Q %.3g\n", indent, (int)p->nscen, state, s->max_abs_u,
           s->min_wheel_load, s->max_yq);
  else
    printf("%sCVODES re-simulation: %s; max|a_b| %.4g m/s^2, max|u| %.4g m, min N %.4g N, "
           "max Y/Q %.3g\n", indent, state, s->max_abs_ab, s->max_abs_u, s->min_wheel_load,
           s->max_yq);
  cli_print_pct(&s->pct);
}

void cli_print_pct(const ro_pct *pct)
{
  if (!isfinite(pct->standing)) {
    printf("P_CT        not known (no trajectory, a failed run, or no a_p / roll_rate_b)\n");
    return;
  }
  printf("P_CT        standing %.4g %%, seated %.4g %% (EN 12299; y''_m %.4g m/s^2, "
         "y'''_m %.4g m/s^3, phidot_m %.4g deg/s)\n", pct->standing, pct->seated,
         pct->acc_max, pct->jerk_max, pct->roll_max);
}
