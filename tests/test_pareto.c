/* Pareto fronts (`railopt pareto`, pareto.h; docs/collocation.md section 17) on the short
 * case 2 (tests/data/case02-short.ini) on a coarse trapezoidal mesh: the epsilon front
 * on max |dh| is monotone (the objective does not increase as the bound loosens) and
 * holds its bound; every warm-started point equals a cold solve of the same problem;
 * the iterations warm and cold are printed (the speed point's asserted <= 1.25 x); bad ranges,
 * names and quantities give exit 2; without gnuplot exit 4 with the table written.
 * Reference values: the cold solves of this run. */
#include "pkit.h"
#include "testkit.h"
#include "railopt/railopt.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static ro_problem base;
static const char *dir;
static char file[800];

/* The coarse mesh of every solve here: one trapezoidal NLP, h 3 m. */
static void coarse(ro_problem *p)
{
  p->mesh.scheme = RO_SCHEME_TRAPEZOIDAL;
  p->mesh.h_max = p->mesh.h_min = 3.0;
  p->mesh.tol = 0.0;
  p->solver.progress = 0;
}

/* The problem as a file for the command: DIR/x/y/c.ini, its vehicle at
 * DIR/problems/vehicles (the file's own relative path). */
static int write_file(void)
{
  char sub[700], src[700];
  snprintf(sub, sizeof sub, "%s/problems", dir);
  if (mkdir(sub, 0777) != 0 || pk_case_tree(sub) != 0) return 1;
  snprintf(sub, sizeof sub, "%s/x", dir);
  if (mkdir(sub, 0777) != 0) return 1;
  snprintf(sub, sizeof sub, "%s/x/y", dir);
  if (mkdir(sub, 0777) != 0) return 1;
  snprintf(src, sizeof src, "%s", tk_path("tests/data/case02-short.ini"));
  snprintf(file, sizeof file, "%s/c.ini", sub);
  char *text = pk_read(src);
  FILE *fp = text ? fopen(file, "w") : NULL;
  if (fp) fprintf(fp, "%s\n[collocation]\nscheme = trapezoidal\nmesh_tol = 0\nh_max = 3\n", text);
  free(text);
  return fp && fclose(fp) == 0 ? 0 : 1;
}

static int setup(void)
{
  ro_error err;
  if (ro_problem_load(tk_path("tests/data/case02-short.ini"), &base, &err) != RO_OK) {
    printf("%s\n", err.msg);
    return 1;
  }
  coarse(&base);
  dir = pk_tmpdir("pareto");
  return dir ? write_file() : 1;
}

static int cleanup(void) { return pk_rmtree(dir) == 0 ? 0 : 1; }

/* max |dh| of a solve's collocation solution (NaN: no such output). */
static double max_dh(const ro_design_result *r)
{
  for (ro_int j = 0; j < r->traj.ny; j++) {
    if (strcmp(r->traj.y_names[j], "dh") != 0) continue;
    double m = 0.0;
    for (ro_int i = 0; i < r->traj.n; i++) m = fmax(m, fabs(r->traj.y[i * r->traj.ny + j]));
    return m;
  }
  return NAN;
}

/* The cold solve of the speed front's warm point (25 m/s), kept for test_mapped_mesh. */
static ro_design_result cold25;

/* A cold solve of point pt of spec s, written out here again: the parameter set, or
 * the bound -eps <= dh <= eps appended (the file has none); its result into keep (NULL:
 * cleared).  Returns its iterations. */
static int check_cold(const ro_pareto_spec *s, const ro_pareto_point *pt, ro_int ncoef,
                      ro_design_result *keep)
{
  static ro_problem q;
  ro_error err;
  q = base;
  if (s->mode == RO_PARETO_PARAM) {
    CU_ASSERT_EQUAL_FATAL(ro_problem_param_set(&q, s->name, pt->value, &err), RO_OK);
  } else {
    ro_bound_spec *b = &q.bounds[q.nbounds++];
    snprintf(b->name, sizeof b->name, "%s", s->name);
    b->lo = -pt->value, b->hi = pt->value, b->line = 0;
  }
  ro_design_result r;
  CU_ASSERT_EQUAL_FATAL(ro_design_solve(&q, NULL, NULL, NULL, &r, &err), RO_OK);
  CU_ASSERT_FATAL(r.converged);
  double dA = 0.0, size = 1.0;
  const ro_solve_outcome *o = &pt->outcome;
  for (ro_int i = 0; i < ncoef; i++) dA = fmax(dA, fabs(r.A[i] - o->A[i])), size = fmax(size, fabs(r.A[i]));
  printf("\n    %s = %.6g: warm %d iterations, cold %d; objective rel. diff %.2e, coefficients %.2e",
         s->name, pt->value, o->iterations, r.info.iterations,
         fabs(o->objective - r.objective) / r.objective, dA / size);
  CU_ASSERT(fabs(o->objective - r.objective) <= 1e-6 * r.objective);
  CU_ASSERT(fabs(o->objective_sim - r.objective_sim) <= 1e-6 * r.objective_sim);
  CU_ASSERT(dA <= 1e-4 * size);
  int it = r.info.iterations;
  if (keep) *keep = r;
  else ro_design_result_clear(&r);
  return it;
}

/* The epsilon front on max |dh| at 0.88, 0.96 and 1.04 of the unconstrained optimum's M
 * (the bound cannot be below H / l0 = 0.848 M, the mean gradient of the ramp). */
static void test_epsilon_front(void)
{
  ro_error err;
  ro_design_result r;
  CU_ASSERT_EQUAL_FATAL(ro_design_solve(&base, NULL, NULL, NULL, &r, &err), RO_OK);
  double M = max_dh(&r), J = r.objective;
  ro_design_result_clear(&r);
  CU_ASSERT_FATAL(r.converged && isfinite(M) && M > 0);
  static ro_pareto f;
  ro_pareto_spec s = {RO_PARETO_EPSILON, "dh", 0.88 * M, 1.04 * M, 0.08 * M, 0, 0};
  CU_ASSERT_EQUAL_FATAL(ro_pareto_run(&base, &s, NULL, NULL, &f, &err), RO_OK);
  CU_ASSERT_EQUAL_FATAL(f.npoints, 3);
  for (int k = 0; k < 3; k++) {
    const ro_pareto_point *pt = &f.pt[k];
    const ro_solve_outcome *o = &pt->outcome;
    CU_ASSERT(o->converged && pt->warm == (k > 0));
    CU_ASSERT(pt->max_abs <= pt->value * (1 + 1e-6));       /* the bound holds */
    CU_ASSERT(o->objective >= J * (1 - 1e-7));              /* no better than unconstrained */
    CU_ASSERT(isfinite(o->qf1_sim) && fabs(o->qf1_sim - o->objective_sim) <= 1e-12);
    if (k) CU_ASSERT(o->objective <= f.pt[k - 1].outcome.objective * (1 + 1e-7)); /* monotone */
  }
  CU_ASSERT(f.pt[0].outcome.objective > J * (1 + 1e-4));  /* the tight bound binds */
  CU_ASSERT(fabs(f.pt[2].outcome.objective - J) <= 1e-6 * J); /* the loose one does not */
  printf("\n    unconstrained: QF1 %.10g, max |dh| %.6g", J, M);
  for (int k = 1; k < 3; k++) check_cold(&s, &f.pt[k], f.ncoef, NULL);
}

/* A parameter front: vehicle.speed 24 and 25, the second point warm, started at the
 * barrier parameter RO_PARETO_WARM_MU: at most 1.25 x the cold iterations (measured 17
 * against 16; 32 at the re-solve's mu 1e-9, docs/collocation.md section 17.2). */
static void test_param_front(void)
{
  ro_error err;
  static ro_pareto f;
  ro_pareto_spec s = {RO_PARETO_PARAM, "vehicle.speed", 24.0, 25.0, 1.0, 0, 0};
  CU_ASSERT_EQUAL_FATAL(ro_pareto_run(&base, &s, NULL, NULL, &f, &err), RO_OK);
  CU_ASSERT_EQUAL_FATAL(f.npoints, 2);
  CU_ASSERT(f.pt[0].outcome.converged && f.pt[1].outcome.converged);
  CU_ASSERT(!f.pt[0].warm && f.pt[1].warm);
  CU_ASSERT(isnan(f.pt[1].max_abs));
  int cold = check_cold(&s, &f.pt[1], f.ncoef, &cold25);
  CU_ASSERT(4 * f.pt[1].outcome.iterations <= 5 * cold);
}

/* The secant predictor (docs/collocation.md section 17.4): the speed front 23, 24, 25 with
 * and without it.  Point 3 starts from the line through points 1 and 2's curves, which is
 * nearer its optimum than point 2's curve, and converges to the same optimum (the same NLP:
 * mesh_tol 0, the problem's own mesh).  The iterations are printed, not asserted: 13
 * against 17 in one build, 14 against 14 in another (section 17.4; Ipopt's counts move
 * with rounding, section 9). */
static void test_predictor(void)
{
  ro_error err;
  static ro_pareto f[2];
  for (int k = 0; k < 2; k++) {
    ro_pareto_spec s = {RO_PARETO_PARAM, "vehicle.speed", 23.0, 25.0, 1.0, 0, !k};
    CU_ASSERT_EQUAL_FATAL(ro_pareto_run(&base, &s, NULL, NULL, &f[k], &err), RO_OK);
    CU_ASSERT_EQUAL_FATAL(f[k].npoints, 3);
    CU_ASSERT_FATAL(f[k].pt[1].outcome.converged && f[k].pt[2].outcome.converged);
  }
  const ro_pareto_point *pa = &f[0].pt[2], *pb = &f[1].pt[2];
  const ro_solve_outcome *a = &pa->outcome, *b = &pb->outcome;
  CU_ASSERT(!f[0].pt[1].predicted && pa->predicted && !pb->predicted);
  double dA = 0.0, size = 1.0;
  for (ro_int i = 0; i < f[0].ncoef; i++)
    dA = fmax(dA, fabs(a->A[i] - b->A[i])), size = fmax(size, fabs(b->A[i]));
  printf("\n    25 m/s: %d iterations from the predictor, %d from 24 m/s's curve; objective "
         "rel. diff %.2e, coefficients %.2e", a->iterations, b->iterations,
         fabs(a->objective - b->objective) / b->objective, dA / size);
  double dp = 0.0, dn = 0.0; /* the secant's and the neighbour's distance to the optimum */
  for (ro_int i = 0; i < f[0].ncoef; i++) {
    double sec = 2.0 * f[0].pt[1].outcome.A[i] - f[0].pt[0].outcome.A[i]; /* equal steps */
    dp = fmax(dp, fabs(sec - b->A[i])), dn = fmax(dn, fabs(f[1].pt[1].outcome.A[i] - b->A[i]));
  }
  printf("; start to optimum: secant %.2e, neighbour %.2e", dp, dn);
  CU_ASSERT(dp < dn); /* measured 1.16e-2 against 2.20e-2 */
  CU_ASSERT(fabs(a->objective - b->objective) <= 1e-6 * b->objective);
  CU_ASSERT(fabs(a->objective_sim - b->objective_sim) <= 1e-6 * b->objective_sim);
  CU_ASSERT(dA <= 1e-4 * size);
}

/* RO_WARM_MESH_MAPPED (the warm points of a front that refines): the neighbour's final
 * mesh mapped onto the new route (here l0 follows the speed through the rule), not the
 * problem's own mesh, and the optimum of that NLP.  From the cold solve at 25 m/s of
 * test_param_front to 24 m/s. */
static void test_mapped_mesh(void)
{
  static ro_problem q;
  ro_error err;
  ro_design_result *r0 = &cold25, r1;
  CU_ASSERT_FATAL(r0->converged && r0->warm != NULL);
  q = base;
  CU_ASSERT_EQUAL_FATAL(ro_problem_param_set(&q, "vehicle.speed", 25.0, &err), RO_OK);
  double l00 = q.route.l0;
  CU_ASSERT_EQUAL_FATAL(ro_problem_param_set(&q, "vehicle.speed", 24.0, &err), RO_OK);
  double l01 = q.route.l0;
  CU_ASSERT_FATAL(fabs(l01 - l00) > 1.0);
  ro_design_options o = {.warm = r0->warm, .warm_mesh = RO_WARM_MESH_MAPPED};
  CU_ASSERT_FATAL(ro_design_solve(&q, &o, NULL, NULL, &r1, &err) == RO_OK && r1.converged);
  CU_ASSERT_EQUAL_FATAL(r1.sizes.nnodes, r0->sizes.nnodes);
  const ro_warm_start *a = r0->warm, *b = r1.warm; /* their routes' breakpoints */
  CU_ASSERT_EQUAL_FATAL(a->nbreak, b->nbreak);
  double dmax = 0.0, own = 0.0;
  for (ro_int k = 0; k < r0->sizes.nnodes; k++) {
    double s = r0->final_nodes[k];
    ro_int j = 0;
    while (j + 2 < a->nbreak && s > a->breaks[j + 1]) j++;
    double t = (s - a->breaks[j]) / (a->breaks[j + 1] - a->breaks[j]);
    double m = b->breaks[j] + t * (b->breaks[j + 1] - b->breaks[j]); /* affine per piece */
    dmax = fmax(dmax, fabs(r1.final_nodes[k] - m));
    own = fmax(own, fabs(r1.final_nodes[k] - s)); /* nodes moved at all */
  }
  printf("\n    mapped mesh: %d nodes, max |node - mapped| %.1e m, moved up to %.3g m; %d "
         "iterations warm", (int)r0->sizes.nnodes, dmax, own, r1.info.iterations);
  CU_ASSERT(dmax <= 1e-9 * (b->breaks[b->nbreak - 1] - b->breaks[0]));
  CU_ASSERT(own > 1.0);
  ro_design_result_clear(r0);
  ro_design_result_clear(&r1);
}

/* The range parser: each bad range refused with its reason. */
static void test_parse(void)
{
  static const char *const bad[][2] = {
      {"vehicle.speed", "no '='"},          {"vehicle.speed=20:40", "three numbers"},
      {"vehicle.speed=20:40:0", "step 0"}, {"vehicle.speed=20:40:-10", "away from TO"},
      {"vehicle.speed=a:40:10", "three numbers"}, {"=1:2:1", "empty"},
      {"vehicle.speed=0:100:1", "too many"}, {"vehicle.speed=1:2:1x", "three numbers"}};
  for (int k = 0; k < 8; k++) {
    ro_pareto_spec s = {RO_PARETO_PARAM, "", 0, 0, 0, 0, 0};
    ro_error err;
    CU_ASSERT_EQUAL(ro_pareto_spec_parse(bad[k][0], &s, &err), RO_ERR_INPUT);
    CU_ASSERT(strstr(err.msg, bad[k][1]) && strstr(err.msg, "allowed"));
  }
  ro_pareto_spec s = {RO_PARETO_EPSILON, "", 0, 0, 0, 0, 0};
  ro_error err;
  CU_ASSERT_EQUAL(ro_pareto_spec_parse("dh=0:0.002:0.001", &s, &err), RO_ERR_INPUT);
  CU_ASSERT(strstr(err.msg, "eps > 0") != NULL);
  CU_ASSERT_EQUAL(ro_pareto_spec_parse("dh=0.003:0.001:-0.001", &s, &err), RO_OK);
  CU_ASSERT_EQUAL(ro_pareto_npoints(&s), 3);
  CU_ASSERT(strcmp(s.name, "dh") == 0 && s.from == 0.003 && s.to == 0.001);
  s.mode = RO_PARETO_PARAM;
  CU_ASSERT_EQUAL(ro_pareto_spec_parse("vehicle.speed=20:40:10", &s, &err), RO_OK);
  CU_ASSERT_EQUAL(ro_pareto_npoints(&s), 3);
  CU_ASSERT_EQUAL(ro_pareto_spec_parse("vehicle.speed=20:20:0", &s, &err), RO_OK);
  CU_ASSERT_EQUAL(ro_pareto_npoints(&s), 1);
}

/* The command: bad ranges, names, quantities and option sets give exit 2, one line. */
static void test_cli_bad(void)
{
  char out[700];
  snprintf(out, sizeof out, "%s/bad", dir);
  const char *bad[][3] = {{"--param", "vehicle.speed=20:40:-10", "away from TO"},
                          {"--param", "vehicle.speed=20:40", "FROM:TO:STEP"},
                          {"--param", "route.nosuch=1:2:1", "unknown parameter"},
                          {"--epsilon", "dh=0:0.002:0.001", "eps > 0"},
                          {"--epsilon", "nosuch=0.1:0.2:0.1", "nosuch"}};
  for (int k = 0; k < 5; k++) {
    const char *args[] = {"pareto", file, bad[k][0], bad[k][1], "-o", out, "--no-plot", NULL};
    char *so = NULL, *se = NULL;
    CU_ASSERT_EQUAL(pk_run(args, &so, &se), 2);
    CU_ASSERT(se && strstr(se, bad[k][2]) && pk_lines(se) == 1);
    if (se && !strstr(se, bad[k][2])) printf("\n    %s", se);
    free(so), free(se);
  }
  const char *both[] = {"pareto", file, "--param", "vehicle.speed=20:20:1", "--epsilon",
                        "dh=0.1:0.1:1", NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(both, &so, &se), 2);
  CU_ASSERT(se && strstr(se, "exactly one"));
  free(so), free(se);
}

/* Without gnuplot: exit 4, the message says so, the table and the script are written
 * (--predictor accepted; one point, so none predicted). */
static void test_cli_no_gnuplot(void)
{
  char out[700], path[800];
  snprintf(out, sizeof out, "%s/front", dir);
  const char *args[] = {"pareto", file, "--param", "vehicle.speed=24.26:24.26:1", "-o", out,
                        "--gnuplot", "/nonexistent/gnuplot", "--quiet", "--predictor", NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 4);
  CU_ASSERT(se && strstr(se, "gnuplot"));
  CU_ASSERT(so && strstr(so, "converged"));
  snprintf(path, sizeof path, "%s/plot.gp", out);
  char *gp = pk_read(path);
  CU_ASSERT(gp && strstr(gp, "pareto.csv"));
  snprintf(path, sizeof path, "%s/pareto.csv", out);
  char *csv = pk_read(path);
  CU_ASSERT(csv && pk_lines(csv) == 2 && strstr(csv, "vehicle.speed,status"));
  snprintf(path, sizeof path, "%s/pareto.json", out);
  char *js = pk_read(path);
  cJSON *j = js ? cJSON_Parse(js) : NULL;
  const cJSON *pt = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "points"), 0);
  CU_ASSERT(cJSON_IsTrue(cJSON_GetObjectItem(pt, "converged")));
  CU_ASSERT(cJSON_IsFalse(cJSON_GetObjectItem(pt, "predicted"))); /* point 1: no secant */
  CU_ASSERT(cJSON_IsNumber(cJSON_GetObjectItem(pt, "qf1")) &&
            cJSON_IsNumber(cJSON_GetObjectItem(pt, "qf1_simulated")) &&
            cJSON_IsNumber(cJSON_GetObjectItem(pt, "iterations")));
  CU_ASSERT_STRING_EQUAL(cJSON_GetStringValue(cJSON_GetObjectItem(pt, "status")), "converged");
  cJSON_Delete(j);
  free(js), free(csv), free(gp), free(so), free(se);
}

int main(void)
{
  CU_TestInfo tests[] = {{"the range parser", test_parse},
                         {"bad ranges and names: exit 2", test_cli_bad},
                         {"no gnuplot: exit 4, table written", test_cli_no_gnuplot},
                         {"epsilon front on max |dh|: monotone, each point = cold", test_epsilon_front},
                         {"speed front: the warm point = cold", test_param_front},
                         {"warm start on the neighbour's mesh, mapped", test_mapped_mesh},
                         {"secant predictor: a nearer start, the same optimum", test_predictor},
                         CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"pareto", setup, cleanup, NULL, NULL, tests}, CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
