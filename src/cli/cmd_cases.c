/* railopt cases DIR [--json] (docs/cli.md): the table of the problem files in a folder,
 * with the length rule beside the seed's printed length. */
#include "cli.h"

#include <cjson/cJSON.h>

#include "railopt/problem.h"
#include "railopt/problem.h"

static const char usage[] =
    "usage: railopt cases DIR [--json]\n"
    "\n"
    "Loads every DIR/*.ini problem file (in name order) and prints one row per file:\n"
    "case, degree n, R (m), H (m), v (m/s), a_unb = v^2/R - g H/(2 b0) (m/s^2), the\n"
    "length by the rule c_n H v / f_adm (m), the printed length l0_printed (m), their\n"
    "difference (m), and FLAG where they differ by more than 0.1 % of the rule.\n"
    "  --json   one JSON array instead, one object per file with the keys case, file,\n"
    "           name, degree, R, H, v, a_unb, l0_rule, l0_printed, l0_diff, flagged\n"
    "Exit status: 0 ok, 2 a bad problem file or usage, 3 input/output error.\n";

static int degree_of(const ro_problem *p) { return p->route.curve.degree; }

static void text_header(FILE *fp)
{
  fprintf(fp, "%4s %3s %7s %6s %7s %8s %10s %10s %8s  %s\n", "case", "n", "R/m", "H/m",
          "v/(m/s)", "a_unb", "l0 rule/m", "printed/m", "diff/m", "flag");
}

static void text_row(FILE *fp, const ro_problem *p)
{
  char printed[32] = "-", diff[32] = "-";
  if (p->l0_printed > 0) {
    snprintf(printed, sizeof printed, "%.2f", p->l0_printed);
    snprintf(diff, sizeof diff, "%+.3f", p->l0_rule - p->l0_printed);
  }
  fprintf(fp, "%4d %3d %7.1f %6.3f %7.2f %8.3f %10.3f %10s %8s  %s\n", p->case_number,
          degree_of(p), p->route.R, p->route.H, p->v, ro_problem_a_unb(p), p->l0_rule,
          printed, diff, ro_problem_l0_flagged(p) ? "FLAG" : "");
}

/* One JSON object per problem; NULL when out of memory. */
static cJSON *json_row(const ro_problem *p, const char *file)
{
  cJSON *o = cJSON_CreateObject();
  if (!o) return NULL;
  int ok = cJSON_AddNumberToObject(o, "case", p->case_number) &&
           cJSON_AddStringToObject(o, "file", file) &&
           cJSON_AddStringToObject(o, "name", p->name) &&
           cJSON_AddNumberToObject(o, "degree", degree_of(p)) &&
           cJSON_AddNumberToObject(o, "R", p->route.R) &&
           cJSON_AddNumberToObject(o, "H", p->route.H) &&
           cJSON_AddNumberToObject(o, "v", p->v) &&
           cJSON_AddNumberToObject(o, "a_unb", ro_problem_a_unb(p)) &&
           cJSON_AddNumberToObject(o, "l0_rule", p->l0_rule);
  if (ok && p->l0_printed > 0)
    ok = cJSON_AddNumberToObject(o, "l0_printed", p->l0_printed) &&
         cJSON_AddNumberToObject(o, "l0_diff", p->l0_rule - p->l0_printed);
  else if (ok)
    ok = cJSON_AddNullToObject(o, "l0_printed") && cJSON_AddNullToObject(o, "l0_diff");
  if (ok) ok = cJSON_AddBoolToObject(o, "flagged", ro_problem_l0_flagged(p)) != NULL;
  if (!ok) cJSON_Delete(o);
  return ok ? o : NULL;
}

/* Load every file; the rows go to `arr` (JSON) or to `fp` (text). */
static int run(const char *dir, const ro_case_list *list, int json)
{
  char *const *names = list->file;
  int n = (int)list->n;
  cJSON *arr = json ? cJSON_CreateArray() : NULL;
  int flagged = 0, rc = CLI_EXIT_OK;
  if (json && !arr) return CLI_EXIT_ERROR;
  if (!json) text_header(stdout);
  for (int i = 0; i < n && rc == CLI_EXIT_OK; i++) {
    char path[2048];
    ro_problem p;
    ro_error err;
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    if (ro_problem_load(path, &p, &err) != RO_OK) { rc = cli_fail(&err); break; }
    flagged += ro_problem_l0_flagged(&p);
    cJSON *row = json ? json_row(&p, names[i]) : NULL;
    if (json && (!row || !cJSON_AddItemToArray(arr, row))) rc = CLI_EXIT_ERROR;
    if (!json) text_row(stdout, &p);
  }
  char *text = (json && rc == CLI_EXIT_OK) ? cJSON_Print(arr) : NULL;
  if (text) printf("%s\n", text);
  else if (json && rc == CLI_EXIT_OK) rc = CLI_EXIT_ERROR;
  if (!json && rc == CLI_EXIT_OK)
    printf("%d of %d flagged: printed length differs from the rule by more than %g %%\n",
           flagged, n, 100 * RO_L0_FLAG_RTOL);
  cJSON_free(text);
  cJSON_Delete(arr);
  if (rc == CLI_EXIT_ERROR) fprintf(stderr, "railopt cases: out of memory\n");
  return rc;
}

int cli_cmd_cases(int argc, char **argv)
{
  const char *pos[1];
  int json = 0, npos;
  const cli_opt opts[] = {{"json", 0, NULL, &json}};
  const cli_spec spec = {"cases", usage, opts, 1, 1, 1};
  int rc = cli_parse(&spec, argc, argv, pos, &npos);
  if (rc != CLI_GO) return rc;
  ro_case_list list;
  ro_error err;
  if (ro_case_list_read(pos[0], &list, &err) != RO_OK) return cli_fail(&err);
  rc = run(pos[0], &list, json);
  ro_case_list_clear(&list);
  if (rc == CLI_EXIT_OK && (fflush(stdout) != 0 || ferror(stdout))) {
    fprintf(stderr, "railopt cases: standard output: write failed\n");
    rc = CLI_EXIT_ERROR;
  }
  return rc;
}
