/* Tests of `railopt simulate` (docs/cli.md): the JSON summary equals the library's
 * simulation of the same problem, --coefficients A3 = 1/6 reproduces --curve parabola,
 * the CSV trajectory is complete, wheel lift exits 1 with the message, bad input exits 2
 * with one `file:line: key:` line. */
#include "testkit.h"
#include "pkit.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "railopt/model.h"
#include "railopt/problem.h"
#include "railopt/sim.h"

static const char *dir;
static char tree[600];

static int setup(void)
{
  dir = pk_tmpdir("simcli");
  if (!dir) return 1;
  snprintf(tree, sizeof tree, "%s/tree", dir);
  return (mkdir(tree, 0777) == 0 && pk_case_tree(tree) == 0) ? 0 : 1;
}

static int cleanup(void) { return pk_rmtree(dir) == 0 ? 0 : 1; }

static const char *case_file(void)
{
  static char p[700];
  snprintf(p, sizeof p, "%s/zboinski2021/case02.ini", tree);
  return p;
}

/* Run `railopt simulate ...` and parse its JSON output (NULL if none). */
static cJSON *run_json(const char *const *args, int *rc, char **err)
{
  char *out = NULL;
  *rc = pk_run(args, &out, err);
  cJSON *j = out ? cJSON_Parse(out) : NULL;
  free(out);
  return j;
}

static double num(const cJSON *j, const char *key)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(j, key);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* QF1, P_CT (*pct, docs/comfort.md) and max |a_b| (*ab) of the problem file's run by the
 * library: its vehicle (scen < 0) or scenario scen's own model. */
static double library_qf1(const char *path, ro_int scen, ro_pct *pct, double *ab)
{
  ro_problem *p = malloc(sizeof *p);
  ro_model *m = NULL;
  ro_sim_result r;
  ro_error err;
  double q = NAN;
  memset(&r, 0, sizeof r);
  ro_status st = p ? ro_problem_load(path, p, &err) : RO_ERR_NOMEM;
  if (st == RO_OK)
    st = scen < 0 ? ro_model_create(p->model, p->vehicle_file, p->v, &m, &err)
                  : ro_problem_scenario_model(p, scen, &m, &err);
  if (st == RO_OK && ro_sim_run(m, &p->route, &p->sim, &r, &err) == RO_OK && r.ok)
    q = r.qf1, *pct = r.pct, *ab = r.max_abs_ab;
  ro_sim_result_clear(&r);
  ro_model_free(m);
  free(p);
  return q;
}

static void test_json_matches_library(void)
{
  char *err = NULL;
  int rc;
  const char *args[] = {"simulate", case_file(), "--json", "-o", dir, NULL};
  cJSON *j = run_json(args, &rc, &err);
  char *csv = NULL;
  CU_ASSERT_EQUAL(rc, 0);
  TK_ASSERT_OR(j != NULL, done);
  const cJSON *st = cJSON_GetObjectItemCaseSensitive(j, "status");
  CU_ASSERT(cJSON_IsString(st) && strcmp(st->valuestring, "completed") == 0);
  ro_pct pct = ro_pct_none();
  double ab = NAN, q = library_qf1(case_file(), -1, &pct, &ab);
  CU_ASSERT(fabs(num(j, "qf1") - q) <= 1e-14 * q);
  /* "p_ct" (docs/comfort.md): the library's P_CT of the same run */
  const cJSON *pc = cJSON_GetObjectItemCaseSensitive(j, "p_ct");
  CU_ASSERT(isfinite(pct.standing) && pct.standing > 0 && pct.seated > 0);
  CU_ASSERT(fabs(num(pc, "standing") - pct.standing) <= 1e-12 * pct.standing);
  CU_ASSERT(fabs(num(pc, "seated") - pct.seated) <= 1e-12 * pct.seated);
  CU_ASSERT(fabs(num(pc, "roll_velocity_max") - pct.roll_max) <= 1e-12 * pct.roll_max);
  CU_ASSERT_EQUAL(num(j, "objective"), num(j, "qf1"));  /* case 2: mean_abs of a_b */
  CU_ASSERT(num(j, "max_abs_ab") > 0 && num(j, "max_abs_u") > 0);
  CU_ASSERT(num(j, "min_wheel_load") > 0 && num(j, "steps") > 0 && num(j, "wall_s") > 0);
  /* the trajectory file: header plus one row per sample, a_b among the columns */
  char path[800];
  snprintf(path, sizeof path, "%s/simulation_initial.csv", dir);
  csv = pk_read(path);
  TK_ASSERT_OR(csv != NULL, done);
  CU_ASSERT_PTR_NOT_NULL(strstr(csv, ",a_b,a_t,"));
  CU_ASSERT_PTR_NOT_NULL(strstr(csv, ",N_1p,"));
  CU_ASSERT_PTR_NOT_NULL(strstr(csv, ",flange_1,"));
  CU_ASSERT(pk_lines(csv) > 1100);  /* 292 m at 0.25 m plus breakpoints */
done:
  free(csv);
  cJSON_Delete(j);
  free(err);
}

/* Case 2's short variant (tests/data/case02-short.ini: degree 7, a 30 m arc) at CVODES
 * rtol 1e-6, as DIR/short.ini (NULL if not written): a cheaper run for a case that checks
 * that a simulation completes, not its accuracy. */
static const char *short_case_file(void)
{
  static char p[800];
  static const char rel[] = "../../problems/vehicles/"; /* from tests/data */
  char *text = pk_read(tk_path("tests/data/case02-short.ini"));
  char *at = text ? strstr(text, rel) : NULL;
  const char *f = NULL;
  if (at) {
    *at = '\0';
    size_t n = strlen(text) + strlen(at + strlen(rel)) + 700;
    char *all = malloc(n);
    if (all) {
      snprintf(all, n, "%s%s/%s\n[simulation]\nrtol = 1e-6\n", text,
               tk_path("problems/vehicles"), at + strlen(rel));
      f = pk_write(dir, "short.ini", all);
    }
    free(all);
  }
  free(text);
  if (f) snprintf(p, sizeof p, "%s", f);
  return f ? p : NULL;
}

/* Case 2's short variant at rtol 1e-6 (short_case_file: 2.3 s CPU against 3.9 s on case 2
 * itself, plain build) with the coach on the profile contact (S1002 / UIC60,
 * docs/vehicle-model.md 5.1): the simulation completes with a finite, positive QF1 and
 * the wheelsets on their rails (|u| below the 70 deg flange contact at 6.26 mm plus the
 * 0.25 mm half width; measured 5.95 mm, as on case 2). */
static void test_profile_coach(void)
{
  char *err = NULL, veh[700];
  int rc;
  const char *f = short_case_file();
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  snprintf(veh, sizeof veh, "%s", tk_path("problems/vehicles/coach4-soft.ini"));
  const char *args[] = {"simulate", f, "--curve", "parabola", "--vehicle", veh,
                        "--json", "-o", dir, NULL};
  cJSON *j = run_json(args, &rc, &err);
  CU_ASSERT_EQUAL(rc, 0);
  TK_ASSERT_OR(j != NULL, done);
  double q = num(j, "qf1"), u = num(j, "max_abs_u");
  printf("\n    coach4-soft (profile contact), parabola: QF1 %.8g m/s^2, max |u| %.3f mm", q, 1e3 * u);
  CU_ASSERT(isfinite(q) && q > 0);
  CU_ASSERT(u > 0 && u < 0.0065);
done:
  cJSON_Delete(j);
  free(err);
}

/* A coefficients file holding the parabola gives the parabola's QF1; --curve clothoid,
 * the same curve (docs/geometry.md), too. */
static void test_coefficients(void)
{
  char *err = NULL;
  int rc1, rc2;
  const char *cf = pk_write(dir, "parabola.txt", "A3 = 0.16666666666666666\n");
  char cfile[700];
  snprintf(cfile, sizeof cfile, "%s", cf);
  const char *a1[] = {"simulate", case_file(), "--json", "--curve", "parabola", "-o", dir, NULL};
  const char *a2[] = {"simulate", case_file(), "--json", "--coefficients", cfile, "-o", dir,
                      NULL};
  cJSON *j1 = run_json(a1, &rc1, &err);
  free(err), err = NULL;
  cJSON *j2 = run_json(a2, &rc2, &err);
  free(err), err = NULL;
  const char *a3[] = {"simulate", case_file(), "--json", "--curve", "clothoid", "-o", dir, NULL};
  int rc3;
  cJSON *j3 = run_json(a3, &rc3, &err);
  CU_ASSERT(rc1 == 0 && rc2 == 0 && rc3 == 0);
  TK_ASSERT_OR(j1 && j2 && j3, done);
  double q1 = num(j1, "qf1"), q2 = num(j2, "qf1"), q3 = num(j3, "qf1");
  printf("\n    parabola %.12f, coefficients A3 = 1/6 %.12f, clothoid %.12f", q1, q2, q3);
  CU_ASSERT(fabs(q1 - q2) <= 1e-9 * q1);
  CU_ASSERT_EQUAL(q1, q3);
done:
  cJSON_Delete(j1), cJSON_Delete(j2), cJSON_Delete(j3);
  free(err);
}

static void test_bad_input(void)
{
  char *out = NULL, *err = NULL;
  const char *cf = pk_write(dir, "bad.txt", "A3 = 0.1\nA12 = 0.2\n");
  char cfile[700];
  snprintf(cfile, sizeof cfile, "%s", cf);
  const char *a1[] = {"simulate", case_file(), "--coefficients", cfile, NULL};
  CU_ASSERT_EQUAL(pk_run(a1, &out, &err), 2);
  CU_ASSERT(err && strstr(err, "bad.txt:2: A12: not a coefficient of degree 9"));
  CU_ASSERT_EQUAL(pk_lines(err), 1);
  free(out), free(err), out = err = NULL;
  const char *a2[] = {"simulate", case_file(), "--curve", "spiral", NULL};
  CU_ASSERT_EQUAL(pk_run(a2, &out, &err), 2);
  CU_ASSERT(err && strstr(err, "--curve spiral: unknown curve"));
  free(out), free(err);
}

/* Wheel lift at an absurd speed: exit 1, status "failed", the message names s. */
static void test_lift(void)
{
  char *text = pk_read(case_file()), *err = NULL;
  cJSON *j = NULL;
  CU_ASSERT_PTR_NOT_NULL_FATAL(text);  /* nothing owned yet */
  char *sp = strstr(text, "speed = 24.26");
  TK_ASSERT_OR(sp != NULL, done);
  memcpy(sp, "speed = 70.00", 13);
  char name[700];
  snprintf(name, sizeof name, "%s/zboinski2021/fast.ini", tree);
  FILE *fp = fopen(name, "w");
  TK_ASSERT_OR(fp != NULL, done);
  fputs(text, fp);
  fclose(fp);
  int rc;
  const char *args[] = {"simulate", name, "--json", "-o", dir, NULL};
  j = run_json(args, &rc, &err);
  CU_ASSERT_EQUAL(rc, 1);
  TK_ASSERT_OR(j != NULL, done);
  const cJSON *st = cJSON_GetObjectItemCaseSensitive(j, "status");
  const cJSON *msg = cJSON_GetObjectItemCaseSensitive(j, "message");
  CU_ASSERT(cJSON_IsString(st) && strcmp(st->valuestring, "failed") == 0);
  CU_ASSERT(cJSON_IsString(msg) && strstr(msg->valuestring, "wheel lift at s = "));
  CU_ASSERT(num(j, "s_fail") > 40);
done:
  free(text);
  cJSON_Delete(j);
  free(err);
}

/* [scenario NAME] sections (tests/data/scenarios-speeds.ini, 24.26 and 30 m/s): --json's
 * "scenarios" holds each scenario's own run, equal to the library's; the top-level qf1
 * is the objective scenario's (weight 1), max_abs_ab the larger; the text report names
 * both scenarios and prints no nan (before: QF1 and max |a_b| nan, no per-scenario
 * figures). */
static void test_scenarios(void)
{
  char path[800], *err = NULL, *out = NULL;
  int rc;
  snprintf(path, sizeof path, "%s", tk_path("tests/data/scenarios-speeds.ini"));
  const char *args[] = {"simulate", path, "--json", "-o", dir, NULL};
  cJSON *j = run_json(args, &rc, &err);
  CU_ASSERT_EQUAL(rc, 0);
  TK_ASSERT_OR(j != NULL, done);
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(j, "scenarios");
  TK_ASSERT_OR(cJSON_GetArraySize(a) == 2, done);
  double q[2], ab[2] = {NAN, NAN};
  for (int i = 0; i < 2; i++) {
    const cJSON *s = cJSON_GetArrayItem(a, i);
    ro_pct pct;
    q[i] = library_qf1(path, i, &pct, &ab[i]);
    CU_ASSERT(isfinite(q[i]) && fabs(num(s, "qf1") - q[i]) <= 1e-14 * q[i]);
    CU_ASSERT(fabs(num(s, "max_abs_ab") - ab[i]) <= 1e-14 * ab[i]);
  }
  CU_ASSERT(fabs(q[1] - q[0]) > 0.01 * q[0]); /* 30 m/s is not 24.26 m/s */
  CU_ASSERT_DOUBLE_EQUAL(num(cJSON_GetArrayItem(a, 1), "a_unb"), 1.5 - 9.81 * 0.15 / 1.5, 1e-12);
  CU_ASSERT_EQUAL(num(j, "qf1"), num(cJSON_GetArrayItem(a, 0), "qf1"));
  CU_ASSERT_EQUAL(num(j, "max_abs_ab"), fmax(ab[0], ab[1]));
  CU_ASSERT_EQUAL(num(j, "speed"), 30.0); /* the design speed: the highest */
  const char *text[] = {"simulate", path, "-o", dir, NULL};
  CU_ASSERT_EQUAL(pk_run(text, &out, NULL), 0);
  TK_ASSERT_OR(out != NULL, done);
  CU_ASSERT_PTR_NOT_NULL(strstr(out, "scenario    fast: wagon2 at 30 m/s, constraint"));
  CU_ASSERT_PTR_NULL(strstr(out, "nan"));
done:
  cJSON_Delete(j);
  free(out);
  free(err);
}

/* [objective] terms of mixed kinds (case02-short): the text report's objective line
 * names the sum and every term, as solve's, and its value is --json's "objective";
 * geometry --summary names them alike (before: "objective   mean_abs of a_b" in both). */
static void test_terms(void)
{
  char path[800], *out = NULL, *err = NULL, *text = NULL;
  const char *sf = short_case_file();
  text = sf ? pk_read(sf) : NULL;
  char *at = text ? strstr(text, "output = a_b\n") : NULL;
  TK_ASSERT_OR(at != NULL, done);
  *at = '\0';
  char all[4000];
  snprintf(all, sizeof all, "%sterms = mean_abs(a_b) + 0.1*max_abs(a_t)\n%s", text,
           at + strlen("output = a_b\n"));
  snprintf(path, sizeof path, "%s", pk_write(dir, "terms.ini", all));
  int rc;
  const char *js[] = {"simulate", path, "--json", "-o", dir, NULL};
  cJSON *j = run_json(js, &rc, &err);
  CU_ASSERT_EQUAL(rc, 0);
  const char *args[] = {"simulate", path, "-o", dir, NULL};
  CU_ASSERT_EQUAL(pk_run(args, &out, NULL), 0);
  const char *line = out ? strstr(out, "objective   sum of 2 terms 1*mean_abs(a_b) + "
                                       "0.1*max_abs(a_t) = ") : NULL;
  CU_ASSERT_PTR_NOT_NULL(line);
  if (line && j)
    CU_ASSERT_DOUBLE_EQUAL(atof(strchr(line, '=') + 1), num(j, "objective"),
                           1e-9 * num(j, "objective"));
  CU_ASSERT(j && num(j, "objective") > num(j, "qf1")); /* the sum, not QF1 */
  cJSON_Delete(j);
  free(out), out = NULL; /* geometry --summary: the same words (ro_objective_describe) */
  const char *gs[] = {"geometry", path, "--summary", NULL};
  CU_ASSERT_EQUAL(pk_run(gs, &out, NULL), 0);
  CU_ASSERT_PTR_NOT_NULL(out && strstr(out, "objective   sum of 2 terms 1*mean_abs(a_b) + "
                                            "0.1*max_abs(a_t); 0 path bounds"));
done:
  free(text), free(out), free(err);
}

int main(void)
{
  CU_TestInfo t[] = {{"JSON equals the library", test_json_matches_library},
                     {"coefficients file", test_coefficients},
                     {"bad input", test_bad_input},
                     {"wheel lift exits 1", test_lift},
                     {"coach on the profile contact", test_profile_coach},
                     {"scenarios: each one's own figures", test_scenarios},
                     {"terms: the objective line", test_terms},
                     CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"simulate", setup, cleanup, NULL, NULL, t}, CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
