/* Tests of the true coordinates (geometry.h, ro_route_point) and the setting-out table
 * (setout.h, `railopt setout`): the clothoid against the Fresnel series, every family
 * against GSL quadrature, the small-angle difference on case 2, the parabola's junctions
 * and the arc's shift against their series, the CLI's formats and errors. */
#include "testkit.h"
#include "pkit.h"

#include <cjson/cJSON.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "railopt/geometry.h"
#include "railopt/problem.h"
#include "railopt/setout.h"

/* ---- the clothoid against the Fresnel integrals ---- */

/* Reference: the power series of the Fresnel integrals (Abramowitz & Stegun 7.3.11 and
 * 7.3.13) for the clothoid k = l/(R L), Psi = a l^2 with a = 1/(2 R L):
 *   x(l) = sum_n (-1)^n a^(2n) l^(4n+1) / ((2n)! (4n+1)),
 *   y(l) = sum_n (-1)^n a^(2n+1) l^(4n+3) / ((2n+1)! (4n+3)),
 * summed in long double until the terms vanish (a l^2 <= 1 here: no cancellation).
 * Independent of the quadrature: no quadrature, no railopt code. */
static void fresnel_xy(double R, double L, double l, double *x, double *y)
{
  long double t = (long double)l * l / (2.0L * R * L), sx = 0, sy = 0, term = l; /* t = Psi */
  for (int m = 0; m < 80; m++) {          /* term = (-1)^.. t^m l / m! */
    long double v = term / (2 * m + 1);
    if (m % 2 == 0) sx += (m % 4 == 0 ? v : -v);
    else sy += (m % 4 == 1 ? v : -v);
    term *= t / (m + 1);
    if (fabsl(term) < 1e-40L) break;
  }
  *x = (double)sx, *y = (double)sy;
}

/* Worst coordinate error of the clothoid route (R, l0) over the transition. */
static double clothoid_error(double R, double l0)
{
  ro_curve c;
  ro_curve_init(&c, RO_FAM_PARABOLA, 0, 0, NULL);
  ro_route r = ro_route_make(R, 0.1, l0, c);
  double worst = 0.0;
  for (int i = 0; i <= 200; i++) {
    double l = l0 * (i < 200 ? tk_rand(0, 1) : 1.0), x, y;
    ro_point pt;
    ro_route_point(&r, r.Ls + l, &pt);
    fresnel_xy(R, l0, l, &x, &y);
    worst = fmax(worst, fmax(fabs(pt.x - r.Ls - x), fabs(pt.y - y)));
  }
  return worst;
}

static void test_clothoid_fresnel(void)
{
  tk_seed(3);
  const double Rs[] = {600.0, 150.0, 50.0}, Ls[] = {142.15, 200.0, 100.0};
  for (int k = 0; k < 3; k++) {
    double e = clothoid_error(Rs[k], Ls[k]);
    printf("  clothoid R %g m, l0 %g m (Psi_e %.3f rad): worst |xy - Fresnel| %.2e m\n", Rs[k],
           Ls[k], Ls[k] / (2 * Rs[k]), e);
    CU_ASSERT(e <= 1e-11); /* issue 13 asks 1e-9 m; measured below 2e-13 m */
  }
}

/* The arc in closed form: every point at distance R from the centre of ro_setout_arc,
 * heading perpendicular to the radius; the straight: (s, 0). */
static void test_arc_and_straight(void)
{
  ro_curve c;
  ro_curve_init(&c, RO_FAM_SINE, 0, 0, NULL);
  ro_route r = ro_route_make(300.0, 0.1, 120.0, c);
  ro_setout_arc a;
  ro_setout_arc_eval(&r, &a);
  for (int i = 0; i <= 50; i++) {
    double s = r.Ls + r.l0 + 4.0 * i;
    ro_point p;
    ro_route_point(&r, s, &p);
    CU_ASSERT_DOUBLE_EQUAL(hypot(p.x - a.xc, p.y - a.yc), r.R, 1e-9);
    CU_ASSERT_DOUBLE_EQUAL((p.x - a.xc) * cos(p.psi) + (p.y - a.yc) * sin(p.psi), 0.0, 1e-9);
  }
  ro_point p;
  ro_route_point(&r, -3.0, &p);
  CU_ASSERT(p.x == -3.0 && p.y == 0.0);
  ro_route_point(&r, 20.0, &p);
  CU_ASSERT(p.x == 20.0 && p.y == 0.0);
}

/* ---- every family against GSL quadrature of cos Psi, sin Psi ---- */

typedef struct { const ro_route *r; int sine; } trig_ctx;

static double trig_psi(double s, void *v)
{
  const trig_ctx *c = v;
  ro_geom g;
  ro_route_eval(c->r, s, +1, &g);
  return c->sine ? sin(g.psi) : cos(g.psi);
}

/* int_Ls^Le by GSL QAG (Gauss-Kronrod 61), split at the junctions. */
static double gsl_xy(const ro_route *r, int sine)
{
  double J[RO_MAX_JUNCTIONS], total = 0.0;
  int nj = (int)ro_route_junctions(r, J);
  trig_ctx c = {r, sine};
  gsl_function F = {trig_psi, &c};
  gsl_set_error_handler_off();
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(200);
  for (int j = 0; j + 1 < nj; j++) {
    double v, e;
    gsl_integration_qag(&F, J[j], J[j + 1], 1e-12, 1e-13, 200, GSL_INTEG_GAUSS61, w, &v, &e);
    total += v;
  }
  gsl_integration_workspace_free(w);
  return total;
}

static void test_families_gsl(void)
{
  const ro_family fam[] = {RO_FAM_PARABOLA, RO_FAM_BLOSS, RO_FAM_COSINE, RO_FAM_SINE,
                           RO_FAM_HELMERT, RO_FAM_VIENNESE, RO_FAM_STANDARD};
  double worst = 0.0;
  for (int i = 0; i < 7; i++) {
    ro_curve c;
    CU_ASSERT_EQUAL(ro_curve_init(&c, fam[i], 11, 1.8, NULL), RO_OK);
    for (int k = 0; k < 2; k++) {
      ro_route r = ro_route_make(k ? 200.0 : 600.0, 0.15, k ? 180.0 : 142.15, c);
      ro_point p;
      ro_route_point(&r, r.Ls + r.l0, &p);
      double ex = fabs(p.x - r.Ls - gsl_xy(&r, 0)), ey = fabs(p.y - gsl_xy(&r, 1));
      worst = fmax(worst, fmax(ex, ey));
      CU_ASSERT(ex <= 1e-9 && ey <= 1e-9);
    }
  }
  printf("  worst |xy(Le) - GSL QAG| over 7 families, 2 routes: %.2e m\n", worst);
}

/* ---- small-angle form against the true plane curve, case 2 ---- */

static void test_case2_small_angle(void)
{
  ro_problem p;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_problem_load(tk_path("problems/zboinski2021/case02.ini"), &p, &err), RO_OK);
  const ro_route *r = &p.route;
  double Le = r->Ls + r->l0;
  ro_point pt;
  ro_geom g;
  ro_route_point(r, Le, &pt);
  ro_route_eval(r, Le, -1, &g);
  double dk = 1.0 - r->R * ro_geom_graph_curvature(&g), pe = r->l0 / (2.0 * r->R);
  printf("  case 2 (l0 %.3f m, R %g m) at SC: y %.6f m, Y %.6f m (Y - y %.4f m, %.3f %%), "
         "x - l %.4f m, 1 - R k_graph %.4f %%\n", r->l0, r->R, pt.y, pt.y_small, pt.y_small - pt.y,
         100 * (pt.y_small - pt.y) / pt.y, pt.x - Le, 100 * dk);
  /* the standard curve's heading at SC is l0/(2R) (F1(1) = 1/2), so the y(x) reading
   * has R k = (1 + (l0/2R)^2)^(-3/2) there */
  CU_ASSERT_DOUBLE_EQUAL(g.psi, pe, 1e-14);
  CU_ASSERT_DOUBLE_EQUAL(dk, 1.0 - pow(1.0 + pe * pe, -1.5), 1e-14);
  CU_ASSERT(dk > 0.019 && dk < 0.023);
  CU_ASSERT(pt.y < pt.y_small && pt.x < Le);
}

/* ---- the CLI ---- */

static const char *dir;
static char tree[512], para[600];

static int cli_init(void)
{
  dir = pk_tmpdir("setout");
  if (!dir || !getenv("RAILOPT_CLI")) return 1;
  snprintf(tree, sizeof tree, "%s/tree", dir);
  if (mkdir(tree, 0777) != 0 || pk_case_tree(tree) != 0) return 1;
  /* the parabola (linear ramp) of case 2: the shipped file with initial = parabola */
  char src[700];
  snprintf(src, sizeof src, "%s/zboinski2021/case02.ini", tree);
  char *text = pk_read(src), *at = text ? strstr(text, "initial = standard") : NULL;
  if (!at) return free(text), 1;
  memcpy(at, "initial = parabola", 18);
  snprintf(src, sizeof src, "%s/zboinski2021", tree);
  const char *w = pk_write(src, "para02.ini", text);
  free(text);
  if (!w) return 1;
  snprintf(para, sizeof para, "%s", w);
  return 0;
}

static int cli_cleanup(void) { return pk_rmtree(dir) == 0 ? 0 : 1; }

static cJSON *run_json(const char *const *args)
{
  char *out = NULL, *err = NULL;
  int rc = pk_run(args, &out, &err);
  cJSON *o = rc == 0 ? cJSON_Parse(out) : NULL;
  if (rc != 0) fprintf(stderr, "railopt setout: exit %d: %s\n", rc, err ? err : "");
  free(out);
  free(err);
  return o;
}

static double num(const cJSON *o, const char *key)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const cJSON *row_at(const cJSON *rows, const char *point)
{
  const cJSON *w;
  cJSON_ArrayForEach(w, rows)
  {
    const cJSON *q = cJSON_GetObjectItemCaseSensitive(w, "point");
    if (cJSON_IsString(q) && !strcmp(q->valuestring, point)) return w;
  }
  return NULL;
}

/* Hand values of the clothoid of length L on radius R (term-by-term integration of the
 * cos/sin series of Psi = l^2/(2 R L), checked with sympy; the next terms are below
 * 1e-12 m for case 2): end of the transition x = L - L^3/(40R^2) + L^5/(3456R^4) -
 * L^7/(599040R^6), y = L^2/(6R) - L^4/(336R^3) + L^6/(42240R^5) - L^8/(9676800R^7);
 * shift = L^2/(24R) - L^4/(2688R^3) + L^6/(506880R^5) - L^8/(154828800R^7); new tangent
 * point x = L/2 - L^3/(240R^2) + L^5/(34560R^4) - L^7/(8386560R^6), chainage Ls + L/2. */
static void test_parabola_junctions(void)
{
  cJSON *o = run_json((const char *[]){"setout", para, "--json", NULL});
  CU_ASSERT_PTR_NOT_NULL_FATAL(o);
  const cJSON *rt = cJSON_GetObjectItemCaseSensitive(o, "route");
  const cJSON *arc = cJSON_GetObjectItemCaseSensitive(o, "arc");
  const cJSON *rows = cJSON_GetObjectItemCaseSensitive(o, "rows");
  double R = num(rt, "radius_m"), L = num(rt, "transition_m"), Ls = num(rt, "straight_m");
  double H = num(rt, "cant_m"), v = num(o, "speed_m_s");
  double L2 = L * L, R2 = R * R;
  const cJSON *ts = row_at(rows, "TS"), *sc = row_at(rows, "SC");
  CU_ASSERT_FATAL(ts && sc);
  CU_ASSERT_DOUBLE_EQUAL(num(ts, "chainage_m"), Ls, 1e-12);
  CU_ASSERT_DOUBLE_EQUAL(num(ts, "x_m"), Ls, 1e-12);
  CU_ASSERT_DOUBLE_EQUAL(num(ts, "y_m"), 0.0, 1e-15);
  CU_ASSERT(cJSON_IsNull(cJSON_GetObjectItemCaseSensitive(ts, "radius_m")));
  CU_ASSERT_DOUBLE_EQUAL(num(ts, "ramp_gradient"), H / L, 1e-15);   /* linear ramp */
  CU_ASSERT_DOUBLE_EQUAL(num(ts, "cant_rate_m_s"), v * H / L, 1e-15);
  double xe = L * (1 - L2 / (40 * R2) + L2 * L2 / (3456 * R2 * R2) - L2 * L2 * L2 / (599040 * R2 * R2 * R2));
  double ye = L2 / R * (1.0 / 6 - L2 / (336 * R2) + L2 * L2 / (42240 * R2 * R2) - L2 * L2 * L2 / (9676800 * R2 * R2 * R2));
  CU_ASSERT_DOUBLE_EQUAL(num(sc, "chainage_m"), Ls + L, 1e-12);
  CU_ASSERT_DOUBLE_EQUAL(num(sc, "x_m") - Ls, xe, 1e-9);
  CU_ASSERT_DOUBLE_EQUAL(num(sc, "y_m"), ye, 1e-9);
  CU_ASSERT_DOUBLE_EQUAL(num(sc, "heading_rad"), L / (2 * R), 1e-14);
  CU_ASSERT_DOUBLE_EQUAL(num(sc, "curvature_1_m") * R, 1.0, 1e-14);
  CU_ASSERT_DOUBLE_EQUAL(num(sc, "cant_m"), H, 1e-14);
  CU_ASSERT_DOUBLE_EQUAL(num(sc, "ramp_gradient"), H / L, 1e-15);  /* the ramp's limit */
  CU_ASSERT_DOUBLE_EQUAL(num(sc, "offset_small_angle_m"), L2 / (6 * R), 1e-12);
  double p = L2 / R * (1.0 / 24 - L2 / (2688 * R2) + L2 * L2 / (506880 * R2 * R2) - L2 * L2 * L2 / (154828800 * R2 * R2 * R2));
  double xt = L * (0.5 - L2 / (240 * R2) + L2 * L2 / (34560 * R2 * R2) - L2 * L2 * L2 / (8386560 * R2 * R2 * R2));
  printf("  case 2 parabola (L %.4f m, R %g m): shift %.9f m (L^2/24R %.9f), tangent point "
         "x %.9f m\n", L, R, num(arc, "shift_m"), L2 / (24 * R), num(arc, "tangent_point_x_m") - Ls);
  CU_ASSERT_DOUBLE_EQUAL(num(arc, "shift_m"), p, 1e-9);
  CU_ASSERT_DOUBLE_EQUAL(num(arc, "tangent_point_y_m"), p, 1e-9);
  CU_ASSERT_DOUBLE_EQUAL(num(arc, "tangent_point_x_m") - Ls, xt, 1e-9);
  CU_ASSERT_DOUBLE_EQUAL(num(arc, "tangent_point_chainage_m"), Ls + L / 2, 1e-9);
  cJSON_Delete(o);
}

/* Rows: every 5 m plus TS and SC, ordered; the CSV has the same rows as the JSON. */
static void test_csv_json(void)
{
  cJSON *o = run_json((const char *[]){"setout", para, "--json", "--step", "10", NULL});
  CU_ASSERT_PTR_NOT_NULL_FATAL(o);
  const cJSON *rows = cJSON_GetObjectItemCaseSensitive(o, "rows");
  const cJSON *rt = cJSON_GetObjectItemCaseSensitive(o, "route");
  double Lc = num(rt, "straight_m") + num(rt, "transition_m") + num(rt, "arc_m");
  int n = cJSON_GetArraySize(rows), expect = (int)floor(Lc / 10 + 1e-9) + 1 + 2; /* + TS, SC */
  if (fabs(Lc - 10 * floor(Lc / 10)) > 1e-9) expect++;                           /* + end */
  expect -= 1; /* TS at 50 m is a station */
  CU_ASSERT_EQUAL(n, expect);
  double last = -1;
  const cJSON *w;
  cJSON_ArrayForEach(w, rows)
  {
    CU_ASSERT(num(w, "chainage_m") > last);
    last = num(w, "chainage_m");
  }
  CU_ASSERT_DOUBLE_EQUAL(last, Lc, 1e-9);
  char *out = NULL;
  CU_ASSERT_EQUAL(pk_run((const char *[]){"setout", para, "--csv", "--step", "10", NULL}, &out, NULL), 0);
  CU_ASSERT(out && out[0] == '#' && strstr(out, "\nchainage_m,point,piece,x_m,y_m,heading_rad,"));
  CU_ASSERT_EQUAL(pk_lines(out), n + 2);
  CU_ASSERT(out && strstr(out, "shift_m="));
  free(out);
  cJSON_Delete(o);
}

/* DIR: a solve folder's coefficients give the same table as the problem file. */
static void test_solve_dir(void)
{
  char sub[700], js[1400];
  snprintf(sub, sizeof sub, "%s/solve", dir);
  CU_ASSERT_EQUAL_FATAL(mkdir(sub, 0777), 0);
  snprintf(js, sizeof js, "{\"file\": \"%s\", \"status\": \"test\", \"coefficients\": {\"A3\": "
           "0.16666666666666666, \"A4\": 0, \"A5\": 0, \"A6\": 0, \"A7\": 0, \"A8\": 0, "
           "\"A9\": 0}}", para);
  CU_ASSERT_PTR_NOT_NULL_FATAL(pk_write(sub, "summary.json", js));
  char *a = NULL, *b = NULL;
  CU_ASSERT_EQUAL(pk_run((const char *[]){"setout", sub, "--csv", NULL}, &a, NULL), 0);
  CU_ASSERT_EQUAL(pk_run((const char *[]){"setout", para, "--csv", NULL}, &b, NULL), 0);
  CU_ASSERT(a && b && strcmp(a, b) == 0);
  free(a), free(b);
  CU_ASSERT_EQUAL(pk_run((const char *[]){"setout", sub, NULL}, &a, NULL), 0);
  CU_ASSERT(a && strstr(a, "the optimum of") && strstr(a, "shift"));
  free(a);
}

static void test_errors(void)
{
  const char *bad[] = {"0", "-1", "abc", "1e9", "0.001"};
  for (int i = 0; i < 5; i++) {
    char *out = NULL, *err = NULL;
    CU_ASSERT_EQUAL(pk_run((const char *[]){"setout", para, "--step", bad[i], NULL}, &out, &err), 2);
    CU_ASSERT(err && strstr(err, "step"));
    CU_ASSERT(out && out[0] == 0);
    free(out), free(err);
  }
  char *err = NULL, missing[700];
  CU_ASSERT_EQUAL(pk_run((const char *[]){"setout", para, "--csv", "--json", NULL}, NULL, &err), 2);
  free(err), err = NULL;
  snprintf(missing, sizeof missing, "%s/nope.ini", dir);
  CU_ASSERT_EQUAL(pk_run((const char *[]){"setout", missing, NULL}, NULL, &err), 3);
  free(err), err = NULL;
  CU_ASSERT_EQUAL(pk_run((const char *[]){"setout", tree, NULL}, NULL, &err), 3); /* no summary.json */
  CU_ASSERT(err && strstr(err, "summary.json"));
  free(err);
}

int main(void)
{
  CU_TestInfo coord_tests[] = {
      {"clothoid against the Fresnel series", test_clothoid_fresnel},
      {"arc and straight in closed form", test_arc_and_straight},
      {"every family against GSL quadrature", test_families_gsl},
      {"case 2: small-angle form against the plane curve", test_case2_small_angle},
      CU_TEST_INFO_NULL};
  CU_TestInfo cli_tests[] = {
      {"parabola: junctions, shift and tangent point", test_parabola_junctions},
      {"--csv and --json rows", test_csv_json},
      {"a solve folder's optimum", test_solve_dir},
      {"bad --step and files", test_errors},
      CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"coords", NULL, NULL, NULL, NULL, coord_tests},
                           {"setout_cli", cli_init, cli_cleanup, NULL, NULL, cli_tests},
                           CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
