/* A solve folder read back (report.h, ro_solve_dir_load): the problem named by its
 * summary.json and the starting and optimum coefficients (`railopt plot DIR`,
 * `railopt setout DIR`; docs/cli.md). */
#include "railopt/report.h"
#include "util/util_impl.h"

#include <stdio.h>
#include <string.h>

/* Coefficients object {"A3": ...} or {"c1": ...} into a copy of the problem's curve pc
 * (polynomial or spline: the names of ro_curve_coef_name). */
static ro_status json_curve(const cJSON *o, const char *key, const ro_curve *pc, ro_curve *c,
                            ro_error *err)
{
  ro_status st = RO_OK;
  *c = *pc;
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, key);
  for (ro_int i = 0; st == RO_OK && i < c->ncoef; i++) {
    char name[16];
    ro_curve_coef_name(pc, i, name, sizeof name);
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(a, name);
    if (!cJSON_IsNumber(v)) return ro_error_set(err, RO_ERR_INPUT, "summary.json: %s.%s: missing", key, name);
    c->A[i] = v->valuedouble;
  }
  return st;
}

/* The problem file named by "file" (or the one given), loaded; the message says where
 * the name came from. */
static ro_status load_problem(const cJSON *o, const char *path, const char *problem,
                              ro_problem *p, ro_error *err)
{
  const cJSON *file = cJSON_GetObjectItemCaseSensitive(o, "file");
  const char *pf = problem ? problem : cJSON_IsString(file) ? file->valuestring : NULL;
  if (!pf) return ro_error_set(err, RO_ERR_INPUT, "%s: no \"file\" (give the problem file with --problem)", path);
  /* nothing here runs Ipopt: a problem solved with --allow-ipopt-files loads as it is */
  ro_status st = ro_problem_load_flags(pf, RO_LOAD_ALLOW_IPOPT_FILES, p, err);
  if (st != RO_OK && !problem) {
    char msg[sizeof err->msg];
    snprintf(msg, sizeof msg, "%s", err->msg);
    return ro_error_set(err, err->status, "%s (the problem file named by \"file\" in %s; give "
                        "it with --problem FILE)", msg, path);
  }
  if (st == RO_OK && !ro_curve_has_coeffs(&p->route.curve))
    st = ro_error_set(err, RO_ERR_UNSUPPORTED, "%s: only the polynomial and spline families "
                      "have an optimum (family %s)", pf, ro_family_name(p->route.curve.family));
  return st;
}

ro_status ro_solve_dir_load(const char *dir, const char *problem, ro_problem *p,
                            ro_curve *initial, ro_curve *optimum, char *status, size_t nstatus,
                            ro_error *err)
{
  char path[600];
  snprintf(path, sizeof path, "%s/summary.json", dir);
  cJSON *o = NULL;
  ro_status st = ro_json_read_(path, &o, err);
  if (st == RO_OK) st = load_problem(o, path, problem, p, err);
  if (st == RO_OK && initial)
    st = json_curve(o, "initial_coefficients", &p->route.curve, initial, err);
  if (st == RO_OK && optimum) st = json_curve(o, "coefficients", &p->route.curve, optimum, err);
  const cJSON *s = cJSON_GetObjectItemCaseSensitive(o, "status");
  if (status && nstatus) snprintf(status, nstatus, "%s", cJSON_IsString(s) ? s->valuestring : "?");
  cJSON_Delete(o);
  return st;
}
