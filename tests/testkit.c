/* Test kit (testkit.h). */
#include "testkit.h"

#include <CUnit/Basic.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* 1 if name contains one of the '|'-separated alternatives of list. */
static int matches(const char *name, const char *list)
{
  for (const char *a = list; *a;) {
    const char *bar = strchr(a, '|');
    size_t n = bar ? (size_t)(bar - a) : strlen(a);
    char alt[256];
    snprintf(alt, sizeof alt, "%.*s", (int)(n < sizeof alt ? n : sizeof alt - 1), a);
    if (n > 0 && strstr(name, alt)) return 1;
    a += bar ? n + 1 : n;
  }
  return 0;
}

/* TK_CASES=TEXT in the environment: only the cases whose name contains TEXT run (TEXT may
 * list alternatives A|B|...; a leading '!' runs every case but those), the others are
 * inactive and not counted as failures (docs/testing.md: timing a case, and the programs
 * whose solve cases run in the plain build only, tests/meson.build ro_part). */
static void select_cases(void)
{
  const char *only = getenv("TK_CASES");
  if (!only || !*only) return;
  int except = only[0] == '!';
  CU_set_fail_on_inactive(CU_FALSE);
  for (CU_pSuite s = CU_get_registry()->pSuite; s; s = s->pNext)
    for (CU_pTest t = s->pTest; t; t = t->pNext)
      if (matches(t->pName, only + except) == except) CU_set_test_active(t, CU_FALSE);
}

int tk_run(CU_SuiteInfo *suites)
{
  if (CU_initialize_registry() != CUE_SUCCESS) return 2;
  if (CU_register_suites(suites) != CUE_SUCCESS) {
    CU_cleanup_registry();
    return 2;
  }
  select_cases();
  CU_basic_set_mode(CU_BRM_VERBOSE);
  CU_basic_run_tests();
  unsigned failed = CU_get_number_of_failures() + CU_get_number_of_tests_failed();
  unsigned suites_failed = CU_get_number_of_suites_failed();
  CU_cleanup_registry();
  return (failed || suites_failed) ? 1 : 0;
}

int tk_main(int argc, char **argv, CU_SuiteInfo *fast, CU_SuiteInfo *slow)
{
  if (argc == 1) return tk_run(fast);
  if (argc == 2 && strcmp(argv[1], "--slow") == 0) return tk_run(slow);
  fprintf(stderr, "%s: unknown argument '%s' (allowed: none for the fast cases, --slow)\n",
          argv[0], argv[1]);
  return 2;
}

const char *tk_path(const char *rel)
{
  static char buf[4096];
  const char *root = getenv("RAILOPT_SOURCE_ROOT");
  snprintf(buf, sizeof buf, "%s/%s", root ? root : ".", rel);
  return buf;
}

static unsigned long long rng_state = 0x9E3779B97F4A7C15ull;

void tk_seed(unsigned long seed) { rng_state = 0x9E3779B97F4A7C15ull ^ (unsigned long long)seed; }

double tk_rand(double lo, double hi)
{
  /* xorshift64* */
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  unsigned long long r = rng_state * 2685821657736338717ull;
  double u = (double)(r >> 11) * (1.0 / 9007199254740992.0);
  return lo + (hi - lo) * u;
}

int tk_check_jacobian(tk_vecfn F, void *ctx, int m, int n, const double *x,
                      const double *J, const double *scale, double step, double rtol,
                      double atol, double *worst, const char *label)
{
  double *xp = malloc(sizeof(double) * (size_t)n);
  double *fp = malloc(sizeof(double) * (size_t)m);
  double *fm = malloc(sizeof(double) * (size_t)m);
  int nfail = 0;
  *worst = 0.0;
  if (!xp || !fp || !fm) {
    free(xp), free(fp), free(fm);
    return -1;
  }
  memcpy(xp, x, sizeof(double) * (size_t)n);
  for (int j = 0; j < n; j++) {
    double h = step * fmax(1.0, fabs(x[j])) * (scale ? scale[j] : 1.0);
    xp[j] = x[j] + h;
    int r1 = F(ctx, xp, fp);
    xp[j] = x[j] - h;
    int r2 = F(ctx, xp, fm);
    xp[j] = x[j];
    if (r1 || r2) {
      nfail++;
      continue;
    }
    for (int i = 0; i < m; i++) {
      double d = (fp[i] - fm[i]) / (2.0 * h);
      double a = J[i + (size_t)m * j];
      double err = fabs(a - d);
      double ref = fmax(fabs(a), fabs(d));
      double rel = ref > 0 ? err / ref : 0.0;
      if (err > rtol * ref + atol) {
        if (nfail < 8)
          printf("  %s: entry (%d,%d): analytic %.10e, difference %.10e, rel %.2e\n",
                 label ? label : "jacobian", i, j, a, d, rel);
        nfail++;
      }
      if (err > atol && rel > *worst) *worst = rel;
    }
  }
  free(xp), free(fp), free(fm);
  return nfail;
}
