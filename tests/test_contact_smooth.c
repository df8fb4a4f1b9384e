/* Tests of the smoothed contact functions for the vehicle models (docs/contact.md
 * section 8): the quintic B-spline's three derivatives against central differences, the
 * cone on knife edges kept exactly, S1002 / UIC60 against its table away from jumps. */
#include "testkit.h"

#include <math.h>
#include <stdio.h>

#include "railopt/alloc.h"
#include "railopt/contact.h"

/* Largest |f^(r) - central difference of f^(r-1)| / (|f^(r)| + scale), r = 1..3, over
 * u in [lo, hi]; h the difference step (mm). */
static double diff_check(const ro_contact_fn *f, double lo, double hi, double h, double scale)
{
  double worst = 0.0;
  for (double u = lo; u <= hi; u += 0.0173) {
    double d[4], p[4], m[4];
    ro_contact_fn_eval(f, u, d);
    ro_contact_fn_eval(f, u + h, p);
    ro_contact_fn_eval(f, u - h, m);
    for (int r = 1; r < 4; r++) {
      double fd = (p[r - 1] - m[r - 1]) / (2 * h);
      worst = fmax(worst, fabs(d[r] - fd) / (fabs(d[r]) + scale));
    }
  }
  return worst;
}

/* S1002 on UIC60 1:40 smoothed over 0.5 mm: derivatives against differences (step 2e-5
 * mm: the differences' own error is O(h^2 f^(r+2)), measured 8.4e-7 relative at the
 * flange with h = 2e-5 and 2.1e-5 with h = 1e-4, the factor 25 of h^2), rho(0) = 0,
 * mirror wheels, and delta r against the table where no jump is within w/2. */
static void test_s1002(void)
{
  ro_contact_setup s;
  ro_contact_setup_default(&s);
  ro_contact_smooth sm;
  ro_contact_table t;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_contact_smooth_build(&s, 0.05, 0.5, &sm, &err), RO_OK);
  CU_ASSERT_EQUAL_FATAL(ro_contact_table_build(&s, 0.05, &t, &err), RO_OK);
  double worst = 0.0;
  for (int w = 0; w < 2; w++) {
    worst = fmax(worst, diff_check(&sm.rho[w], -7.0, 7.0, 2e-5, 1.0));
    worst = fmax(worst, diff_check(&sm.tg[w], -7.0, 7.0, 2e-5, 1.0));
  }
  worst = fmax(worst, diff_check(&sm.zc, -7.0, 7.0, 2e-5, 1.0));
  printf("\n    derivatives: worst %.2e", worst);
  CU_ASSERT(worst < 2e-6);
  double d[4], e[4], gap = 0.0;
  ro_contact_fn_eval(&sm.rho[0], 0.0, d);
  CU_ASSERT_DOUBLE_EQUAL(d[0], 0.0, 1e-14);
  for (double u = -6.0; u <= 6.0; u += 0.37) {
    ro_contact_fn_eval(&sm.rho[0], u, d), ro_contact_fn_eval(&sm.rho[1], -u, e);
    CU_ASSERT_DOUBLE_EQUAL(d[0], e[0], 1e-9);
  }
  const double us[3] = {1.0, 2.0, 3.0};
  for (int k = 0; k < 3; k++) {
    ro_contact_fn_eval(&sm.rho[0], us[k], d), ro_contact_fn_eval(&sm.rho[1], us[k], e);
    gap = fmax(gap, fabs(d[0] - e[0] - ro_contact_dr(&t, us[k])));
  }
  printf(", delta r at 1, 2, 3 mm within %.4f mm of the table", gap);
  CU_ASSERT(gap < 0.005);
  ro_contact_table_clear(&t);
  ro_contact_setup_clear(&s);
}

/* A cone on knife edges: the smoothing keeps lines, so rho is the table's line (the roll
 * factor Yk / (Yk - lambda rc) of docs/contact.md section 5 to 1e-4) and tan gamma the
 * cone's slope; a width of 0 gives the same. */
static void test_cone(void)
{
  const double lam = 0.05, rho = 1e-4;
  ro_contact_setup s;
  ro_contact_setup_default(&s);
  ro_profile_cone(&s.wheel[0], lam), ro_profile_cone(&s.wheel[1], lam);
  ro_profile_knife(&s.rail[0], rho), ro_profile_knife(&s.rail[1], rho);
  s.incline = 0.0;
  double Yk = 0.5 * s.gauge + sqrt(2 * rho * s.gauge_depth), rc = s.r0 + lam * (750.0 - Yk);
  double fac = Yk / (Yk - lam * rc);
  for (int k = 0; k < 2; k++) {
    ro_contact_smooth sm;
    ro_error err;
    CU_ASSERT_EQUAL_FATAL(ro_contact_smooth_build(&s, 0.1, k ? 0.0 : 0.5, &sm, &err), RO_OK);
    for (double u = -4.0; u <= 4.0; u += 0.31) {
      double d[4], g[4];
      ro_contact_fn_eval(&sm.rho[0], u, d), ro_contact_fn_eval(&sm.tg[1], u, g);
      CU_ASSERT_DOUBLE_EQUAL(d[0], lam * fac * u, 1e-4 * fabs(lam * u) + 1e-12);
      CU_ASSERT_DOUBLE_EQUAL(d[1], lam * fac, 1e-4 * lam);
      CU_ASSERT_DOUBLE_EQUAL(g[0], lam, 1e-12);
      CU_ASSERT(fabs(g[1]) < 1e-10);
    }
    /* the centre's rise against the search's height (test contact: the closed form) */
    ro_contact_row r0, r;
    CU_ASSERT_EQUAL_FATAL(ro_contact_at(&s, 0.0, &r0, &err), RO_OK);
    double zgap = 0.0, zmax = 0.0;
    for (double u = -4.0; u <= 4.0; u += 0.31) {
      double d[4];
      CU_ASSERT_EQUAL_FATAL(ro_contact_at(&s, u, &r, &err), RO_OK);
      ro_contact_fn_eval(&sm.zc, u, d);
      zgap = fmax(zgap, fabs(d[0] - (r.z - r0.z))), zmax = fmax(zmax, fabs(r.z - r0.z));
    }
    printf("%s centre rise within %.1e mm of the search (largest %.2e mm)", k ? "," : "\n   ",
           zgap, zmax);
    CU_ASSERT(zgap < 1e-3 * zmax);
  }
}

/* Allocation failures while the tables are built: out of memory, nothing leaked (the
 * table's rows and the smoothing's columns are the only allocations). */
static void test_nomem(void)
{
  ro_contact_setup s;
  ro_contact_setup_default(&s);
  s.umax = 1.0;
  int failed = 0;
  for (long n = 0; n < 4; n++) {
    ro_contact_smooth sm;
    ro_error err;
    ro_alloc_fail_after(n);
    ro_status st = ro_contact_smooth_build(&s, 0.5, 0.5, &sm, &err);
    ro_alloc_fail_after(-1);
    if (st == RO_ERR_NOMEM) failed++;
    else CU_ASSERT_EQUAL(st, RO_OK);
  }
  CU_ASSERT_EQUAL(failed, 2);
}

int main(void)
{
  CU_TestInfo basic[] = {{"cone on knife edges kept", test_cone},
                         {"S1002 / UIC60: derivatives, mirror, delta r", test_s1002},
                         {"allocation failures", test_nomem},
                         CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"contact_smooth", NULL, NULL, NULL, NULL, basic},
                           CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
