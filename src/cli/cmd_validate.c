/* railopt validate [NAME ...] [--scheme S] [--h H] [--levels N] [--check-derivatives]
 * [--json] (docs/cli.md): the transcription on the problems with known optima
 * (src/benchmarks/, problems/benchmarks/README.md), every chosen scheme on a sequence
 * of halved meshes, with the error against the reference and the observed order. */
#include "cli.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "railopt/benchmarks.h"

static const char usage[] =
    "usage: railopt validate [NAME ...] [--scheme S] [--h H] [--levels N]\n"
    "                        [--check-derivatives] [--json]\n"
    "\n"
    "Solves problems with known optima by the same collocation and Ipopt code as\n"
    "`railopt solve` (problems/benchmarks/README.md): every NAME (default all) with every\n"
    "scheme (or S) on meshes h, h/2, ... (N levels, default 3; h default the problem's),\n"
    "and prints the error against the reference optimum (p - p* or J - J*) and the\n"
    "observed order log2(e(h) / e(h/2)).\n"
    "  --scheme S            trapezoidal, hermite-simpson or radau3\n"
    "  --h H                 coarsest mesh width (in the problem's own time unit)\n"
    "  --levels N            number of meshes, 1 to 6\n"
    "  --check-derivatives   check the NLP's Jacobian and Hessian at each starting guess\n"
    "  --json                one JSON array, one object per solve\n"
    "Exit status: 0 every solve converged (and every derivative check passed), 1 not,\n"
    "2 usage (an unknown NAME or scheme), 3 internal error.\n";

/** What to run. */
typedef struct vplan {
  const char *names[16];  /* problems */
  int nnames;
  int scheme;             /* -1: all */
  double h;               /* 0: the problem's default */
  int levels;
  int check, json;
} vplan;

static int known_name(const char *name)
{
  const char *const *n = ro_benchmark_names();
  for (int k = 0; n[k]; k++)
    if (strcmp(n[k], name) == 0) return 1;
  return 0;
}

static int parse_scheme(const char *text, int *scheme)
{
  *scheme = -1;
  if (!text) return CLI_GO;
  for (int s = 0; s < RO_SCHEME_COUNT; s++)
    if (strcmp(text, ro_scheme_name((ro_scheme)s)) == 0) *scheme = s;
  if (*scheme < 0)
    return cli_usage_error("validate", "--scheme: unknown scheme '%s' (allowed trapezoidal, "
                           "hermite-simpson, radau3)", text);
  return CLI_GO;
}

static void text_row(const char *name, const ro_benchmark *b, int s, double h,
                     const ro_benchmark_run *r, double ord)
{
  char o[16] = "";
  if (isfinite(ord)) snprintf(o, sizeof o, "%5.2f", ord);
  printf("%-15s %-7s %-16s %10.5g %6d %-14s %5d %+11.3e %6s %9.2e %8.3f", name,
         b->has_p_ref ? "p - p*" : "J - J*", ro_scheme_name((ro_scheme)s), h, (int)r->nvar,
         ro_solve_status_name(r->status), r->iterations, r->error, o, r->defect, r->wall_s);
  if (r->deriv_checked)
    printf("  jac %.1e hess %.1e", r->deriv.jac_worst, r->deriv.hess_worst);
  printf("\n");
}

static cJSON *json_row(const char *name, const ro_benchmark *b, int s, double h,
                       const ro_benchmark_run *r, double ord)
{
  cJSON *o = cJSON_CreateObject();
  int ok = o && cJSON_AddStringToObject(o, "problem", name) &&
           cJSON_AddStringToObject(o, "quantity", b->has_p_ref ? "p - p_ref" : "J - J_ref") &&
           cJSON_AddNumberToObject(o, "reference", b->has_p_ref ? b->p_ref : b->J_ref) &&
           cJSON_AddStringToObject(o, "source", b->source) &&
           cJSON_AddStringToObject(o, "scheme", ro_scheme_name((ro_scheme)s)) &&
           cJSON_AddNumberToObject(o, "h", h) &&
           cJSON_AddNumberToObject(o, "variables", (double)r->nvar) &&
           cJSON_AddStringToObject(o, "status", ro_solve_status_name(r->status)) &&
           cJSON_AddNumberToObject(o, "iterations", r->iterations) &&
           cJSON_AddNumberToObject(o, "objective", r->objective) &&
           cJSON_AddNumberToObject(o, "error", r->error) &&
           cJSON_AddNumberToObject(o, "max_defect", r->defect) &&
           cJSON_AddNumberToObject(o, "kkt_error", r->kkt) &&
           cJSON_AddNumberToObject(o, "wall_s", r->wall_s);
  if (ok) ok = isfinite(ord) ? cJSON_AddNumberToObject(o, "observed_order", ord) != NULL
                             : cJSON_AddNullToObject(o, "observed_order") != NULL;
  if (ok && r->deriv_checked)
    ok = cJSON_AddNumberToObject(o, "jacobian_worst", r->deriv.jac_worst) &&
         cJSON_AddNumberToObject(o, "hessian_worst", r->deriv.hess_worst);
  if (!ok) cJSON_Delete(o);
  return ok ? o : NULL;
}

/* The mesh sequence of one problem and scheme; returns 1 if all converged (and passed
 * the derivative checks), 0 if not, -1 on an internal error. */
static int run_scheme(const vplan *v, const char *name, const ro_benchmark *b, int s,
                      cJSON *arr)
{
  ro_benchmark_level lev[6];
  ro_error err;
  if (ro_benchmark_study(name, (ro_scheme)s, v->h, v->levels, v->check, lev, &err) != RO_OK) {
    cli_fail(&err);
    return -1;
  }
  int all = 1;
  for (int m = 0; m < v->levels; m++) {
    const ro_benchmark_run *r = &lev[m].run;
    all &= r->status == RO_SOLVE_CONVERGED && (!r->deriv_checked || ro_deriv_check_passed(&r->deriv));
    if (!v->json) text_row(name, b, s, lev[m].h, r, lev[m].order);
    else {
      cJSON *row = json_row(name, b, s, lev[m].h, r, lev[m].order);
      if (!row || !cJSON_AddItemToArray(arr, row)) return -1;
    }
  }
  return all;
}

static int run(const vplan *v)
{
  cJSON *arr = v->json ? cJSON_CreateArray() : NULL;
  if (v->json && !arr) return CLI_EXIT_ERROR;
  if (!v->json)
    printf("%-15s %-7s %-16s %10s %6s %-14s %5s %11s %6s %9s %8s\n", "problem", "error",
           "scheme", "h", "vars", "status", "iter", "error", "order", "defect", "wall s");
  int rc = CLI_EXIT_OK;
  for (int k = 0; k < v->nnames && rc != CLI_EXIT_ERROR; k++) {
    ro_ocp *o;
    ro_benchmark b;
    ro_error err;
    if (ro_benchmark_create(v->names[k], &o, &b, &err) != RO_OK) { rc = cli_fail(&err); break; }
    ro_ocp_free(o);
    for (int s = 0; s < RO_SCHEME_COUNT && rc != CLI_EXIT_ERROR; s++) {
      if (v->scheme >= 0 && s != v->scheme) continue;
      int all = run_scheme(v, v->names[k], &b, s, arr);
      if (all < 0) rc = CLI_EXIT_ERROR;
      else if (!all) rc = CLI_EXIT_FAILED;
    }
  }
  char *text = (v->json && rc != CLI_EXIT_ERROR) ? cJSON_Print(arr) : NULL;
  if (text) printf("%s\n", text);
  else if (v->json && rc != CLI_EXIT_ERROR) rc = CLI_EXIT_ERROR;
  cJSON_free(text);
  cJSON_Delete(arr);
  return rc;
}

/* NAMEs (default all) into v, each checked. */
static int read_names(const char **pos, int npos, vplan *v)
{
  const char *const *all = ro_benchmark_names();
  v->nnames = 0;
  for (int k = 0; npos == 0 && all[k] && v->nnames < 16; k++) v->names[v->nnames++] = all[k];
  for (int k = 0; k < npos; k++) {
    if (!known_name(pos[k])) {
      char list[256] = "";
      for (int j = 0; all[j]; j++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", j ? ", " : "", all[j]);
      return cli_usage_error("validate", "unknown problem '%s' (allowed %s)", pos[k], list);
    }
    v->names[v->nnames++] = pos[k];
  }
  return CLI_GO;
}

int cli_cmd_validate(int argc, char **argv)
{
  const char *pos[8], *scheme = NULL, *h = NULL, *levels = NULL;
  int npos = 0;
  vplan v;
  memset(&v, 0, sizeof v);
  const cli_opt opts[] = {{"scheme", 0, &scheme, NULL}, {"h", 0, &h, NULL},
                          {"levels", 0, &levels, NULL},
                          {"check-derivatives", 0, NULL, &v.check},
                          {"json", 0, NULL, &v.json}};
  const cli_spec spec = {"validate", usage, opts, 5, 0, 8};
  int rc = cli_parse(&spec, argc, argv, pos, &npos);
  if (rc != CLI_GO) return rc;
  double lv = 3;
  if ((rc = read_names(pos, npos, &v)) != CLI_GO) return rc;
  if ((rc = parse_scheme(scheme, &v.scheme)) != CLI_GO) return rc;
  if (h && (rc = cli_number("validate", "--h", h, ro_range_gt(0.0), &v.h)) != CLI_GO)
    return rc;
  if (levels && (rc = cli_number("validate", "--levels", levels, ro_range_closed(1, 6), &lv)) !=
                    CLI_GO)
    return rc;
  if (lv != floor(lv)) return cli_usage_error("validate", "--levels: not an integer (allowed 1 to 6)");
  v.levels = (int)lv;
  return run(&v);
}
