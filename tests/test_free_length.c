/* A free transition length ([route] length = free; docs/problem-file.md, "Free length";
 * docs/collocation.md section 1.2), on the short variant of case 2
 * (tests/data/case02-short.ini) with a coarse trapezoidal mesh:
 *  - the design OCP's first derivatives in (x, z, l0) against differences at points on
 *    every piece of the map S(sigma, l0) and at its kinks from both sides, at l0 away
 *    from the reference (S' != 1);
 *  - `solve --check-derivatives` passes on the whole NLP;
 *  - l0 pinned (length_min = length_max = the fixed length) gives the fixed-length optimum;
 *  - with a length cost c the optimum l0* satisfies the first-order condition
 *    dQF1/dl0 = -c, dQF1/dl0 from two re-solves of the same discrete problem (same
 *    reference route and mesh in sigma) with l0 pinned at l0* -+ 2 m;
 *  - the length rule as a path bound ([constraints] cant_rate) holds and is active;
 *  - bad keys: exit 2 naming file, line and key. */
#include "pkit.h"
#include "testkit.h"
#include "railopt/design.h"
#include "railopt/problem.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *dir;

static int setup(void)
{
  dir = pk_tmpdir("freelen");
  return dir ? 0 : 1;
}

static int cleanup(void) { return pk_rmtree(dir) == 0 ? 0 : 1; }

/* case02-short.ini with `length = rule` replaced by `length` (its lines), the arc by
 * `arc`, the vehicle file by the source tree's and a coarse mesh, as dir/<name>.ini. */
static const char *variant(const char *name, const char *length, double arc, const char *extra)
{
  static char path[700];
  char *t = pk_read(tk_path("tests/data/case02-short.ini"));
  char *a = t ? strstr(t, "length = rule\n") : NULL, *b = t ? strstr(t, "arc = 30\n") : NULL;
  char *v = t ? strstr(t, "../../problems/vehicles/wagon2.ini") : NULL;
  if (!a || !b || !v || !(a < b && b < v)) return free(t), NULL;
  *a = *b = *v = '\0';
  char *out = malloc(strlen(t) + 8192);
  sprintf(out, "%s%s\n%sarc = %.17g\n%s%s%s\n[collocation]\nscheme = trapezoidal\nmesh_tol = 0\n"
          "h_max = 2\n%s", t, length, a + strlen("length = rule\n"), arc, b + strlen("arc = 30\n"),
          tk_path("problems/vehicles/wagon2.ini"), v + strlen("../../problems/vehicles/wagon2.ini"),
          extra);
  const char *p = pk_write(dir, name, out);
  free(t), free(out);
  if (!p) return NULL;
  snprintf(path, sizeof path, "%s", p);
  return path;
}

/* `railopt solve FILE --json --quiet -o FILE.out` (an output folder of its own, so that no
 * two solves, of this program or another test's, share out/<name> and its lock): the
 * parsed JSON (NULL on failure). */
static cJSON *solve(const char *file)
{
  char out[1100];
  snprintf(out, sizeof out, "%s.out", file);
  const char *args[] = {"solve", file, "--json", "--quiet", "-o", out, NULL};
  char *so = NULL, *se = NULL;
  int rc = pk_run(args, &so, &se);
  cJSON *j = rc == 0 && so ? cJSON_Parse(so) : NULL;
  if (!j) printf("\n    %s: exit %d: %s", file, rc, se ? se : "");
  free(so), free(se);
  return j;
}

static double num(const cJSON *j, const char *key)
{
  const cJSON *v = cJSON_GetObjectItem(j, key);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* The design OCP o (l0 free) against Richardson differences at 11 points: on every
 * piece of S and at its kinks from both sides, l0 - l0ref = -20 or +15 m. */
static void check_points(const ro_ocp *o, const ro_model *m, const ro_route *r, const double *z,
                         ro_int nz)
{
  double omin = m->offsets[0], omax = m->offsets[0], Ls = r->Ls;
  for (ro_int j = 1; j < m->npos; j++) omin = fmin(omin, m->offsets[j]), omax = fmax(omax, m->offsets[j]);
  const double b1 = Ls - omin, b2 = Ls + r->l0 - omax, b3 = Ls + r->l0 - omin;
  const double sv[] = {30.0, b1, b1, 0.5 * (b1 + b2), b2, b2, 0.5 * (b2 + b3), b3, b3,
                       b3 + 5.0, o->s1 - 1.0};
  const int sd[] = {1, -1, 1, 1, -1, 1, 1, -1, 1, 1, 1};
  double V[128], wf[64], wy[128], worst = 0.0;
  ro_int missing = 0, checked = 0;
  ro_error err;
  tk_seed(0);
  for (size_t t = 0; t < sizeof sv / sizeof sv[0]; t++) {
    for (ro_int k = 0; k < o->nx; k++) V[k] = 0.1 * o->x_scale[k] * tk_rand(-1, 1), wf[k] = tk_rand(-1, 1);
    for (ro_int k = 0; k < o->ny; k++) wy[k] = tk_rand(-1, 1);
    for (ro_int k = 0; k < nz; k++) V[o->nx + k] = z[k] + 0.01 * tk_rand(-1, 1);
    V[o->nx + o->np - 1] = r->l0 + (t % 2 ? 15.0 : -20.0); /* S' != 1 */
    ro_deriv_check chk;
    CU_ASSERT_EQUAL_FATAL(ro_ocp_check_point(o, sv[t], sd[t], V, wf, wy, 0.0, 1e-9, &chk, &err), RO_OK);
    if (chk.jac_worst > 1e-6)
      printf("\n      sigma = %g: worst %.2e at (%d, %d): %.10e vs %.10e", sv[t], chk.jac_worst,
             chk.jac_row, chk.jac_col, chk.jac_analytic, chk.jac_fd);
    worst = fmax(worst, chk.jac_worst), missing += chk.jac_missing, checked += chk.jac_checked;
  }
  printf("\n    %d Jacobian entries, worst relative error %.2e, %d outside the pattern ", checked,
         worst, missing);
  CU_ASSERT(checked > 1000);
  CU_ASSERT(worst <= 1e-6);
  CU_ASSERT_EQUAL(missing, 0);
}

/* l0 free, the objective's integrand scaled by S' (mean_abs) and by sqrt(S')
 * (mean_square). */
static void test_point_derivatives(void)
{
  ro_problem p;
  ro_error err;
  ro_model *m = NULL;
  ro_bc *bc = NULL;
  ro_ocp *o = NULL;
  CU_ASSERT_EQUAL_FATAL(ro_problem_load(tk_path("tests/data/case02-short.ini"), &p, &err), RO_OK);
  ro_route r = p.route;
  TK_ASSERT_OR(ro_model_create("wagon2", p.vehicle_file, p.v, &m, &err) == RO_OK, done);
  TK_ASSERT_OR(ro_curve_standard(7, &r.curve, &err) == RO_OK, done);
  TK_ASSERT_OR(ro_bc_setup(p.bc, p.nbc, 7, r.R, r.l0, &bc, &err) == RO_OK, done);
  r.La += 40.0; /* room for l0 up to l0ref + 40 */
  double z[RO_MAX_COEF];
  ro_bc_project(bc, r.curve.A, z);
  for (int k = 0; k < 2; k++) {
    ro_design_length L = {60.0, r.l0 + 40.0, 1e-4, ro_model_output_index(m, "a_b"), k ? 0.5 : 1.0};
    TK_ASSERT_OR(ro_design_ocp_create_length(&r, m, bc, &L, &o, &err) == RO_OK, done);
    CU_ASSERT_EQUAL(o->np, bc->nfree + 1);
    CU_ASSERT_STRING_EQUAL(o->p_names[o->np - 1], "l0");
    CU_ASSERT_STRING_EQUAL(o->y_names[o->ny - 1], "ds*a_b");
    check_points(o, m, &r, z, bc->nfree);
    ro_ocp_free(o);
    o = NULL;
  }
done:
  ro_ocp_free(o);
  ro_bc_free(bc);
  ro_model_free(m);
}

static void test_check_derivatives(void)
{
  const char *f = variant("check.ini", "length = free\nlength_min = 60\nlength_max = 140\n"
                          "length_cost = 2e-4\nlength_start = 120", 30.0, "");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  const char *args[] = {"solve", f, "--check-derivatives", NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 0);
  CU_ASSERT(so && strstr(so, "Jacobian  PASS") && strstr(so, "verdict   PASS"));
  free(so), free(se);
}

/* min = max = 100 m gives the optimum of length = 100 (the same route: the arc after
 * the longest transition is `arc`).  The pinned problem is solved once, with the text
 * report (its length line) on stdout and the figures from its summary.json. */
static void test_pinned(void)
{
  const char *ff = variant("fixed.ini", "length = 100", 30.0, "");
  CU_ASSERT_PTR_NOT_NULL_FATAL(ff);
  cJSON *a = solve(ff), *b = NULL;
  const char *fp = variant("pinned.ini", "length = free\nlength_min = 100\nlength_max = 100", 30.0, "");
  CU_ASSERT_PTR_NOT_NULL_FATAL(fp);
  char out[700], sp[800], *so = NULL, *se = NULL;
  snprintf(out, sizeof out, "%s/pinned_out", dir);
  const char *args[] = {"solve", fp, "-o", out, NULL}; /* the text report's length line */
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 0);
  CU_ASSERT(so && strstr(so, "\nlength      l0 = 100 m (free in [100, 100] m; arc 30 m;"));
  snprintf(sp, sizeof sp, "%s/summary.json", out);
  char *st = pk_read(sp);
  b = st ? cJSON_Parse(st) : NULL;
  free(st);
  TK_ASSERT_OR(a && b, done);
  double qa = num(a, "qf1"), qb = num(b, "qf1");
  printf("\n    fixed %.12g, pinned %.12g (relative %.1e) ", qa, qb, fabs(qa - qb) / qa);
  CU_ASSERT(fabs(qa - qb) <= 1e-7 * qa);
  CU_ASSERT(fabs(num(a, "qf1_simulated") - num(b, "qf1_simulated")) <= 1e-6 * qa);
  const cJSON *ca = cJSON_GetObjectItem(a, "coefficients"), *cb = cJSON_GetObjectItem(b, "coefficients");
  CU_ASSERT(fabs(num(ca, "A3") - num(cb, "A3")) <= 1e-6);
  CU_ASSERT_DOUBLE_EQUAL(num(b, "l0"), 100.0, 0.0);
  CU_ASSERT(cJSON_IsTrue(cJSON_GetObjectItem(cJSON_GetObjectItem(b, "length"), "free")));
done:
  free(so), free(se);
  cJSON_Delete(a), cJSON_Delete(b);
}

/* QF1 of the free-length discrete problem with l0 pinned at l0 (same reference, same
 * horizon E = 50 + 140 + 30 m: the arc after the pinned length is E - 50 - l0).  Only the
 * collocation's QF1 is used: the re-simulation that verifies it runs at verify_rtol 1e-6. */
static double pinned_qf1(const char *name, double l0)
{
  char len[200];
  snprintf(len, sizeof len, "length = free\nlength_min = %.17g\nlength_max = %.17g\n"
           "length_start = 120", l0, l0);
  const char *f = variant(name, len, 170.0 - l0, "[simulation]\nverify_rtol = 1e-6\n");
  cJSON *j = f ? solve(f) : NULL;
  double q = j ? num(j, "qf1") : NAN;
  cJSON_Delete(j);
  return q;
}

/* First-order condition: with a cost c per metre and l0* inside its bounds,
 * (QF1(l0* + h) - QF1(l0* - h)) / (2h) = -c, h = 2 m.  Measured (2026-12-17): l0* =
 * 83.62 m, the difference quotient -2.104e-4 (h = 2 m; -2.098e-4 with h = 1 m) for
 * c = 2e-4: 5.2 % from -c; the tolerance 10 % covers the kinks of the discrete int |a_b| (zero
 * crossings of a_b at collocation points), which a difference over +-h averages. */
static void test_first_order(void)
{
  const double c = 2e-4, h = 2.0;
  const char *f = variant("cost.ini", "length = free\nlength_min = 60\nlength_max = 140\n"
                          "length_cost = 2e-4\nlength_start = 120", 30.0, "");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  cJSON *j = solve(f);
  TK_ASSERT_OR(j != NULL, done);
  CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(j, "status")->valuestring, "converged");
  const cJSON *len = cJSON_GetObjectItem(j, "length");
  double l0 = num(j, "l0");
  CU_ASSERT_DOUBLE_EQUAL(num(len, "l0"), l0, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(num(len, "cost"), c * l0, 1e-15);
  CU_ASSERT(l0 > 60.0 + h && l0 < 140.0 - h); /* inside: the condition is an equality */
  double qs = num(j, "qf1_simulated"), q = num(j, "qf1");
  CU_ASSERT(fabs(q - qs) <= 0.05 * qs); /* CVODES at the optimum length; coarse mesh */
  double qp = pinned_qf1("plus.ini", l0 + h), qm = pinned_qf1("minus.ini", l0 - h);
  double d = (qp - qm) / (2.0 * h);
  printf("\n    l0* = %.6g m, QF1 %.8g (CVODES %.8g), dQF1/dl0 = %.4e (-c = %.1e) ", l0, q, qs, d, -c);
  CU_ASSERT(fabs(d + c) <= 0.10 * c);
done:
  cJSON_Delete(j);
}

/* Largest |dh| of DIR/solution.csv (its header names the column dh); NAN if none. */
static double peak_dh(const char *d)
{
  char path[900];
  snprintf(path, sizeof path, "%s/solution.csv", d);
  char *t = pk_read(path);
  if (!t) return NAN;
  int col = -1, c = 0;
  for (char *q = t; *q && *q != '\n'; q++)
    if (q == t || q[-1] == ',') {
      if (strncmp(q, "dh,", 3) == 0 || strncmp(q, "dh\n", 3) == 0) col = c;
      c++;
    }
  double peak = col < 0 ? NAN : 0.0;
  for (char *line = strchr(t, '\n'); col >= 0 && line && line[1]; line = strchr(line + 1, '\n')) {
    char *q = line + 1;
    for (int k = 0; k < col && q; k++) q = strchr(q, ',') ? strchr(q, ',') + 1 : NULL;
    if (q) peak = fmax(peak, fabs(strtod(q, NULL)));
  }
  free(t);
  return peak;
}

/* The length rule as a path constraint: cant_rate = -0.04, 0.04 (m/s, below the 0.0523
 * m/s the unconstrained optimum of test_first_order reaches) bounds v |dh/ds| and is
 * active at the optimum. */
static void test_cant_rate(void)
{
  const char *f = variant("rate.ini", "length = free\nlength_min = 60\nlength_max = 140\n"
                          "length_cost = 2e-4\nlength_start = 120", 30.0,
                          "\n[constraints]\ncant_rate = -0.04, 0.04\n");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char out[700];
  snprintf(out, sizeof out, "%s/rate_out", dir);
  const char *args[] = {"solve", f, "--json", "--quiet", "-o", out, NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 0);
  cJSON *j = so ? cJSON_Parse(so) : NULL;
  TK_ASSERT_OR(j != NULL, done);
  double rate = 24.26 * peak_dh(out), l0 = num(j, "l0");
  printf("\n    l0 = %.6g m, peak v |dh/ds| = %.6g m/s ", l0, rate);
  CU_ASSERT(num(cJSON_GetObjectItem(j, "verification"), "path_bound_violation") <= 1e-9);
  CU_ASSERT(rate <= 0.04 * (1 + 1e-6) && rate >= 0.04 * (1 - 1e-3));
  char sp[800];
  snprintf(sp, sizeof sp, "%s/summary.json", out);
  char *st = pk_read(sp);
  cJSON *sj = st ? cJSON_Parse(st) : NULL; /* summary.json: the same length */
  CU_ASSERT(sj && num(sj, "l0") == l0 && num(cJSON_GetObjectItem(sj, "length"), "l0") == l0);
  cJSON_Delete(sj);
  free(st);
done:
  cJSON_Delete(j);
  free(so), free(se);
}

static void expect_bad(const char *name, const char *length, const char *what)
{
  const char *f = variant(name, length, 30.0, "");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char out[1100];
  snprintf(out, sizeof out, "%s.out", f); /* not out/<name> of the source tree */
  const char *args[] = {"solve", f, "-o", out, NULL};
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 2);
  CU_ASSERT(se && strstr(se, name) && strstr(se, what));
  if (!(se && strstr(se, what))) printf("\n    %s", se ? se : "");
  free(so), free(se);
}

static void test_bad_keys(void)
{
  expect_bad("nofree.ini", "length = 100\nlength_min = 60", "length_min: only with length = free");
  expect_bad("order.ini", "length = free\nlength_min = 90\nlength_max = 80", "length_max");
  expect_bad("nomax.ini", "length = free\nlength_min = 90", "length_max");
  expect_bad("span.ini", "length = free\nlength_min = 5\nlength_max = 140", "vehicle's span");
  const char *f = variant("shoot.ini", "length = free\nlength_min = 60\nlength_max = 140", 30.0, "");
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  char out[1100];
  snprintf(out, sizeof out, "%s.out", f);
  const char *args[] = {"shoot", f, "-o", out, NULL}; /* shooting keeps l0 fixed: refused */
  char *so = NULL, *se = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &so, &se), 2);
  CU_ASSERT(se && strstr(se, "length = free: not supported by shooting"));
  free(so), free(se);
  /* [objective] terms with a free length: refused before any work, naming the line
   * (before: "FILE: [route] length = free: not implemented ...", no line) */
  char *t = pk_read(f), *at = t ? strstr(t, "output = a_b\n") : NULL;
  if (at) {
    char text[4096], tf[800], tout[900];
    *at = '\0';
    snprintf(text, sizeof text, "%sterms = a_b + 0.1*max_abs(a_t)\n%s", t, at + 13);
    snprintf(tf, sizeof tf, "%s", pk_write(dir, "terms.ini", text));
    snprintf(tout, sizeof tout, "%s.out", tf);
    char want[64];
    snprintf(want, sizeof want, "terms.ini:%d: [objective] terms: a weighted sum of 2",
             pk_line_of(text, "terms = "));
    const char *ta[] = {"solve", tf, "--quiet", "-o", tout, NULL};
    CU_ASSERT_EQUAL(pk_run(ta, &so, &se), 2);
    CU_ASSERT(se && strstr(se, want));
    free(so), free(se);
  }
  CU_ASSERT_PTR_NOT_NULL(at);
  free(t);
  /* geometry --summary names the free length (before stop 21: "length      rule") */
  const char *sum[] = {"geometry", f, "--summary", NULL};
  CU_ASSERT_EQUAL(pk_run(sum, &so, &se), 0);
  CU_ASSERT(so && strstr(so, "\nlength      free in [60, 140] m, the transition above its start; "
                         "length cost 0 per m; arc 30 m + (length_max - l0), rule c H v"));
  free(so), free(se);
}

int main(void)
{
  CU_TestInfo tests[] = {{"design OCP: derivatives in l0 at points", test_point_derivatives},
                         {"--check-derivatives with l0 free", test_check_derivatives},
                         {"length pinned = fixed length", test_pinned},
                         {"length cost: first-order condition", test_first_order},
                         {"cant_rate: the length rule as a path bound", test_cant_rate},
                         {"bad length keys, shooting: exit 2", test_bad_keys},
                         CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"free length", setup, cleanup, NULL, NULL, tests}, CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
