/* Tests of `railopt solve` run as a program ($RAILOPT_CLI): a converged solve with its
 * JSON and files, a failed solve that still writes its last iterate marked not
 * converged, a bad bound name, and --check-derivatives. */
#include "pkit.h"
#include "testkit.h"
#include "railopt/fileio.h"
#include "railopt/nlp.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static const char *dir;
static char tree[600];

static int setup(void)
{
  dir = pk_tmpdir("solvecli");
  if (!dir) return 1;
  snprintf(tree, sizeof tree, "%s/tree", dir);
  return (mkdir(tree, 0777) == 0 && pk_case_tree(tree) == 0) ? 0 : 1;
}

static int cleanup(void) { return pk_rmtree(dir) == 0 ? 0 : 1; }

/* Case 2 with the text `from` replaced by `to` (NULL: none) and extra sections appended,
 * written as tree/zboinski2021/<name>.ini. */
static const char *variant_edit(const char *name, const char *from, const char *to,
                                const char *extra)
{
  static char path[800];
  char src[700];
  snprintf(src, sizeof src, "%s/zboinski2021/case02.ini", tree);
  char *text = pk_read(src);
  char *at = text && from ? strstr(text, from) : NULL;
  if (!text || (from && !at)) return free(text), NULL;
  size_t n = strlen(text) + (to ? strlen(to) : 0) + strlen(extra) + 2;
  char *all = malloc(n);
  if (at) *at = '\0';
  snprintf(all, n, "%s%s%s\n%s", text, at ? to : "", at ? at + strlen(from) : "", extra);
  snprintf(path, sizeof path, "%s/zboinski2021/%s.ini", tree, name);
  FILE *fp = fopen(path, "w");
  if (fp) fputs(all, fp), fclose(fp);
  free(text), free(all);
  return fp ? path : NULL;
}

static const char *variant(const char *name, const char *extra)
{
  return variant_edit(name, NULL, NULL, extra);
}

/* Case 2's file with each text from[k] replaced by to[k] (k < n) and extra appended, as
 * tree/zboinski2021/NAME.ini. */
static const char *variant_multi(const char *name, const char *const *from,
                                 const char *const *to, int n, const char *extra)
{
  char src[700];
  snprintf(src, sizeof src, "%s/zboinski2021/case02.ini", tree);
  char *text = pk_read(src);
  if (!text) return NULL;
  size_t len = strlen(text) + strlen(extra) + 64;
  char *all = calloc(len, 1);
  for (int k = 0; k < n && all; k++) {
    char *at = strstr(text, from[k]);
    if (!at) continue;
    *at = '\0';
    snprintf(all, len, "%s%s%s", text, to[k], at + strlen(from[k]));
    free(text);
    text = strdup(all);
  }
  snprintf(all, len, "%s\n%s", text, extra);
  const char *f = variant(name, "");
  FILE *fp = f ? fopen(f, "w") : NULL;
  if (fp) fputs(all, fp), fclose(fp);
  free(text), free(all);
  return fp ? f : NULL;
}

/* Case 2's file with the route and speed of issue 11 point 1 (R = 1200 m, cant 0.10 m,
 * 36 m/s) and extra appended, as tree/zboinski2021/NAME.ini. */
static const char *issue11_variant(const char *name, const char *extra)
{
  static const char *const from[] = {"radius = 600", "cant = 0.150", "speed = 24.26"};
  static const char *const to[] = {"radius = 1200", "cant = 0.10", "speed = 36"};
  return variant_multi(name, from, to, 3, extra);
}

/* Case 2's short variant (tests/data/case02-short.ini: degree 7, a 30 m arc) with extra
 * appended, as tree/zboinski2021/NAME.ini. */
static const char *short_variant(const char *name, const char *extra)
{
  static const char *const from[] = {"degree = 9", "arc = 100"};
  static const char *const to[] = {"degree = 7", "arc = 30"};
  return variant_multi(name, from, to, 2, extra);
}

static int exists(const char *d, const char *name)
{
  char p[900];
  struct stat st;
  snprintf(p, sizeof p, "%s/%s", d, name);
  return stat(p, &st) == 0 && st.st_size > 0;
}

static void test_converged(void)
{
  const char *f = variant("c2coarse", "[collocation]\nscheme = trapezoidal\nmesh_tol = 0\nh_max = 2\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char out[700];
  snprintf(out, sizeof out, "%s/out_ok", dir);
  const char *args[] = {"solve", f, "--json", "--quiet", "-o", out, NULL};
  char *so = NULL, *se = NULL;
  int rc = pk_run(args, &so, &se);
  CU_ASSERT_EQUAL(rc, 0);
  cJSON *j = so ? cJSON_Parse(so) : NULL;
  TK_ASSERT_OR(j != NULL, done);
  CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(j, "status")->valuestring, "converged");
  const char *keys[] = {"iterations", "qf1", "qf1_simulated", "coefficients", "bc_residuals",
                        "kkt_error", "wall_s", "nlp", "verification", "timings_s"};
  for (int k = 0; k < 10; k++) CU_ASSERT_PTR_NOT_NULL(cJSON_GetObjectItem(j, keys[k]));
  const cJSON *nlp = cJSON_GetObjectItem(j, "nlp");
  CU_ASSERT(cJSON_GetObjectItem(nlp, "variables")->valuedouble > 1000);
  CU_ASSERT_PTR_NOT_NULL(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "coefficients"), "A9"));
  double bc = cJSON_GetObjectItem(cJSON_GetObjectItem(j, "bc_residuals"), "k(l0)")->valuedouble;
  CU_ASSERT(fabs(bc) <= 1e-14);
  double q = cJSON_GetObjectItem(j, "qf1")->valuedouble;
  double qs = cJSON_GetObjectItem(j, "qf1_simulated")->valuedouble;
  CU_ASSERT(fabs(q - qs) < 0.02 * qs);
  /* P_CT of the re-simulated optimum (docs/comfort.md), in % */
  const cJSON *pc = cJSON_GetObjectItem(j, "p_ct");
  CU_ASSERT(cJSON_IsNumber(cJSON_GetObjectItem(pc, "standing")));
  CU_ASSERT(cJSON_IsNumber(cJSON_GetObjectItem(pc, "seated")));
  CU_ASSERT(cJSON_GetObjectItem(pc, "seated")->valuedouble > 0);
  CU_ASSERT(cJSON_GetObjectItem(pc, "standing")->valuedouble < 100);
  const char *files[] = {"summary.json", "solution.csv", "simulation.csv", "history.csv"};
  for (int k = 0; k < 4; k++) CU_ASSERT(exists(out, files[k]));
done:
  cJSON_Delete(j);
  free(so), free(se);
}

/* mean_square of a_p (issue 11 point 3): an objective whose gradient in the coefficients
 * sums over every point of the mesh.  With the NLP's objective scaling alone Ipopt's
 * scaled inf_du stalled at about 4e-8 (rounding) against tol 1e-9 and the solve ended
 * "acceptable" after 38 iterations; the gradient rule (docs/collocation.md section 8.1)
 * reduces the factor and Ipopt converges, to an optimum that CVODES confirms. */
/* `railopt solve f --json --quiet -o DIR/out_NAME`: exit 0 asserted; its JSON (NULL if
 * none; owned by the caller). */
static cJSON *solve_json(const char *f, const char *name)
{
  const char *args[] = {"solve", f, "--json", "--quiet", "-o", NULL, NULL};
  char out[700], *so = NULL, *se = NULL;
  snprintf(out, sizeof out, "%s/out_%s", dir, name);
  args[5] = out;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 0);
  cJSON *j = so ? cJSON_Parse(so) : NULL;
  free(so), free(se);
  return j;
}

static void test_mean_square_converges(void)
{
  const char *f = variant_edit("c2msq", "kind = mean_abs\noutput = a_b",
                               "kind = mean_square\noutput = a_p",
                               "[collocation]\nmesh_tol = 0\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  cJSON *j = solve_json(f, "msq");
  TK_ASSERT_OR(j != NULL, done);
  CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(j, "ipopt_status")->valuestring, "Solve_Succeeded");
  CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(j, "status")->valuestring, "converged");
  CU_ASSERT(cJSON_GetObjectItem(j, "iterations")->valueint < 20);
  const cJSON *sc = cJSON_GetObjectItem(j, "ipopt_obj_scaling"); /* the NLP's: 2.5e5 */
  CU_ASSERT(sc && sc->valuedouble < 1e4);
  double q = cJSON_GetObjectItem(j, "objective")->valuedouble;
  double qs = cJSON_GetObjectItem(j, "objective_simulated")->valuedouble;
  CU_ASSERT(fabs(q - qs) < 5e-4 * qs); /* the mesh's error: 9.0e-5 at h = 2 m (measured) */
done:
  cJSON_Delete(j);
}

/* --json of a problem with scenarios (docs/cli.md): "qf1" and "qf1_simulated" are the
 * objective scenario's times its weight, "scenarios" lists both with name, role, weight
 * and QF1; the twin (same vehicle and speed, its own CVODES run) has the coach's
 * simulated QF1. */
static void test_scenarios_json(void)
{
  const char *f = variant_edit("c2scen", "[vehicle]", "[scenario coach]",
                               "[scenario twin]\nparameters = ../vehicles/wagon2.ini\n"
                               "speed = 24.26\nrole = constraint\n\n"
                               "[collocation]\nscheme = trapezoidal\nmesh_tol = 0\nh_max = 8\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  cJSON *j = solve_json(f, "scen"), *a = j ? cJSON_GetObjectItem(j, "scenarios") : NULL;
  TK_ASSERT_OR(a && cJSON_GetArraySize(a) == 2, done);
  const cJSON *c = cJSON_GetArrayItem(a, 0), *t = cJSON_GetArrayItem(a, 1);
  CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(c, "name")->valuestring, "coach");
  CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(t, "role")->valuestring, "constraint");
  CU_ASSERT_EQUAL(cJSON_GetObjectItem(t, "weight")->valuedouble, 1.0);
  CU_ASSERT_DOUBLE_EQUAL(cJSON_GetObjectItem(t, "a_unb")->valuedouble,
                         24.26 * 24.26 / 600 - 9.81 * 0.15 / 1.5, 1e-12);
  double q = cJSON_GetObjectItem(j, "qf1")->valuedouble;
  double qs = cJSON_GetObjectItem(j, "qf1_simulated")->valuedouble;
  CU_ASSERT_EQUAL(q, cJSON_GetObjectItem(c, "qf1")->valuedouble);
  CU_ASSERT_EQUAL(q, cJSON_GetObjectItem(j, "objective")->valuedouble);
  CU_ASSERT_EQUAL(qs, cJSON_GetObjectItem(c, "qf1_simulated")->valuedouble);
  CU_ASSERT(fabs(cJSON_GetObjectItem(t, "qf1_simulated")->valuedouble - qs) <= 1e-8 * qs);
  CU_ASSERT(fabs(qs - q) <= 0.05 * qs); /* an 8 m mesh */
  /* the text report: a line per scenario, no nan QF1 or max|a_b| (stop 21) */
  char out[700], *so = NULL;
  snprintf(out, sizeof out, "%s/out_scen_text", dir);
  CU_ASSERT_EQUAL(pk_run((const char *[]){"solve", f, "--quiet", "-o", out, NULL}, &so, NULL), 0);
  TK_ASSERT_OR(so != NULL, done);
  CU_ASSERT_PTR_NOT_NULL(strstr(so, "scenario    twin (constraint, weight 1, 24.26 m/s): QF1 "));
  CU_ASSERT_PTR_NULL(strstr(so, "QF1         nan"));
  CU_ASSERT_PTR_NULL(strstr(so, "max|a_b| nan"));
  free(so), so = NULL;
  /* plot: fig 7 from the objective scenario's own model (before: y_b and a_b all nan,
   * gnuplot failed, exit 3) */
  char figs[800], path[900];
  snprintf(figs, sizeof figs, "%s/figs", out);
  int rc = pk_run((const char *[]){"plot", out, "-o", figs, "--format", "svg", NULL}, NULL, NULL);
  CU_ASSERT(rc == 0 || rc == 4); /* 4: no gnuplot; the data were written */
  snprintf(path, sizeof path, "%s/sim_optimum.csv", figs);
  so = pk_read(path);
  CU_ASSERT(so && pk_lines(so) > 100 && !strstr(so, "nan"));
  free(so);
done:
  cJSON_Delete(j);
}

/* The output wear (sum over the wheels of T gamma, docs/comfort.md section 7) as an
 * objective: case02-short (degree 7, 30 m arc) at mesh_tol 0 with kind = integral
 * converges, to a curve CVODES confirms (measured 1.0e-3 relative at its 83 intervals),
 * that halves the starting curve's wear (measured 5552 against 10298 N m). */
static void test_wear_objective(void)
{
  static const char ini[] =
      "[problem]\nname = wear\n[route]\nradius = 600\ncant = 0.150\nlength = rule\n"
      "f_adm = 0.056\nstraight = 50\narc = 30\n[curve]\nfamily = polynomial\ndegree = 7\n"
      "initial = standard\n[boundary]\nk_end = 1/R\n[vehicle]\nmodel = wagon2\n"
      "parameters = ../vehicles/wagon2.ini\nspeed = 24.26\n[objective]\nkind = integral\n"
      "output = wear\n[collocation]\nmesh_tol = 0\n";
  char f[800], out[700], *so = NULL, *se = NULL;
  snprintf(f, sizeof f, "%s/zboinski2021/wear.ini", tree);
  snprintf(out, sizeof out, "%s/out_wear", dir);
  FILE *fp = fopen(f, "w");
  CU_ASSERT_PTR_NOT_NULL_FATAL(fp);
  fputs(ini, fp), fclose(fp);
  const char *args[] = {"solve", f, "--json", "--quiet", "-o", out, NULL};
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 0);
  cJSON *j = so ? cJSON_Parse(so) : NULL;
  TK_ASSERT_OR(j != NULL, done);
  CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(j, "status")->valuestring, "converged");
  CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(j, "objective_output")->valuestring, "wear");
  double o = cJSON_GetObjectItem(j, "objective")->valuedouble;
  double os = cJSON_GetObjectItem(j, "objective_simulated")->valuedouble;
  double o0 = cJSON_GetObjectItem(j, "objective_initial_simulated")->valuedouble;
  printf("\n    integral of wear %.6g N m (CVODES %.6g), starting curve %.6g\n", o, os, o0);
  CU_ASSERT(fabs(o - os) <= 2e-3 * os);
  CU_ASSERT(os > 0 && os < 0.7 * o0);
done:
  cJSON_Delete(j);
  free(so), free(se);
}

/* A solve stopped by the iteration limit: exit 1, and the last iterate is written,
 * marked not converged. */
static void test_failed_keeps_iterate(void)
{
  const char *f = variant("c2fail", "[collocation]\nscheme = trapezoidal\nmesh_tol = 0\nh_max = 2\n\n[solver]\nmax_iter = 2\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char out[700];
  snprintf(out, sizeof out, "%s/out_fail", dir);
  const char *args[] = {"solve", f, "--quiet", "-o", out, NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 1);
  CU_ASSERT_PTR_NOT_NULL(so && strstr(so, "max_iter"));
  cJSON *j = pk_summary(out);
  TK_ASSERT_OR(j != NULL, done);
  CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(j, "status")->valuestring, "max_iter");
  CU_ASSERT(cJSON_IsFalse(cJSON_GetObjectItem(j, "converged")));
  CU_ASSERT_EQUAL(cJSON_GetObjectItem(j, "iterations")->valueint, 2);
  CU_ASSERT_PTR_NOT_NULL(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "coefficients"), "A3"));
  CU_ASSERT(exists(out, "solution.csv"));
done:
  cJSON_Delete(j);
  free(so), free(se);
}

/* Two solves into one folder (issue 11, point 19): while another run holds the folder's
 * lock, solve refuses before solving (exit 3, the folder named). */
static void test_folder_lock(void)
{
  char out[700];
  snprintf(out, sizeof out, "%s/out_locked", dir);
  ro_error err;
  int fd = -1;
  CU_ASSERT_EQUAL_FATAL(ro_outdir_check(out, &err), RO_OK);
  CU_ASSERT_EQUAL_FATAL(ro_outdir_lock(out, &fd, &err), RO_OK);
  const char *args[] = {"solve", tk_path("problems/zboinski2021/case02.ini"), "--quiet", "-o",
                        out, NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 3);
  CU_ASSERT_PTR_NOT_NULL(se && strstr(se, "another railopt run is writing into this folder"));
  CU_ASSERT(!exists(out, "summary.json"));
  ro_outdir_unlock(fd);
  free(so), free(se);
}

/* --sensitivity with an unknown name, or route.length under length = rule: exit 2
 * before solving, the allowed names listed (docs/sensitivity.md). */
static void test_sensitivity_names(void)
{
  const char *bad[] = {"vehicle.speed,route.bogus", "route.length"};
  for (int k = 0; k < 2; k++) {
    const char *args[] = {"solve", tk_path("problems/zboinski2021/case02.ini"), "--quiet",
                          "--sensitivity", bad[k], NULL};
    char *so = NULL, *se = NULL;
    CU_ASSERT_EQUAL(pk_run(args, &so, &se), 2);
    CU_ASSERT_PTR_NOT_NULL(se && strstr(se, k ? "route.length: unknown parameter"
                                              : "route.bogus: unknown parameter"));
    CU_ASSERT_PTR_NOT_NULL(se && strstr(se, "(allowed: vehicle.speed, route.radius, route.cant, "
                                            "route.f_adm, wagon2.m_b"));
    CU_ASSERT_EQUAL(pk_lines(se), 1);
    free(so), free(se);
  }
}

static void test_bad_bound(void)
{
  const char *f = variant("c2badbound", "[constraints]\nno_such = 0, 1\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  const char *args[] = {"solve", f, "--quiet", NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 2);
  CU_ASSERT_PTR_NOT_NULL(se && strstr(se, "no_such: unknown quantity"));
  CU_ASSERT_EQUAL(se ? pk_lines(se) : 0, 1);
  free(so), free(se);
}

/* --check-derivatives: the default sample (the parameters' columns and a fixed-seed draw)
 * passes with progress on stderr, the worst entries named by state, node and defect;
 * --all differences every column; --quiet silences the progress; --all alone is refused. */
static void test_check_derivatives(void)
{
  const char *f = variant("c2check", "[collocation]\nscheme = trapezoidal\nmesh_tol = 0\nh_max = 20\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  const char *args[] = {"solve", f, "--check-derivatives", "--columns", "50", NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 0);
  CU_ASSERT_PTR_NOT_NULL(so && strstr(so, "Jacobian  PASS"));
  CU_ASSERT_PTR_NOT_NULL(so && strstr(so, "Hessian   PASS"));
  CU_ASSERT_PTR_NOT_NULL(so && strstr(so, "verdict   PASS"));
  CU_ASSERT_PTR_NOT_NULL(so && strstr(so, "drawn with seed"));
  CU_ASSERT_PTR_NOT_NULL(so && strstr(so, "defect "));          /* a row named */
  CU_ASSERT_PTR_NOT_NULL(so && strstr(so, " m\n           column")); /* its node */
  CU_ASSERT_PTR_NOT_NULL(se && strstr(se, "derivative check: 56 of 56 columns"));
  int n = 0, k = 0;
  CU_ASSERT(so && sscanf(strstr(so, ": ") + 2, "%d of %d", &k, &n) == 2 && k == 56 && n > 56);
  free(so), free(se);
  const char *a2[] = {"solve", f, "--check-derivatives", "--all", "--quiet", NULL};
  so = se = NULL;
  CU_ASSERT_EQUAL(pk_run(a2, &so, &se), 0);
  char want[64];
  snprintf(want, sizeof want, "%d of %d columns", n, n);
  CU_ASSERT_PTR_NOT_NULL(so && strstr(so, want));
  CU_ASSERT_PTR_NOT_NULL(so && strstr(so, "verdict   PASS"));
  CU_ASSERT_PTR_NULL(se && strstr(se, "derivative check:"));
  free(so), free(se);
  const char *a3[] = {"solve", f, "--all", NULL};
  so = se = NULL;
  CU_ASSERT_EQUAL(pk_run(a3, &so, &se), 2);
  CU_ASSERT_PTR_NOT_NULL(se && strstr(se, "--check-derivatives"));
  free(so), free(se);
}

/* A toy NLP for the check itself: g_i = x_i^2 x_{i+1} + sin x_i (i < n - 1), f = sum
 * x_i^3 / 3; its Jacobian with one entry wrong (bad_entry) or one left out of the
 * pattern (drop_entry).  Hessian of the Lagrangian: diagonal 2 x_i + lam_i (2 x_{i+1} -
 * sin x_i), off-diagonal (i + 1, i) 2 lam_i x_i. */
enum { TOY_N = 40, TOY_BAD = 10 };
static int bad_entry, drop_entry;

static int toy_f(void *d, const double *x, int nx, double *f)
{
  (void)d, (void)nx;
  *f = 0.0;
  for (int i = 0; i < TOY_N; i++) *f += x[i] * x[i] * x[i] / 3.0;
  return 0;
}

static int toy_grad(void *d, const double *x, int nx, double *g)
{
  (void)d, (void)nx;
  for (int i = 0; i < TOY_N; i++) g[i] = x[i] * x[i];
  return 0;
}

static int toy_g(void *d, const double *x, int nx, double *g)
{
  (void)d, (void)nx;
  for (int i = 0; i + 1 < TOY_N; i++) g[i] = x[i] * x[i] * x[i + 1] + sin(x[i]);
  return 0;
}

static int toy_jac_s(void *d, ro_int *r, ro_int *c)
{
  (void)d;
  int k = 0;
  for (int i = 0; i + 1 < TOY_N; i++) {
    r[k] = i, c[k++] = i;
    r[k] = i, c[k++] = (drop_entry && i == TOY_BAD) ? i : i + 1; /* a duplicate: dropped */
  }
  return 0;
}

static int toy_jac(void *d, const double *x, int nx, double *v)
{
  (void)d, (void)nx;
  int k = 0;
  for (int i = 0; i + 1 < TOY_N; i++) {
    v[k++] = 2 * x[i] * x[i + 1] + cos(x[i]);
    v[k++] = (drop_entry && i == TOY_BAD) ? 0.0 : x[i] * x[i] * (bad_entry && i == TOY_BAD ? 1.001 : 1.0);
  }
  return 0;
}

static int toy_hess_s(void *d, ro_int *r, ro_int *c)
{
  (void)d;
  int k = 0;
  for (int i = 0; i < TOY_N; i++) r[k] = i, c[k++] = i;
  for (int i = 0; i + 1 < TOY_N; i++) r[k] = i + 1, c[k++] = i;
  return 0;
}

static int toy_hess(void *d, const double *x, int nx, double of, const double *lam, int nl,
                    double *v)
{
  (void)d, (void)nx, (void)nl;
  int k = 0;
  for (int i = 0; i < TOY_N; i++) {
    v[k] = of * 2 * x[i];
    if (i + 1 < TOY_N) v[k] += lam[i] * (2 * x[i + 1] - sin(x[i]));
    k++;
  }
  for (int i = 0; i + 1 < TOY_N; i++) v[k++] = lam[i] * 2 * x[i];
  return 0;
}

/* Sampled columns differenced in groups: the correct toy passes with fewer groups than
 * columns; a wrong entry is found at its position, in a group as alone; an entry left
 * out of the pattern is counted. */
static void test_check_groups(void)
{
  ro_nlp nlp = {TOY_N, TOY_N - 1, 2 * (TOY_N - 1), 2 * TOY_N - 1, NULL, toy_f, toy_grad, toy_g,
                toy_jac_s, toy_jac, toy_hess_s, toy_hess, NULL, NULL};
  double x[TOY_N];
  for (int i = 0; i < TOY_N; i++) x[i] = 0.3 + 0.05 * i;
  const ro_int cols[] = {2, 3, 5, TOY_BAD + 1, 20, 30, 33}; /* 2 and 3 share rows */
  ro_error err;
  for (int group = 0; group < 2; group++) {
    ro_deriv_options o = {1e-12, 1e-9, cols, 7, group, NULL, NULL};
    ro_deriv_check c;
    bad_entry = drop_entry = 0;
    CU_ASSERT_EQUAL_FATAL(ro_nlp_check_derivatives_opt(&nlp, x, NULL, &o, &c, &err), RO_OK);
    CU_ASSERT(ro_deriv_check_passed(&c));
    CU_ASSERT_EQUAL(c.ncols, 7);
    CU_ASSERT(group ? c.ngroups == 2 : c.ngroups == 7);
    CU_ASSERT(c.jac_checked == 14 && c.hess_checked == 21);
    bad_entry = 1;
    CU_ASSERT_EQUAL_FATAL(ro_nlp_check_derivatives_opt(&nlp, x, NULL, &o, &c, &err), RO_OK);
    CU_ASSERT_FALSE(ro_deriv_check_passed(&c));
    CU_ASSERT(c.njac_top >= 1 && c.jac_top[0].row == TOY_BAD && c.jac_top[0].col == TOY_BAD + 1);
    CU_ASSERT(c.jac_failed == 1 && fabs(c.jac_top[0].rel - 1e-3) < 1e-5);
    bad_entry = 0, drop_entry = 1;
    CU_ASSERT_EQUAL_FATAL(ro_nlp_check_derivatives_opt(&nlp, x, NULL, &o, &c, &err), RO_OK);
    CU_ASSERT_FALSE(ro_deriv_check_passed(&c));
    CU_ASSERT_EQUAL(c.jac_missing, 1);
  }
  drop_entry = 0;
}

/* --mesh-study on a coarse trapezoidal mesh of case 2's short variant: both orders labelled, '-' and never "nan"
 * where none can be computed, and the printed orders are those of the printed
 * objectives. */
static void test_mesh_study(void)
{
  const char *f = short_variant("c2study", "[collocation]\nscheme = trapezoidal\nmesh_tol = 0\nh_max = 20\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  const char *args[] = {"solve", f, "--mesh-study", NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 0);
  TK_ASSERT_OR(so && strstr(so, "order(coll)") && strstr(so, "order(CVODES)"), done);
  CU_ASSERT_PTR_NULL(strstr(so, "nan"));
  double J[3], S[3], q = 0, qs = 0;
  char o1[16], o2[16];
  const char *line = strchr(so, '\n') + 1;
  for (int k = 0; k < 3 && line; k++) {
    CU_ASSERT_EQUAL(sscanf(line, "%*g %*g %*d %*s %*d %lg %lg %15s %15s", &J[k], &S[k], o1, o2), 4);
    if (k < 2) CU_ASSERT(strcmp(o1, "-") == 0 && strcmp(o2, "-") == 0);
    line = strchr(line, '\n');
    line = line ? line + 1 : NULL;
  }
  CU_ASSERT(sscanf(o1, "%lg", &q) == 1 && sscanf(o2, "%lg", &qs) == 1);
  CU_ASSERT_DOUBLE_EQUAL(q, log2(fabs(J[0] - J[1]) / fabs(J[1] - J[2])), 0.006);
  CU_ASSERT_DOUBLE_EQUAL(qs, log2(fabs(S[0] - S[1]) / fabs(S[1] - S[2])), 0.006);
done:
  free(so), free(se);
}

/* The text report of a mean_square solve echoes the problem, names the comfort measure
 * and its frame, and shows QF1 (mean |a_b| by CVODES) beside the objective. */
static void test_report_text(void)
{
  const char *f = variant("c2ms", "[collocation]\nscheme = trapezoidal\nmesh_tol = 0\nh_max = 20\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char *text = pk_read(f), *k = text ? strstr(text, "kind = mean_abs") : NULL;
  TK_ASSERT_OR(k, none);
  FILE *fp = fopen(f, "w");
  TK_ASSERT_OR(fp, none);
  fprintf(fp, "%.*skind = mean_square%s", (int)(k - text), text, k + strlen("kind = mean_abs"));
  fclose(fp);
  char out[700];
  snprintf(out, sizeof out, "%s/out_ms", dir);
  const char *args[] = {"solve", f, "--quiet", "-o", out, NULL};
  char *so = NULL, *se = NULL;
  pk_run(args, &so, &se);
  TK_ASSERT_OR(so, done);
  CU_ASSERT_PTR_NOT_NULL(strstr(so, "problem     "));
  CU_ASSERT_PTR_NOT_NULL(strstr(so, "R = 600 m, H = 0.15 m, v = 24.26 m/s, l0 = "));
  CU_ASSERT_PTR_NOT_NULL(strstr(so, "polynomial of degree 9"));
  CU_ASSERT_PTR_NOT_NULL(strstr(so, "comfort     measure a_b: car-body lateral acceleration"));
  CU_ASSERT_PTR_NOT_NULL(strstr(so, "objective   mean_square of a_b"));
  const char *q = strstr(so, "\nQF1         ");
  double qf1 = 0;
  CU_ASSERT(q && sscanf(q, "\nQF1 %lg m/s^2 = mean |a_b| (CVODES", &qf1) == 1 && qf1 > 0.005 && qf1 < 0.01);
done:
  free(so), free(se);
none:
  free(text);
}

/* --polish on a coarse mesh of case 2's short variant (degree 7, 30 m arc: 7 s CPU
 * against 27 s on case 2, plain build): the shooting from the collocation optimum converges, its
 * QF1 by CVODES is not above the collocation optimum's (it starts there and only accepts
 * decreases), its outputs are in DIR/polish; with a path bound --polish is refused
 * before anything is solved (exit 2, nothing written). */
static void test_polish(void)
{
  const char *f = short_variant("c2polish", "[collocation]\nscheme = trapezoidal\nmesh_tol = 0\nh_max = 2\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char out[700];
  snprintf(out, sizeof out, "%s/out_polish", dir);
  const char *args[] = {"solve", f, "--polish", "--json", "--quiet", "-o", out, NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 0);
  cJSON *j = so ? cJSON_Parse(so) : NULL;
  const cJSON *pol = cJSON_GetObjectItem(j, "polish");
  TK_ASSERT_OR(j && pol, done);
  CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(pol, "status")->valuestring, "converged");
  CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(pol, "method")->valuestring, "shooting-gradient");
  const cJSON *ist = cJSON_GetObjectItem(pol, "ipopt_status"); /* no "stalled" word */
  CU_ASSERT_PTR_NULL(cJSON_IsString(ist) ? strstr(ist->valuestring, "stalled") : "none");
  double jc = cJSON_GetObjectItem(j, "qf1_simulated")->valuedouble;
  double jp = cJSON_GetObjectItem(pol, "qf1_simulated")->valuedouble;
  CU_ASSERT(jp <= jc * (1 + 1e-9));
  /* the coarse mesh's error is removed: the polished QF1 is well below (h = 2 m: 2.2e-3) */
  CU_ASSERT(jp < jc * (1 - 1e-4));
  char sub[800];
  snprintf(sub, sizeof sub, "%s/polish", out);
  CU_ASSERT_TRUE(exists(sub, "summary.json"));
  CU_ASSERT_TRUE(exists(out, "summary.json"));
done:
  cJSON_Delete(j);
  free(so), free(se);
  const char *fb = variant("c2polishbound", "[collocation]\nscheme = trapezoidal\nmesh_tol = 0\nh_max = 2\n[constraints]\nu_1 = -0.0066, 0.0066\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(fb);
  snprintf(out, sizeof out, "%s/out_polish_bound", dir);
  const char *a2[] = {"solve", fb, "--polish", "--quiet", "-o", out, NULL};
  so = se = NULL;
  CU_ASSERT_EQUAL(pk_run(a2, &so, &se), 2);
  CU_ASSERT_PTR_NOT_NULL(se && strstr(se, "path bounds are not supported by shooting"));
  CU_ASSERT_FALSE(exists(out, "summary.json"));
  free(so), free(se);
}

/* Issue 11 point 1: u_1 within +-3.474 mm and dh within 1/1200, each feasible alone, on
 * R = 1200 m at 36 m/s.  The steady arc runs at u_1 = -3.4705 mm and the entry overshoots
 * it by at least 1.3 um whatever the curve when the ramp is held to 1/1200 (the phase's
 * least violation, docs/collocation.md 15.4); without the phase the solve diverged
 * (inf_du 1e10 after 41 iterations).  The phase must say so before solving and exit 1;
 * `feasibility = 0` must skip it. */
static void test_feasibility_conflict(void)
{
  const char *f = issue11_variant("i11feas", "[constraints]\nu_1 = -0.003474, 0.003474\n"
                                             "dh = -0.000833333, 0.000833333\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char out[700];
  snprintf(out, sizeof out, "%s/out_feas", dir);
  const char *args[] = {"solve", f, "--json", "--quiet", "-o", out, NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 1);
  cJSON *j = so ? cJSON_Parse(so) : NULL;
  const cJSON *F = cJSON_GetObjectItem(j, "feasibility");
  const cJSON *m = cJSON_GetObjectItem(F, "message");
  CU_ASSERT_STRING_EQUAL(cJSON_GetStringValue(cJSON_GetObjectItem(j, "status")), "infeasible");
  CU_ASSERT_TRUE(cJSON_IsTrue(cJSON_GetObjectItem(F, "conflict")));
  CU_ASSERT_EQUAL(cJSON_GetNumberValue(cJSON_GetObjectItem(j, "iterations")), 0);
  const char *t = cJSON_GetStringValue(m);
  CU_ASSERT_PTR_NOT_NULL(t && strstr(t, "i11feas.ini:") && strstr(t, "[constraints] u_1 = ")
                         && strstr(t, "more below lo") && strstr(t, "dh = ") ? t : NULL);
  double need = cJSON_GetNumberValue(cJSON_GetObjectItem(
      cJSON_GetObjectItem(cJSON_GetObjectItem(F, "violation"), "u_1"), "below_lo"));
  CU_ASSERT_TRUE(need > 5e-7 && need < 5e-6);  /* 1.7 um on the phase's 10 m mesh */
  CU_ASSERT_TRUE(exists(out, "summary.json"));
  cJSON_Delete(j);
  free(so), free(se);
  const char *g = issue11_variant("i11nofeas", "[constraints]\nu_1 = -0.003474, 0.003474\n"
                                               "dh = -0.000833333, 0.000833333\n"
                                               "[solver]\nfeasibility = 0\nmax_iter = 1\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(g);
  const char *a2[] = {"solve", g, "--json", "--quiet", "-o", out, NULL};
  so = se = NULL;
  CU_ASSERT_EQUAL(pk_run(a2, &so, &se), 1);
  j = so ? cJSON_Parse(so) : NULL;
  CU_ASSERT_TRUE(cJSON_IsNull(cJSON_GetObjectItem(j, "feasibility")));  /* false for j NULL */
  CU_ASSERT_STRING_EQUAL(cJSON_GetStringValue(cJSON_GetObjectItem(j, "status")), "max_iter");
  cJSON_Delete(j);
  free(so), free(se);
}

/* A bound the arc's steady state violates (case 2's front wheelset runs at u_1 =
 * -6.56 mm on the R = 600 m arc, docs/model.md section 13, whatever the transition):
 * the summary names it as the likely cause ("hint") and the solve stops before Ipopt
 * runs; a converged solve has none. */
static void test_bound_hint(void)
{
  const char *f = variant("c2hint", "[collocation]\nscheme = trapezoidal\nmesh_tol = 0\nh_max = 2\n[solver]\nmax_iter = 2\n"
                                    "[constraints]\nu_1 = -0.0065, 0.0065\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char out[700];
  snprintf(out, sizeof out, "%s/out_hint", dir);
  const char *args[] = {"solve", f, "--json", "--quiet", "-o", out, NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 1);
  cJSON *j = so ? cJSON_Parse(so) : NULL;
  TK_ASSERT_OR(j != NULL, first);
  const cJSON *h = cJSON_GetObjectItem(j, "hint");
  CU_ASSERT_TRUE(cJSON_IsString(h));
  CU_ASSERT_PTR_NOT_NULL(cJSON_IsString(h) && strstr(h->valuestring, "u_1") ? h : NULL);
  CU_ASSERT_PTR_NOT_NULL(cJSON_IsString(h) && strstr(h->valuestring, "probably infeasible") ? h : NULL);
  /* found before solving: no iteration, status infeasible (issue 11 point 2) */
  const cJSON *it = cJSON_GetObjectItem(j, "iterations"), *sj = cJSON_GetObjectItem(j, "status");
  CU_ASSERT_TRUE(cJSON_IsNumber(it) && it->valueint == 0);
  CU_ASSERT_TRUE(cJSON_IsString(sj) && strcmp(sj->valuestring, "infeasible") == 0);
first:
  cJSON_Delete(j);
  free(so), free(se);
  const char *g = variant("c2nohint", "[collocation]\nscheme = trapezoidal\nmesh_tol = 0\nh_max = 2\n[solver]\nmax_iter = 2\n"
                                      "[constraints]\nu_1 = -0.0070, 0.0070\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(g);
  const char *a2[] = {"solve", g, "--json", "--quiet", "-o", out, NULL};
  so = se = NULL;
  pk_run(a2, &so, &se);
  j = so ? cJSON_Parse(so) : NULL;
  CU_ASSERT_PTR_NOT_NULL(j);
  CU_ASSERT_TRUE(cJSON_IsNull(cJSON_GetObjectItem(j, "hint")));  /* false for j NULL */
  cJSON_Delete(j);
  free(so), free(se);
}

/* The coarse case 2 stopped after 2 iterations: every file written, in a second. */
#define QUICK "[collocation]\nscheme = trapezoidal\nmesh_tol = 0\nh_max = 2\n[solver]\nmax_iter = 2\n"

static void put(const char *d, const char *name, const char *text)
{
  CU_ASSERT_PTR_NOT_NULL(pk_write(d, name, text));
}

/* Issue 11, 13: a new run that fails at its first CSV leaves no summary.json (the commit
 * marker, written last) beside the previous run's files, and none of them either; the
 * temporary file of a killed run is removed. */
static void test_no_mixed_runs(void)
{
  const char *f = variant("c2mix", QUICK);
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char out[700], blocker[800];
  snprintf(out, sizeof out, "%s/out_mix", dir);
  snprintf(blocker, sizeof blocker, "%s/solution.csv", out);
  CU_ASSERT_EQUAL_FATAL(mkdir(out, 0777), 0);
  CU_ASSERT_EQUAL_FATAL(mkdir(blocker, 0777), 0);  /* a folder: its rename fails, even as root */
  put(blocker, "x", "x\n");
  put(out, "summary.json", "{\"status\": \"converged\", \"old\": true}\n");
  put(out, "history.csv", "old\n");
  put(out, "simulation.csv", "old\n");
  put(out, ".summary.json.Ab12Cd", "{\n");  /* left by a killed writer */
  const char *args[] = {"solve", f, "--json", "--quiet", "-o", out, NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 3);
  CU_ASSERT_PTR_NOT_NULL(se && strstr(se, "solution.csv"));
  struct stat sb;
  char p[900];
  const char *gone[] = {"summary.json", "history.csv", "simulation.csv", ".summary.json.Ab12Cd"};
  for (int k = 0; k < 4; k++) {
    snprintf(p, sizeof p, "%s/%s", out, gone[k]);
    CU_ASSERT_NOT_EQUAL(stat(p, &sb), 0);
  }
  free(so), free(se);
}

/* Issue 11, 19: an output folder that cannot be written is found before the solve:
 * exit 3, no report. */
static void test_unwritable_output(void)
{
  const char *f = variant("c2unwr", QUICK);
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char out[700];
  put(dir, "plainfile", "x\n");
  snprintf(out, sizeof out, "%s/plainfile/sub", dir);
  const char *args[] = {"solve", f, "-o", out, NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 3);
  CU_ASSERT_EQUAL(so ? pk_lines(so) : -1, 0);       /* nothing solved, nothing reported */
  CU_ASSERT_EQUAL(se ? pk_lines(se) : -1, 1);
  CU_ASSERT_PTR_NOT_NULL(se && strstr(se, "plainfile") ? se : NULL);
  free(so), free(se);
}

/* Issue 11, 7: summary.json names the problem by an absolute path, so `railopt plot DIR`
 * works from another folder; a missing problem file names --problem. */
static void test_plot_elsewhere(void)
{
  CU_ASSERT_PTR_NOT_NULL_FATAL(variant("c2plot", QUICK));
  char out[700], cwd[700];
  snprintf(out, sizeof out, "%s/out_plot", dir);
  CU_ASSERT_PTR_NOT_NULL_FATAL(getcwd(cwd, sizeof cwd));
  CU_ASSERT_EQUAL_FATAL(chdir(tree), 0);
  const char *args[] = {"solve", "zboinski2021/c2plot.ini", "--quiet", "-o", out, NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 1);  /* 2 iterations: not converged */
  free(so), free(se);
  cJSON *j = pk_summary(out);
  const cJSON *file = j ? cJSON_GetObjectItem(j, "file") : NULL;
  CU_ASSERT_TRUE(cJSON_IsString(file) && file->valuestring[0] == '/');
  cJSON_Delete(j);
  CU_ASSERT_EQUAL(chdir(dir), 0);                /* another folder */
  const char *plot[] = {"plot", out, "--format", "svg", NULL};
  int rc = pk_run(plot, &so, &se);
  CU_ASSERT(rc == 0 || rc == 4);                 /* 4: no gnuplot; the data were read */
  if (rc != 0 && rc != 4) fprintf(stderr, "%s", se ? se : "");
  free(so), free(se);
  char moved[800];
  snprintf(moved, sizeof moved, "%s/zboinski2021/c2plot.ini", tree);
  CU_ASSERT_EQUAL(remove(moved), 0);
  CU_ASSERT_EQUAL(pk_run(plot, &so, &se), 3);  /* an unreadable problem file: I/O */
  CU_ASSERT_PTR_NOT_NULL(se && strstr(se, "--problem") ? se : NULL);
  free(so), free(se);
  CU_ASSERT_EQUAL(chdir(cwd), 0);
}

/* Issue 11, 16: stdout is the JSON only, whatever Ipopt prints; options that would be
 * ignored together are refused.  Ipopt's list of options shows railopt's MUMPS settings
 * (docs/collocation.md 9: no weighted matching). */
static void test_json_only(void)
{
  const char *f = variant("c2loud", QUICK "print_level = 5\n[ipopt]\nprint_user_options = yes\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char out[700];
  snprintf(out, sizeof out, "%s/out_loud", dir);
  const char *args[] = {"solve", f, "--json", "--quiet", "-o", out, NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 1);
  cJSON *j = so ? cJSON_Parse(so) : NULL;
  CU_ASSERT_PTR_NOT_NULL(j);
  CU_ASSERT_PTR_NOT_NULL(se && strstr(se, "Ipopt") ? se : NULL);  /* Ipopt's log: stderr */
  CU_ASSERT_PTR_NOT_NULL(se && strstr(se, "mumps_permuting_scaling = 0 ") ? se : NULL);
  cJSON_Delete(j);
  free(so), free(se);
  const char *g = variant("c2badopt", "[ipopt]\nno_such_option = 3\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(g);
  const char *a2[] = {"solve", g, "--json", "--quiet", "-o", out, NULL};
  CU_ASSERT_EQUAL(pk_run(a2, &so, &se), 2);
  CU_ASSERT_EQUAL(so ? pk_lines(so) : -1, 0);
  free(so), free(se);
  const char *combos[][8] = {{"solve", f, "--mesh-study", "--json", NULL},
                             {"solve", f, "--mesh-study", "-o", out, NULL},
                             {"solve", f, "--check-derivatives", "--mesh-study", "--polish", NULL},
                             {"solve", f, "--check-derivatives", "--json", NULL}};
  for (int k = 0; k < 4; k++) {
    CU_ASSERT_EQUAL(pk_run(combos[k], &so, &se), 2);
    CU_ASSERT_PTR_NOT_NULL(se && strstr(se, "cannot be combined") ? se : NULL);
    CU_ASSERT_EQUAL(so ? pk_lines(so) : -1, 0);
    free(so), free(se);
  }
}

/* Issue 11, 14: Ipopt's file options are refused from a problem file (file:line, exit 2)
 * unless --allow-ipopt-files; then their paths are taken from the problem's folder. */
static void test_ipopt_files(void)
{
  const char *keys[] = {"[ipopt]\noutput_file = ipopt_c2.log\n",
                        "[ipopt]\noption_file_name = my.opt\n"};
  for (int k = 0; k < 2; k++) {
    const char *f = variant("c2file", keys[k]);
    CU_ASSERT_PTR_NOT_NULL_FATAL(f);
    const char *args[] = {"solve", f, "--quiet", NULL};
    char *so = NULL, *se = NULL;
    CU_ASSERT_EQUAL(pk_run(args, &so, &se), 2);
    CU_ASSERT_PTR_NOT_NULL(se && strstr(se, "c2file.ini:") && strstr(se, "--allow-ipopt-files") ? se : NULL);
    CU_ASSERT_EQUAL(se ? pk_lines(se) : -1, 1);
    free(so), free(se);
  }
  const char *f = variant("c2file", QUICK "[ipopt]\noutput_file = ipopt_c2.log\n");
  char out[700], log[800];
  snprintf(out, sizeof out, "%s/out_file", dir);
  snprintf(log, sizeof log, "%s/zboinski2021/ipopt_c2.log", tree);
  const char *args[] = {"solve", f, "--quiet", "--allow-ipopt-files", "-o", out, NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 1);
  struct stat sb;
  CU_ASSERT_EQUAL(stat(log, &sb), 0);  /* beside the problem file, not in the working folder */
  free(so), free(se);
}

/* Ctrl-C and time_limit inside one long iteration (issue 11 point 1c): RAILOPT_TEST_STALL
 * makes the gradient callback after iteration 0 sleep 60 s, ignoring the stop flag, as a
 * long MUMPS factorisation does (docs/testing.md).  The watchdog gives up waiting 2 s
 * (CLI_WATCH_GRACE) after the limit or the Ctrl-C and writes the last iterate: a
 * complete summary.json, not converged, with the iterate's curve re-simulated. */
#define STALL_PROBLEM "[collocation]\nscheme = trapezoidal\nmesh_tol = 0\nh_max = 2\n"

static double wall_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double num(const cJSON *o, const char *key)
{
  const cJSON *v = cJSON_GetObjectItem(o, key);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* The summary of a solve the watchdog gave up on: status, the last iterate's curve (moved
 * from the start, boundary condition held), its CVODES objective, and the files. */
static void check_abandoned(const char *out, const char *status)
{
  cJSON *j = pk_summary(out);
  TK_ASSERT_OR(j != NULL, done);
  CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(j, "status")->valuestring, status);
  CU_ASSERT(cJSON_IsFalse(cJSON_GetObjectItem(j, "converged")));
  const char *ist = cJSON_GetObjectItem(j, "ipopt_status")->valuestring;
  CU_ASSERT_PTR_NOT_NULL(ist && strstr(ist, "did not return") && strstr(ist, "iterate 1") ? ist : NULL);
  const cJSON *A = cJSON_GetObjectItem(j, "coefficients"), *A0 = cJSON_GetObjectItem(j, "initial_coefficients");
  double moved = 0.0;
  for (int k = 3; k <= 9; k++) {
    char key[8];
    snprintf(key, sizeof key, "A%d", k);
    CU_ASSERT(isfinite(num(A, key)));
    moved = fmax(moved, fabs(num(A, key) - num(A0, key)));
  }
  CU_ASSERT(moved > 1e-3); /* iterate 1, not the starting curve */
  CU_ASSERT(fabs(num(cJSON_GetObjectItem(j, "bc_residuals"), "k(l0)")) <= 1e-14);
  CU_ASSERT(num(j, "objective_simulated") > 0);
  CU_ASSERT(exists(out, "simulation.csv") && exists(out, "history.csv"));
done:
  cJSON_Delete(j);
}

static void test_stall_time_limit(void)
{
  const char *f = variant("c2stall", STALL_PROBLEM "[solver]\ntime_limit = 2\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char out[700], *so = NULL, *se = NULL;
  snprintf(out, sizeof out, "%s/out_stall", dir);
  const char *args[] = {"solve", f, "--quiet", "-o", out, NULL};
  setenv("RAILOPT_TEST_STALL", "60", 1);
  double t0 = wall_now();
  int rc = pk_run(args, &so, &se);
  double dt = wall_now() - t0;
  unsetenv("RAILOPT_TEST_STALL");
  printf("\n  time_limit 2 s with a 60 s stall: exit after %.2f s\n", dt);
  CU_ASSERT_EQUAL(rc, 1);
  CU_ASSERT(dt < 15.0); /* limit 2 s + grace 2 s + start and re-simulation (~2 s) */
  check_abandoned(out, "time_limit");
  free(so), free(se);
}

static void test_stall_sigint(void)
{
  const char *f = variant("c2stalli", STALL_PROBLEM);
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char out[700], *so = NULL, *se = NULL;
  snprintf(out, sizeof out, "%s/out_stalli", dir);
  const char *args[] = {"solve", f, "-o", out, NULL};
  double dt;
  setenv("RAILOPT_TEST_STALL", "60", 1);
  int rc = pk_run_interrupt(args, "\n   0 ", 1.0, &so, &se, &dt); /* in the stall */
  unsetenv("RAILOPT_TEST_STALL");
  printf("\n  Ctrl-C during a 60 s stall: exit after %.2f s\n", dt);
  CU_ASSERT_EQUAL(rc, 1);
  CU_ASSERT(dt < 10.0); /* grace 2 s + re-simulation (~1 s) */
  CU_ASSERT_PTR_NOT_NULL(so && strstr(so, "status      interrupted") ? so : NULL);
  check_abandoned(out, "interrupted");
  free(so), free(se);
}

/* A stall to 3.5 s after the start against time_limit = 3: the gradient callback after it
 * finds the limit passed and fails, before the watchdog's 2 s of grace run out; the solve
 * returns by itself with status time_limit (not Ipopt's evaluation error), full result. */
static void test_stall_callback(void)
{
  const char *f = variant("c2stallc", STALL_PROBLEM "[solver]\ntime_limit = 3\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char out[700], *so = NULL, *se = NULL;
  snprintf(out, sizeof out, "%s/out_stallc", dir);
  const char *args[] = {"solve", f, "--quiet", "--json", "-o", out, NULL};
  setenv("RAILOPT_TEST_STALL", "3.5", 1);
  int rc = pk_run(args, &so, &se);
  unsetenv("RAILOPT_TEST_STALL");
  CU_ASSERT_EQUAL(rc, 1);
  cJSON *j = so ? cJSON_Parse(so) : NULL;
  TK_ASSERT_OR(j != NULL, done);
  CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(j, "status")->valuestring, "time_limit");
  const char *ist = cJSON_GetObjectItem(j, "ipopt_status")->valuestring;
  CU_ASSERT_PTR_NOT_NULL(ist && strstr(ist, "time limit, found in a callback") ? ist : NULL);
  CU_ASSERT(isfinite(num(j, "kkt_error")));  /* the returned solve's own checks */
  CU_ASSERT(exists(out, "solution.csv"));
done:
  cJSON_Delete(j);
  free(so), free(se);
}

int main(void)
{
  CU_TestInfo tests[] = {{"converged: JSON and files", test_converged},
                         {"mean_square of a_p converges", test_mean_square_converges},
                         {"integral of wear converges", test_wear_objective},
                         {"scenarios in --json", test_scenarios_json},
                         {"iteration limit: exit 1, last iterate written", test_failed_keeps_iterate},
                         {"unknown bound quantity: exit 2, one line", test_bad_bound},
                         {"--sensitivity: unknown name, exit 2", test_sensitivity_names},
                         {"one run per output folder: exit 3", test_folder_lock},
                         {"--check-derivatives", test_check_derivatives},
                         {"derivative check in groups of columns", test_check_groups},
                         {"--mesh-study: both orders, '-' where none", test_mesh_study},
                         {"text report: problem, comfort measure, QF1", test_report_text},
                         {"--polish: shooting from the optimum", test_polish},
                         {"a bound infeasible on the arc: hint", test_bound_hint},
                         {"bounds that cannot hold together: feasibility phase", test_feasibility_conflict},
                         {"a failed write leaves no summary beside old files", test_no_mixed_runs},
                         {"unwritable -o: exit 3 before solving", test_unwritable_output},
                         {"plot DIR from another folder", test_plot_elsewhere},
                         {"--json: stdout is JSON only; ignored combinations refused", test_json_only},
                         {"Ipopt's file options need --allow-ipopt-files", test_ipopt_files},
                         {"time_limit inside a long iteration: last iterate in seconds", test_stall_time_limit},
                         {"Ctrl-C inside a long iteration: last iterate in seconds", test_stall_sigint},
                         {"time_limit found in a callback: status time_limit", test_stall_callback},
                         CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"solve cli", setup, cleanup, NULL, NULL, tests}, CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
