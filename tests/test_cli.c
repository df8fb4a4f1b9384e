/* Tests of the railopt command-line tool, run as a program ($RAILOPT_CLI): usage and
 * exit codes, every class of bad problem file (exit 2, one error line), `cases --json`
 * against the printed Table 1, and the geometry CSV. */
#include "testkit.h"
#include "pkit.h"
#include "bad_problems.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "railopt/version.h"

static const char *dir;
static char tree[512]; /* copy of the seed cases with a vehicle file */

static int init(void)
{
  dir = pk_tmpdir("cli");
  if (!dir || !getenv("RAILOPT_CLI")) return 1;
  snprintf(tree, sizeof tree, "%s/tree", dir);
  return (mkdir(tree, 0777) == 0 && pk_case_tree(tree) == 0) ? 0 : 1;
}

static int cleanup(void) { return pk_rmtree(dir) == 0 ? 0 : 1; }

/* Run with args; returns the status and frees the captured text unless asked for. */
static int run(const char *const *args, char **out, char **err)
{
  char *o = NULL, *e = NULL;
  int rc = pk_run(args, out ? out : &o, err ? err : &e);
  free(o);
  free(e);
  return rc;
}

static void test_usage(void)
{
  char *out, *err;
  CU_ASSERT_EQUAL(run((const char *[]){"--help", NULL}, &out, NULL), 0);
  CU_ASSERT_PTR_NOT_NULL(out && strstr(out, "geometry") ? out : NULL);
  CU_ASSERT_PTR_NOT_NULL(out && strstr(out, "cases") ? out : NULL);
  free(out);
  CU_ASSERT_EQUAL(run((const char *[]){NULL}, NULL, NULL), 2);
  CU_ASSERT_EQUAL(run((const char *[]){"frobnicate", NULL}, NULL, &err), 2);
  CU_ASSERT_EQUAL(pk_lines(err), 1);
  free(err);
  CU_ASSERT_EQUAL(run((const char *[]){"--version", NULL}, &out, NULL), 0);
  CU_ASSERT_STRING_EQUAL(out ? out : "", "railopt " RAILOPT_VERSION_STRING "\n");
  free(out);
  const char *cmds[] = {"geometry", "cases"};
  for (int i = 0; i < 2; i++) {
    CU_ASSERT_EQUAL(run((const char *[]){cmds[i], "--help", NULL}, &out, NULL), 0);
    CU_ASSERT_TRUE(out && strncmp(out, "usage: railopt ", 15) == 0);
    free(out);
    CU_ASSERT_EQUAL(run((const char *[]){cmds[i], NULL}, &out, &err), 2); /* no argument */
    CU_ASSERT_EQUAL(pk_lines(err), 1);
    CU_ASSERT_EQUAL(pk_lines(out), 0);
    free(out);
    free(err);
    CU_ASSERT_EQUAL(run((const char *[]){cmds[i], "x", "--bogus", NULL}, NULL, &err), 2);
    CU_ASSERT_EQUAL(pk_lines(err), 1);
    free(err);
  }
  char case2[600];
  snprintf(case2, sizeof case2, "%s/zboinski2021/case02.ini", tree);
  const char *bad_ds[] = {"abc", "0", "-1", "1e9"};
  for (int i = 0; i < 4; i++) {
    CU_ASSERT_EQUAL(run((const char *[]){"geometry", case2, "--ds", bad_ds[i], NULL}, NULL, &err), 2);
    CU_ASSERT_EQUAL(pk_lines(err), 1);
    CU_ASSERT_PTR_NOT_NULL(err && strstr(err, "--ds") ? err : NULL);
    free(err);
  }
  CU_ASSERT_EQUAL(run((const char *[]){"geometry", case2, "--ds", NULL}, NULL, NULL), 2);
  CU_ASSERT_EQUAL(run((const char *[]){"geometry", case2, case2, NULL}, NULL, NULL), 2);
}

/* Every command's --help is printed as written: no printf escape left in it. */
static void test_help_text(void)
{
  const char *cmds[] = {"geometry", "cases", "validate", "simulate", "vehicle", "solve",
                        "shoot", "compare", "pareto", "sweep", "merge", "plot", "contact"};
  for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
    char *out = NULL;
    CU_ASSERT_EQUAL(run((const char *[]){cmds[i], "--help", NULL}, &out, NULL), 0);
    CU_ASSERT_TRUE(out && strncmp(out, "usage: railopt ", 15) == 0);
    if (out && strstr(out, "%%")) printf("\n    %s --help prints %%%%", cmds[i]);
    CU_ASSERT_PTR_NULL(out ? strstr(out, "%%") : "");
    free(out);
  }
}

/* Every bad-input class through the CLI: exit 2, nothing on stdout, one line on
 * stderr that starts with `file:line: key:`. */
static void test_bad_files(void)
{
  for (size_t i = 0; i < N_BAD_PROBLEMS; i++) {
    const bad_problem *b = &bad_problems[i];
    const char *path = pk_write(dir, "bad.ini", b->text);
    char p[1024], prefix[1200];
    snprintf(p, sizeof p, "%s", path ? path : "");
    int line = b->marker ? pk_line_of(b->text, b->marker) : 0;
    if (line) snprintf(prefix, sizeof prefix, "%s:%d: %s%s", p, line, b->key ? b->key : "",
                       b->key ? ": " : "");
    else snprintf(prefix, sizeof prefix, "%s: %s: ", p, b->key);
    const char *cmd = i % 2 ? "geometry" : "cases";
    char *out, *err;
    int rc;
    if (i % 2) rc = run((const char *[]){cmd, p, NULL}, &out, &err);
    else rc = run((const char *[]){cmd, dir, NULL}, &out, &err); /* bad.ini is the only .ini */
    int ok = rc == 2 && pk_lines(err) == 1 && err && strncmp(err, prefix, strlen(prefix)) == 0 &&
             strstr(err, b->what) && (i % 2 == 0 || pk_lines(out) == 0);
    if (!ok) fprintf(stderr, "\nbad case %zu (%s): exit %d, stderr '%s'\n", i, cmd, rc, err);
    CU_ASSERT_TRUE(ok);
    free(out);
    free(err);
  }
}

static void test_io_errors(void)
{
  char *err;
  CU_ASSERT_EQUAL(run((const char *[]){"geometry", "/nonexistent/p.ini", NULL}, NULL, &err), 3);
  CU_ASSERT_EQUAL(pk_lines(err), 1);
  free(err);
  CU_ASSERT_EQUAL(run((const char *[]){"cases", "/nonexistent", NULL}, NULL, &err), 3);
  CU_ASSERT_EQUAL(pk_lines(err), 1);
  free(err);
  char case2[600], out[600];
  snprintf(case2, sizeof case2, "%s/zboinski2021/case02.ini", tree);
  snprintf(out, sizeof out, "%s/zboinski2021/case02.ini/geo.csv", tree); /* a file in the way */
  CU_ASSERT_EQUAL(run((const char *[]){"geometry", case2, "-o", out, NULL}, NULL, &err), 3);
  CU_ASSERT_EQUAL(pk_lines(err), 1);
  free(err);
}

/* --vehicle, the one-vehicle sensitivity parameters and compare on a problem with
 * [scenario NAME] sections: exit 2 with one line, before any solve (docs/problem-file.md). */
static void test_scenarios_refused(void)
{
  char twin[600], veh[600], *err;
  snprintf(twin, sizeof twin, "%s", tk_path("tests/data/scenarios-twin.ini"));
  snprintf(veh, sizeof veh, "%s", tk_path("problems/vehicles/wagon2.ini"));
  CU_ASSERT_EQUAL(run((const char *[]){"solve", twin, "--vehicle", veh, NULL}, NULL, &err), 2);
  CU_ASSERT_EQUAL(pk_lines(err), 1);
  CU_ASSERT_PTR_NOT_NULL(strstr(err, "not available with"));
  free(err);
  CU_ASSERT_EQUAL(run((const char *[]){"solve", twin, "--sensitivity", "vehicle.speed", NULL},
                      NULL, &err), 2);
  CU_ASSERT_EQUAL(pk_lines(err), 1);
  CU_ASSERT_PTR_NOT_NULL(strstr(err, "unknown parameter"));
  free(err);
  /* compare's table is one vehicle's: refused, naming the first scenario's line */
  CU_ASSERT_EQUAL(run((const char *[]){"compare", twin, NULL}, NULL, &err), 2);
  CU_ASSERT_EQUAL(pk_lines(err), 1);
  CU_ASSERT_PTR_NOT_NULL(strstr(err, "scenarios-twin.ini:26: [scenario coach]: compare is for one vehicle"));
  free(err);
}

/* Exit status of `railopt ARGS > /dev/full` (stderr dropped). */
static int run_full(const char *args)
{
  char cmd[1200];
  snprintf(cmd, sizeof cmd, "\"%s\" %s > /dev/full 2> /dev/null", getenv("RAILOPT_CLI"), args);
  int st = system(cmd);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* Usage rules of issue 11 (16, 19): a full stdout is exit 3, a repeated option and a
 * fractional count are refused (exit 2, one line) instead of kept last or truncated. */
static void test_usage_rules(void)
{
  char case2[600], cmd[800], *err;
  snprintf(case2, sizeof case2, "%s/zboinski2021/case02.ini", tree);
  CU_ASSERT_EQUAL(run_full("solve --help"), 3);
  snprintf(cmd, sizeof cmd, "geometry %s", case2);
  CU_ASSERT_EQUAL(run_full(cmd), 3);
  CU_ASSERT_EQUAL(run((const char *[]){"geometry", case2, "--ds", "1", "--ds", "2", NULL}, NULL,
                      &err), 2);
  CU_ASSERT_EQUAL(pk_lines(err), 1);
  CU_ASSERT_PTR_NOT_NULL(err ? strstr(err, "given twice") : NULL);
  free(err);
  CU_ASSERT_EQUAL(run((const char *[]){"solve", case2, "-o", "a", "--output=b", NULL}, NULL,
                      &err), 2);
  CU_ASSERT_EQUAL(pk_lines(err), 1);
  free(err);
  CU_ASSERT_EQUAL(run((const char *[]){"shoot", case2, "--max-evals", "1.5", NULL}, NULL, &err), 2);
  CU_ASSERT_PTR_NOT_NULL(err ? strstr(err, "--max-evals: 1.5 is not an integer") : NULL);
  free(err);
}

/* a_unb of each case from PAPER.md's Table 1 (derived from the printed R, H, v). */
static const double a_unb_paper[24] = {-0.3, 0.0, 0.3, 0.6, -0.3, 0.0, 0.3, 0.6, -0.3, 0.0,
                                       0.15, 0.3, -0.3, 0.0, 0.3, 0.6, -0.3, 0.0, 0.3, 0.6,
                                       -0.3, 0.0, 0.15, 0.3};

static double num(const cJSON *o, const char *key)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* Printed Table 1 values, read from table1.csv: case -> (degree, R, H mm, l0, v). */
static int table1(double rows[25][5])
{
  char *text = pk_read(tk_path("problems/zboinski2021/table1.csv"));
  int n = 0;
  for (char *l = text ? strtok(text, "\n") : NULL; l; l = strtok(NULL, "\n")) {
    int c, deg, type;
    double R, H, l0, v;
    if (sscanf(l, "%d,%d,%lf,%lf,%lf,%lf,%d", &c, &deg, &R, &H, &l0, &v, &type) != 7) continue;
    if (c < 1 || c > 24) continue;
    double row[5] = {deg, R, H, l0, v};
    memcpy(rows[c], row, sizeof row);
    n++;
  }
  free(text);
  return n;
}

/* Bound on |rule - printed| from the precision of the printed inputs
 * (docs/problem-file.md, "Length rule"): v to 0.01 m/s (some speeds are truncated, so
 * up to 0.01 m/s), l0 to 0.01 m (0.005 m); for n = 11 the seed's lengths fit
 * c_11 = 2.46, i.e. 315/128 rounded to three digits, which adds l0 (315/128 - 2.46)/2.46. */
static double printed_precision(int n, double H, double l0)
{
  double cn = n == 9 ? 35.0 / 16.0 : 315.0 / 128.0;
  double tol = cn * H / 0.056 * 0.01 + 0.005;
  return n == 11 ? tol + l0 * (cn - 2.46) / 2.46 : tol;
}

/* One object of `cases --json` against table1.csv row r of case c. */
static void check_case(const cJSON *o, int c, const double *r)
{
  CU_ASSERT_DOUBLE_EQUAL(num(o, "degree"), r[0], 0.0);
  CU_ASSERT_DOUBLE_EQUAL(num(o, "R"), r[1], 0.0);
  CU_ASSERT_DOUBLE_EQUAL(num(o, "H"), r[2] / 1000.0, 1e-15);
  CU_ASSERT_DOUBLE_EQUAL(num(o, "l0_printed"), r[3], 0.0);
  CU_ASSERT_DOUBLE_EQUAL(num(o, "v"), r[4], 0.0);
  CU_ASSERT_DOUBLE_EQUAL(num(o, "a_unb"), a_unb_paper[c - 1], 0.005);
  /* the rule with PAPER.md's c_9 = 35/16, c_11 = 315/128 and f_adm = 0.056 m/s */
  double cn = r[0] == 9 ? 35.0 / 16.0 : 315.0 / 128.0;
  double rule = cn * r[2] / 1000.0 * r[4] / 0.056, diff = num(o, "l0_rule") - r[3];
  CU_ASSERT_DOUBLE_EQUAL(num(o, "l0_rule"), rule, 1e-9);
  CU_ASSERT_DOUBLE_EQUAL(num(o, "l0_diff"), diff, 1e-9);
  const cJSON *flag = cJSON_GetObjectItemCaseSensitive(o, "flagged");
  CU_ASSERT_TRUE(cJSON_IsBool(flag));
  CU_ASSERT_EQUAL(cJSON_IsTrue(flag), c == 19);
  if (c == 19) {
    CU_ASSERT_DOUBLE_EQUAL(num(o, "l0_rule"), 92.72, 0.005); /* PAPER.md: rule 92.7 */
    CU_ASSERT_TRUE(fabs(diff) > 10.0);
  } else {
    CU_ASSERT_TRUE(fabs(diff) <= printed_precision((int)r[0], r[2] / 1000.0, r[3]));
    CU_ASSERT_TRUE(fabs(diff) < 1e-3 * rule); /* RO_L0_FLAG_RTOL, recomputed */
  }
}

/* `cases --json` parsed back: Table 1's values, the rule length, case 19 alone flagged. */
static void test_cases_json(void)
{
  double t1[25][5];
  CU_ASSERT_EQUAL_FATAL(table1(t1), 24);
  char sub[600], *out = NULL;
  snprintf(sub, sizeof sub, "%s/zboinski2021", tree);
  CU_ASSERT_EQUAL(run((const char *[]){"cases", sub, "--json", NULL}, &out, NULL), 0);
  cJSON *arr = cJSON_Parse(out ? out : "");
  free(out);
  CU_ASSERT_TRUE(cJSON_IsArray(arr));
  CU_ASSERT_EQUAL(cJSON_GetArraySize(arr), 24);
  long seen = 0;
  for (int i = 0; i < cJSON_GetArraySize(arr); i++) {
    const cJSON *o = cJSON_GetArrayItem(arr, i);
    int c = (int)num(o, "case");
    CU_ASSERT_TRUE(c >= 1 && c <= 24);
    if (c < 1 || c > 24) continue;
    seen |= 1L << c;
    check_case(o, c, t1[c]);
  }
  CU_ASSERT_EQUAL(seen, 0x1fffffeL);
  cJSON_Delete(arr);
  /* the text table: a header, 24 rows, a closing line; FLAG on case 19 only */
  CU_ASSERT_EQUAL(run((const char *[]){"cases", sub, NULL}, &out, NULL), 0);
  CU_ASSERT_EQUAL(pk_lines(out), 26);
  const char *f = out ? strstr(out, "FLAG") : NULL;
  CU_ASSERT_TRUE(f && !strstr(f + 4, "FLAG") && pk_line_of(out, "FLAG") == 20);
  free(out);
}

/* Parse one CSV row of 12 numbers; returns the count. */
static int parse_row(char *line, double *v)
{
  int n = 0;
  for (char *tok = strtok(line, ","); tok && n < 13; tok = strtok(NULL, ",")) {
    char *end;
    v[n++] = strtod(tok, &end);
    if (*end != '\0' || !isfinite(v[n - 1])) return -1;
  }
  return n;
}

/* Geometry CSV: header, 12 finite columns, s from 0 to Lc non-decreasing, two rows at
 * each junction with the right pieces, k from 0 to 1/R, peak cant rate = f_adm. */
static void test_geometry_csv(void)
{
  char case2[600], csv[600];
  snprintf(case2, sizeof case2, "%s/zboinski2021/case02.ini", tree);
  snprintf(csv, sizeof csv, "%s/new/folder/geo.csv", dir);
  char *out = NULL;
  CU_ASSERT_EQUAL(run((const char *[]){"geometry", case2, "--ds", "0.5", NULL}, &out, NULL), 0);
  CU_ASSERT_EQUAL(run((const char *[]){"geometry", case2, "--ds=0.5", "-o", csv, NULL}, NULL, NULL), 0);
  char *file = pk_read(csv);
  TK_ASSERT_OR(out && file, done);
  CU_ASSERT_STRING_EQUAL(out, file); /* the same text to stdout and to the file */
  char folder[600];
  snprintf(folder, sizeof folder, "%s/new/folder", dir);
  DIR *d = opendir(folder);
  int entries = 0;
  for (struct dirent *e; d && (e = readdir(d));) entries += e->d_name[0] != '.';
  if (d) closedir(d);
  CU_ASSERT_EQUAL(entries, 1); /* no temporary file left */
  const double R = 600, l0 = 35.0 / 16.0 * 0.15 * 24.26 / 0.056, v = 24.26, Lc = 150 + l0;
  char *line = strtok(out, "\n");
  CU_ASSERT_STRING_EQUAL(line ? line : "", "s,piece,k,dk,ddk,psi,y,h,dh,phi,dphi,ddphi");
  double prev = -1, last = -1, peak = 0, row[13];
  int rows = 0, at_j1 = 0, at_j2 = 0, bad = 0;
  char *rest = line ? line + strlen(line) + 1 : NULL;
  for (char *l = rest ? strtok_r(rest, "\n", &rest) : NULL; l; l = strtok_r(NULL, "\n", &rest)) {
    if (parse_row(l, row) != 12) { bad++; continue; }
    rows++;
    bad += row[0] < prev;
    if (rows == 1) CU_ASSERT_DOUBLE_EQUAL(row[0], 0.0, 0.0);
    prev = last = row[0];
    if (fabs(row[0] - 50) < 1e-9) at_j1 = at_j1 * 10 + (int)row[1] + 1; /* pieces 0 then 1 */
    if (fabs(row[0] - 50 - l0) < 1e-9) {
      at_j2 = at_j2 * 10 + (int)row[1] + 1; /* pieces 1 then 2 */
      CU_ASSERT_DOUBLE_EQUAL(row[2] * R, 1.0, 1e-9);
    }
    if (row[0] < 50) CU_ASSERT_DOUBLE_EQUAL(row[2], 0.0, 0.0);
    if (fabs(v * row[8]) > peak) peak = fabs(v * row[8]);
  }
  CU_ASSERT_EQUAL(bad, 0);
  CU_ASSERT_DOUBLE_EQUAL(last, Lc, 1e-9);
  CU_ASSERT_EQUAL(at_j1, 12);
  CU_ASSERT_EQUAL(at_j2, 23);
  /* grid 0, 0.5, ... (s = 50 on it becomes the junction pair), Lc, 2 x 2 junction rows */
  CU_ASSERT_EQUAL(rows, (int)floor(Lc / 0.5) + 1 - 1 + 1 + 4);
  /* the rule makes the peak cant rate v max|dh/ds| equal f_adm (sampled: slightly below) */
  CU_ASSERT_TRUE(peak <= 0.056 * (1 + 1e-9) && peak > 0.056 * 0.999);
done:
  free(out);
  free(file);
}

/* railopt contact: the summary with the conicity, the CSV table, bad contact files
 * (exit 2, file:line: key), unreadable files (exit 3). */
static void test_contact_cli(void)
{
  char *out = NULL, *err = NULL;
  CU_ASSERT_EQUAL(run((const char *[]){"contact", "--step", "0.5", NULL}, &out, NULL), 0);
  CU_ASSERT_PTR_NOT_NULL(out ? strstr(out, "lambda_e") : NULL);
  free(out);
  CU_ASSERT_EQUAL(run((const char *[]){"contact", "--csv", "--step", "0.5", NULL}, &out, NULL), 0);
  CU_ASSERT_EQUAL(pk_lines(out), 42);  /* header + u = -10, -9.5, ..., 10 */
  CU_ASSERT_TRUE(out && strncmp(out, "u,dr,phi,z,s_L,", 15) == 0);
  free(out);
  const char *bad = pk_write(dir, "contact_bad.ini", "[contact]\nfoo = 1\n");
  CU_ASSERT_EQUAL(run((const char *[]){"contact", bad, NULL}, &out, &err), 2);
  CU_ASSERT_EQUAL(pk_lines(err), 1);
  CU_ASSERT_PTR_NOT_NULL(err ? strstr(err, "contact_bad.ini:2: foo: unknown key") : NULL);
  CU_ASSERT_EQUAL(pk_lines(out), 0);
  free(out);
  free(err);
  const char *csv = pk_write(dir, "contact_csv.ini", "[contact]\nrail = missing.csv\n");
  CU_ASSERT_EQUAL(run((const char *[]){"contact", csv, NULL}, NULL, NULL), 3);
  CU_ASSERT_EQUAL(run((const char *[]){"contact", "--step", "20", NULL}, NULL, NULL), 2);
}

/* Size of the file dir/sub/name, -1 if missing. */
static long file_size(const char *sub, const char *name)
{
  char p[900];
  snprintf(p, sizeof p, "%s/%s/%s", dir, sub, name);
  struct stat st;
  return stat(p, &st) == 0 ? (long)st.st_size : -1;
}

static const char *const contact_data[] = {"contact.csv", "conicity.csv", "plot.gp"};
static const char *const contact_figs[] = {"contact_geometry", "contact_patch", "conicity"};

/* railopt contact --plot: with a PATH without gnuplot exit 4, the message and the data
 * in the default folder (--plot without DIR); with gnuplot the figures in DIR. */
static void test_contact_plot(void)
{
  char cwd[600], *err = NULL, *out = NULL;
  char *path = getenv("PATH") ? strdup(getenv("PATH")) : NULL;
  CU_ASSERT_PTR_NOT_NULL_FATAL(getcwd(cwd, sizeof cwd));
  CU_ASSERT_EQUAL(chdir(dir), 0);
  setenv("PATH", dir, 1); /* a folder without gnuplot */
  CU_ASSERT_EQUAL(run((const char *[]){"contact", "--plot", "--step", "0.5", NULL}, NULL, &err), 4);
  if (path) setenv("PATH", path, 1);
  CU_ASSERT_EQUAL(chdir(cwd), 0);
  CU_ASSERT_PTR_NOT_NULL(err ? strstr(err, "gnuplot not found ('gnuplot' is not in PATH)") : NULL);
  CU_ASSERT_PTR_NOT_NULL(err ? strstr(err, "gnuplot plot.gp") : NULL);
  CU_ASSERT_EQUAL(pk_lines(err), 1);
  free(err);
  for (int k = 0; k < 3; k++) CU_ASSERT_TRUE(file_size("contact-plots", contact_data[k]) > 0);
  CU_ASSERT_EQUAL(file_size("contact-plots", "conicity.png"), -1);
  CU_ASSERT_EQUAL(run((const char *[]){"contact", "--format", "svg", NULL}, NULL, NULL), 2);
  if (!pk_in_path("gnuplot")) {
    printf("\n  (gnuplot not in PATH: figure test skipped)\n");
    free(path);
    return;
  }
  char figdir[700];
  snprintf(figdir, sizeof figdir, "%s/cfig", dir);
  CU_ASSERT_EQUAL(run((const char *[]){"contact", "--step", "0.5", "--plot", figdir, NULL}, &out, NULL), 0);
  CU_ASSERT_PTR_NOT_NULL(out ? strstr(out, "cfig/conicity.{png,svg}") : NULL);
  free(out);
  for (int k = 0; k < 3; k++) {
    char name[64];
    CU_ASSERT_TRUE(file_size("cfig", contact_data[k]) > 0);
    snprintf(name, sizeof name, "cfig/%s.png", contact_figs[k]);
    snprintf(figdir, sizeof figdir, "%s/%s", dir, name);
    CU_ASSERT_TRUE(pk_starts_with(figdir, "\x89PNG", 4));
    snprintf(name, sizeof name, "%s.svg", contact_figs[k]);
    CU_ASSERT_TRUE(file_size("cfig", name) > 0);
  }
  free(path);
}

int main(void)
{
  static CU_TestInfo tests[] = {
      {"usage and exit codes", test_usage},
      {"--help texts", test_help_text},
      {"every class of bad input: exit 2, one line", test_bad_files},
      {"input/output errors: exit 3", test_io_errors},
      {"--vehicle, vehicle.speed refused with scenarios", test_scenarios_refused},
      {"full stdout, repeated options, integer counts", test_usage_rules},
      {"cases --json vs Table 1", test_cases_json},
      {"geometry CSV", test_geometry_csv},
      {"contact tables", test_contact_cli},
      {"contact --plot", test_contact_plot},
      CU_TEST_INFO_NULL,
  };
  static CU_SuiteInfo suites[] = {
      {"cli", init, cleanup, NULL, NULL, tests},
      CU_SUITE_INFO_NULL,
  };
  return tk_run(suites);
}
