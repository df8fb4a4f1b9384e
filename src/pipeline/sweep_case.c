/* The record of one case, from its problem and from the files its workers wrote
 * (pipeline/sweep_impl.h; docs/study.md, "Files").  Reading is tolerant: a missing or
 * broken file leaves its numbers NaN and says so in the record's message. */
#include "pipeline/sweep_impl.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void ro_sweep_case_from_problem_(const ro_problem *p, const char *file, ro_sweep_case *c)
{
  const ro_route *r = &p->route;
  snprintf(c->name, sizeof c->name, "%s", p->name);
  snprintf(c->file, sizeof c->file, "%s", file);
  c->case_number = p->case_number;
  int poly = r->curve.family == RO_FAM_POLY;
  c->degree = poly ? r->curve.degree : 0;
  c->ncoef = poly ? r->curve.ncoef : 0;
  c->R = r->R, c->H = r->H, c->v = p->v, c->l0 = r->l0;
  c->l0_rule = p->l0_rule > 0 ? p->l0_rule : NAN;
  c->l0_printed = p->l0_printed > 0 ? p->l0_printed : NAN;
  c->l0_flagged = ro_problem_l0_flagged(p);
  c->a_unb = ro_problem_a_unb(p);
  c->type_printed = p->type_printed;
}

/* Append a note to the record's message ("; "-separated). */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void note(ro_sweep_case *c, const char *fmt, ...)
{
  size_t n = strlen(c->message);
  if (n && n + 2 < sizeof c->message) strcat(c->message, "; "), n += 2;
  va_list ap;
  va_start(ap, fmt);
  if (n < sizeof c->message) vsnprintf(c->message + n, sizeof c->message - n, fmt, ap);
  va_end(ap);
}

static double num(const cJSON *o, const char *key)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const char *text(const cJSON *o, const char *key)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  return cJSON_IsString(v) ? v->valuestring : "";
}

/* The last non-empty line of a log file into buf ("" if none). */
static void last_line(const char *path, char *buf, size_t len)
{
  buf[0] = '\0';
  FILE *fp = fopen(path, "r");
  if (!fp) return;
  char line[512];
  while (fgets(line, sizeof line, fp)) {
    line[strcspn(line, "\r\n")] = '\0';
    if (line[0]) ro_strlcpy_(buf, len, line);
  }
  fclose(fp);
}

/* R k(l0) = f(1) of the coefficients (NaN if any is missing). */
static double k_end_R(const ro_sweep_case *c)
{
  if (c->ncoef <= 0 || c->degree < 3) return NAN;
  ro_curve cv;
  ro_error err;
  if (ro_curve_init(&cv, RO_FAM_POLY, c->degree, 0.0, &err) != RO_OK) return NAN;
  memcpy(cv.A, c->A, sizeof(double) * (size_t)c->ncoef);
  ro_shape sh;
  ro_curve_shape(&cv, 1.0, -1, &sh);
  return sh.f;
}

/* Status of a solve without summary.json, from its exit code. */
static void solve_failed(const char *dir, int code, ro_sweep_case *c)
{
  char path[RO_PATH_LEN + 32], line[400];
  snprintf(path, sizeof path, "%s/solve.log", dir);
  last_line(path, line, sizeof line);
  const char *st = code == RO_STEP_TIMEOUT ? "timeout" : code == 2 ? "bad_input" : code == 1 ? "failed"
                   : code < 0 ? "crashed" : "error";
  snprintf(c->status, sizeof c->status, "%s", st);
  if (code == RO_STEP_TIMEOUT) note(c, "solve stopped at the sweep's time limit (--solve-timeout)");
  else if (code < 0) note(c, "solve killed by signal %d", -code);
  else note(c, "%s", line[0] ? line : "solve wrote no summary.json");
}

/* The solve's summary.json into c. */
static void take_summary(const char *dir, int code, ro_sweep_case *c)
{
  char path[RO_PATH_LEN + 32];
  snprintf(path, sizeof path, "%s/summary.json", dir);
  cJSON *o = NULL;
  if (code == RO_STEP_NOT_RUN || ro_json_read_(path, &o, NULL) != RO_OK) {
    if (code != RO_STEP_NOT_RUN) solve_failed(dir, code, c);
    cJSON_Delete(o);
    return;
  }
  snprintf(c->status, sizeof c->status, "%s", text(o, "status"));
  double it = num(o, "iterations");
  c->iterations = isfinite(it) ? (int)it : -1;  /* (int)NaN is undefined */
  c->qf1_colloc = num(o, "qf1");
  c->qf1_opt = num(o, "qf1_simulated");
  c->qf1_std = num(o, "qf1_initial_simulated");
  c->kkt_error = num(o, "kkt_error");
  const cJSON *coef = cJSON_GetObjectItemCaseSensitive(o, "coefficients");
  for (ro_int i = 0; i < c->ncoef; i++) {
    char key[8];
    snprintf(key, sizeof key, "A%d", (int)i + 3);
    c->A[i] = num(coef, key);
  }
  const cJSON *ver = cJSON_GetObjectItemCaseSensitive(o, "verification");
  c->defect_max = num(ver, "defect_max");
  c->rel_diff = num(ver, "objective_relative_difference");
  int sim_ok = cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(ver, "simulation_ok"));
  c->ok = strcmp(c->status, "converged") == 0 && sim_ok && code == 0;
  if (strcmp(c->status, "converged") != 0) note(c, "Ipopt: %s", text(o, "ipopt_status"));
  if (!sim_ok) note(c, "re-simulation of the final curve: %s", text(ver, "simulation_message"));
  if (code == RO_STEP_TIMEOUT) {
    snprintf(c->status, sizeof c->status, "timeout");
    note(c, "solve stopped at the sweep's time limit (--solve-timeout)");
  } else if (code < 0) {
    snprintf(c->status, sizeof c->status, "crashed");
    note(c, "solve killed by signal %d", -code);
  } else if (code != 0 && c->ok == 0 && sim_ok && strcmp(c->status, "converged") == 0)
    note(c, "solve exited with status %d", code);
  cJSON_Delete(o);
}

/* QF1 of a `simulate --json` output (NaN with a note when it failed). */
static double take_sim(const char *dir, const char *what, int code, ro_sweep_case *c)
{
  if (code == RO_STEP_NOT_RUN) return NAN;
  if (code == RO_STEP_TIMEOUT) {
    note(c, "%s: the simulation was stopped at the sweep's time limit (--sim-timeout)", what);
    return NAN;
  }
  char path[RO_PATH_LEN + 32];
  snprintf(path, sizeof path, "%s/%s.json", dir, what);
  cJSON *o = NULL;
  double q = NAN;
  if (ro_json_read_(path, &o, NULL) != RO_OK) note(c, "%s: the simulation wrote no result", what);
  else if (strcmp(text(o, "status"), "completed") != 0) note(c, "%s: %s", what, text(o, "message"));
  else q = num(o, "qf1");
  cJSON_Delete(o);
  return q;
}

void ro_sweep_case_compose_(const char *dir, const int *code, int std_from_initial,
                            ro_sweep_case *c)
{
  take_summary(dir, code[RO_STEP_SOLVE], c);
  if (!std_from_initial) c->qf1_std = take_sim(dir, "standard", code[RO_STEP_STANDARD], c);
  c->qf1_par = take_sim(dir, "parabola", code[RO_STEP_PARABOLA], c);
  c->qf1_seed = take_sim(dir, "seed", code[RO_STEP_SEED], c);
  c->k_end_R = k_end_R(c);
}
