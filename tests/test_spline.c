/* Tests of the spline family (docs/geometry.md, "Spline family"): the B-spline shapes
 * reproduce the curves they contain (the parabola's ramp, the Bloss cubic through the
 * exact boundary conditions) to rounding; invalid conditions and problem-file keys are
 * rejected with file:line: key: messages (exit status 2).  The derivatives in the
 * coefficients are checked by test_geometry (test_dA) and test_hessian (test_cant_d2A).  References: the closed forms
 * f = x and f = 3x^2 - 2x^3 with their derivatives and integrals. */
#include "testkit.h"
#include "pkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railopt/bc.h"
#include "railopt/geometry.h"
#include "railopt/problem.h"

static const double KN[] = {0.0, 0.07, 0.2, 0.45, 0.5, 0.81, 1.0}; /* non-uniform */

/* Largest difference of two shapes over all six levels, the derivative of order j
 * divided by hinv^j (the B-splines' own scale on knot spacing 1/hinv: their j-th
 * derivatives are of order hinv^j and cancel to the rounding of that size). */
static double shape_diff(const ro_shape *a, const ro_shape *b, double hinv)
{
  double d = fabs(a->f - b->f);
  d = fmax(d, fabs(a->df - b->df) / hinv), d = fmax(d, fabs(a->ddf - b->ddf) / (hinv * hinv));
  d = fmax(d, fabs(a->dddf - b->dddf) / (hinv * hinv * hinv)), d = fmax(d, fabs(a->F1 - b->F1));
  return fmax(d, fabs(a->F2 - b->F2));
}

/* Worst shape difference (shape_diff) of c against ref over 200 random points of [0, 1], the ends
 * and every knot from both sides. */
static double worst_against(const ro_curve *c, const ro_curve *ref)
{
  double worst = 0.0, hmin = 1.0;
  for (ro_int j = 1; j < c->nknot; j++) hmin = fmin(hmin, c->knot[j] - c->knot[j - 1]);
  for (int k = 0; k < 200 + 2 * (int)c->nknot; k++) {
    double x = k < 200 ? tk_rand(0.0, 1.0) : c->knot[(k - 200) / 2];
    int side = k % 2 ? 1 : -1;
    ro_shape a, b;
    ro_curve_shape(c, x, side, &a);
    ro_curve_shape(ref, x, side, &b);
    worst = fmax(worst, shape_diff(&a, &b, 1.0 / hmin));
  }
  return worst;
}

/* ro_curve_spline holds the parabola's ramp f = x (uniform and non-uniform knots,
 * 2 .. RO_MAX_KNOTS) to rounding, f(0) = 0 and f(1) = 1 exactly. */
static void test_ramp(void)
{
  tk_seed(21);
  ro_curve par, sp;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_curve_init(&par, RO_FAM_PARABOLA, 0, 0.0, &err), RO_OK);
  double worst = 0.0;
  for (ro_int n = 2; n <= RO_MAX_KNOTS; n++) {
    CU_ASSERT_EQUAL_FATAL(ro_curve_spline(n, NULL, &sp, &err), RO_OK);
    CU_ASSERT_EQUAL(sp.ncoef, n + 1);
    worst = fmax(worst, worst_against(&sp, &par));
  }
  CU_ASSERT_EQUAL_FATAL(ro_curve_spline(7, KN, &sp, &err), RO_OK);
  worst = fmax(worst, worst_against(&sp, &par));
  ro_shape s0, s1;
  ro_curve_shape(&sp, 0.0, 1, &s0);
  ro_curve_shape(&sp, 1.0, -1, &s1);
  CU_ASSERT_EQUAL(s0.f, 0.0);
  CU_ASSERT_EQUAL(s1.f, 1.0);
  printf("\n    worst |spline - ramp| %.2e ", worst);
  CU_ASSERT(worst <= 1e-14);
}

/* Bloss, f = 3x^2 - 2x^3, is the one cubic with f(0) = 0, f(1) = 1, f'(0) = f'(1) = 0:
 * with those conditions (k(l0) = 1/R, k'(0) = k'(l0) = 0) the 2-knot spline has no free
 * parameter and A_p must be Bloss; on 7 non-uniform knots Bloss satisfies them, so its
 * projection z = N^T (A - A_p) must give it back through A_p + N z. */
static void test_bloss_through_bc(void)
{
  tk_seed(22);
  const double R = 600.0, l0 = 142.15;
  ro_bc_cond cond[3] = {{0, 1, 1.0 / R}, {1, 0, 0.0}, {1, 1, 0.0}};
  ro_curve bl, sp;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_curve_init(&bl, RO_FAM_BLOSS, 0, 0.0, &err), RO_OK);
  double worst = 0.0;
  for (int t = 0; t < 2; t++) {
    CU_ASSERT_EQUAL_FATAL(ro_curve_spline(t ? 7 : 2, t ? KN : NULL, &sp, &err), RO_OK);
    ro_bc *bc = NULL;
    CU_ASSERT_EQUAL_FATAL(ro_bc_setup_curve(cond, 3, &sp, R, l0, &bc, &err), RO_OK);
    CU_ASSERT_EQUAL(bc->nfree, sp.ncoef - 3);
    double z[RO_MAX_COEF] = {0}, A[RO_MAX_COEF], res[3];
    if (t) { /* the B-spline coefficients of Bloss by blossoming: f(x) = 3x^2 - 2x^3 */
      for (ro_int i = 0; i < sp.ncoef; i++) { /* polar form at the knots t_{i+2..i+4} */
        double u[3], tk[RO_MAX_KNOTS + 6] = {0, 0, 0, 0};
        for (ro_int j = 1; j + 1 < sp.nknot; j++) tk[3 + j] = sp.knot[j];
        for (int j = 0; j < 4; j++) tk[sp.nknot + 2 + j] = 1.0;
        for (int j = 0; j < 3; j++) u[j] = tk[i + 2 + j];
        sp.A[i] = (u[0] * u[1] + u[0] * u[2] + u[1] * u[2]) - 2.0 * u[0] * u[1] * u[2];
      }
      worst = fmax(worst, worst_against(&sp, &bl));
      ro_bc_project(bc, sp.A, z);
    }
    ro_bc_coeffs(bc, z, A);
    ro_bc_residuals(bc, A, res);
    for (int r = 0; r < 3; r++) CU_ASSERT(fabs(res[r]) <= 1e-15);
    memcpy(sp.A, A, sizeof A);
    worst = fmax(worst, worst_against(&sp, &bl));
    ro_bc_free(bc);
  }
  printf("\n    worst |spline - Bloss| %.2e ", worst);
  CU_ASSERT(worst <= 1e-14);
}

/* ---- rejections ---- */

static int rejects(const ro_bc_cond *cond, ro_int n, const ro_curve *c, const char *part)
{
  ro_bc *bc = NULL;
  ro_error err;
  ro_status st = ro_bc_setup_curve(cond, n, c, 600.0, 142.15, &bc, &err);
  int ok = st == RO_ERR_INPUT && bc == NULL && strstr(err.msg, part) != NULL;
  if (!ok) printf("\n    unexpected: %s ", st == RO_OK ? "accepted" : err.msg);
  ro_bc_free(bc);
  return ok;
}

/* Orders above 3, k(0), too many conditions, bad knots. */
static void test_rejections(void)
{
  ro_curve c;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_curve_spline(2, NULL, &c, &err), RO_OK);
  ro_bc_cond c4[1] = {{4, 1, 0.0}}, k0[1] = {{0, 0, 0.0}};
  ro_bc_cond many[4] = {{0, 1, 1.0 / 600}, {1, 0, 0.0}, {1, 1, 0.0}, {2, 1, 0.0}};
  CU_ASSERT(rejects(c4, 1, &c, "derivative order 4 is out of range (allowed 0..3"));
  CU_ASSERT(rejects(k0, 1, &c, "holds by construction"));
  CU_ASSERT(rejects(many, 4, &c, "one condition too many: the spline on 2 knots has 3"));
  double bad1[3] = {0.0, 0.5, 0.9}, bad2[4] = {0.0, 0.6, 0.6, 1.0};
  CU_ASSERT_EQUAL(ro_curve_spline(3, bad1, &c, &err), RO_ERR_INPUT);
  CU_ASSERT(strstr(err.msg, "curve.knots: the first knot is 0 and the last 0.9") != NULL);
  CU_ASSERT_EQUAL(ro_curve_spline(4, bad2, &c, &err), RO_ERR_INPUT);
  CU_ASSERT(strstr(err.msg, "strictly increasing") != NULL);
  CU_ASSERT_EQUAL(ro_curve_spline(RO_MAX_KNOTS + 1, NULL, &c, &err), RO_ERR_INPUT);
  CU_ASSERT_EQUAL(ro_curve_spline(1, NULL, &c, &err), RO_ERR_INPUT);
}

/* ---- problem files ---- */

static const char *HEAD =
    "[route]\nradius = 600\ncant = 0.15\nlength = 142.15\n[vehicle]\nmodel = wagon2\n"
    "speed = 24.26\n[curve]\nfamily = spline\n";

/* Load HEAD + tail; returns the status, the message in msg. */
static ro_status load_text(const char *dir, const char *tail, ro_problem *p, char *msg)
{
  char text[1024];
  snprintf(text, sizeof text, "%s%s", HEAD, tail);
  const char *path = pk_write(dir, "s.ini", text);
  ro_error err;
  err.msg[0] = '\0';
  ro_status st = ro_problem_load(path, p, &err);
  snprintf(msg, 512, "%s", err.msg);
  return st;
}

/* The keys: knots = N, a list, defaults; bad values give `file:line: knots: ...`. */
static void test_problem_keys(void)
{
  const char *dir = pk_tmpdir("spline");
  CU_ASSERT_PTR_NOT_NULL_FATAL(dir);
  char d[256], msg[512];
  snprintf(d, sizeof d, "%s", dir);
  ro_problem p;
  CU_ASSERT_EQUAL(load_text(d, "", &p, msg), RO_OK);
  CU_ASSERT_EQUAL(p.route.curve.nknot, 8);
  CU_ASSERT_EQUAL(p.route.curve.ncoef, 9);
  CU_ASSERT_EQUAL(load_text(d, "knots = 0, 0.3, 0.5 ,1\n[boundary]\ndk_end = 0\n", &p, msg), RO_OK);
  CU_ASSERT_EQUAL(p.route.curve.nknot, 4);
  CU_ASSERT_EQUAL(p.route.curve.knot[1], 0.3);
  CU_ASSERT_EQUAL(p.nbc, 2);
  static const struct { const char *tail, *part; } bad[] = {
      {"knots = 1\n", "s.ini:10: knots: "},
      {"knots = 13\n", "s.ini:10: knots: "},
      {"knots = 0, 0.5, 0.4, 1\n", "s.ini:10: knots: knot 3 (0.4) does not follow"},
      {"knots = 0, 0.5\n", "s.ini:10: knots: the first knot is 0 and the last 0.5"},
      {"knots = 0, x, 1\n", "s.ini:10: knots: knot 2 is not a number"},
      {"degree = 9\n", "s.ini:10: degree: not used by family = spline"},
      {"initial = standard\n", "s.ini:10: initial: "},
      {"[boundary]\nd4k_end = 0\n", "s.ini:11: d4k_end: derivative order 4 exceeds 3"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    CU_ASSERT_EQUAL(load_text(d, bad[i].tail, &p, msg), RO_ERR_INPUT);
    if (!strstr(msg, bad[i].part)) printf("\n    %s -> %s ", bad[i].tail, msg);
    CU_ASSERT(strstr(msg, bad[i].part) != NULL);
  }
  snprintf(msg, sizeof msg, "%s", HEAD); /* length = rule is refused */
  char *r = strstr(msg, "length = 142.15");
  memcpy(r, "length = rule  ", 15);
  const char *path = pk_write(d, "rule.ini", msg);
  ro_error err;
  CU_ASSERT_EQUAL(ro_problem_load(path, &p, &err), RO_ERR_INPUT);
  CU_ASSERT(strstr(err.msg, "rule.ini:4: length: rule: the spline has no fixed shape") != NULL);
  const char *args[] = {"geometry", "--summary", path, NULL};
  char *out = NULL, *er = NULL;
  CU_ASSERT_EQUAL(pk_run(args, &out, &er), 2);
  free(out), free(er);
  pk_rmtree(d);
}

int main(void)
{
  CU_TestInfo tests[] = {
      {"ramp f = x reproduced", test_ramp},
      {"Bloss through the boundary conditions", test_bloss_through_bc},
      {"rejected conditions and knots", test_rejections},
      {"problem-file keys", test_problem_keys},
      CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"spline", NULL, NULL, NULL, NULL, tests}, CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
