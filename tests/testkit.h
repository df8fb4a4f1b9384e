/* Test kit shared by the CUnit programs: running suites, paths, random points and
 * central-difference checks of Jacobians. */
#ifndef RAILOPT_TESTKIT_H
#define RAILOPT_TESTKIT_H

#include <CUnit/CUnit.h>

/** CU_ASSERT(cond), then `goto label` when it failed.  For a test that owns memory at
 *  that point: a *_FATAL assert would return from the test without freeing it (a leak
 *  under ASan), so the test jumps to its cleanup instead (STYLE.md, Tests). */
#define TK_ASSERT_OR(cond, label)                                                   \
  do {                                                                              \
    CU_BOOL tk_ok_ = (cond) ? CU_TRUE : CU_FALSE;                                   \
    CU_assertImplementation(tk_ok_, __LINE__, #cond, __FILE__, "", CU_FALSE);       \
    if (!tk_ok_) goto label;                                                        \
  } while (0)

/** Register the NULL-terminated suites and run them; returns the process exit code
 *  (0 only if every assertion passed).  With TK_CASES=TEXT in the environment only the
 *  cases whose name contains TEXT run; TEXT may list alternatives A|B, and a leading '!'
 *  runs every case but those (docs/testing.md). */
int tk_run(CU_SuiteInfo *suites);

/** The main of a test program whose long cases are split off (docs/testing.md): no
 *  argument runs the suites `fast` (meson's default suite), `--slow` runs the suites
 *  `slow` (meson's suite 'slow', each case covered by a faster one, tests/meson.build).
 *  Returns the process exit code of tk_run, 2 for any other argument. */
int tk_main(int argc, char **argv, CU_SuiteInfo *fast, CU_SuiteInfo *slow);

/** Absolute path of a file in the source tree (RAILOPT_SOURCE_ROOT); static buffer. */
const char *tk_path(const char *rel);

/** Uniform random number in [lo, hi) from a fixed-seed generator (reproducible). */
double tk_rand(double lo, double hi);
/** Reseed the generator. */
void tk_seed(unsigned long seed);

/** A vector function out[m] = F(x[n]); returns 0 on success. */
typedef int (*tk_vecfn)(void *ctx, const double *x, double *out);

/** Worst entry of a central-difference check of a dense column-major m x n Jacobian J
 *  at x, with steps h_j = step * max(1, |x_j|) * scale_j (scale NULL: 1).  An entry
 *  fails when |J - D| > rtol * max(|J|, |D|) + atol; returns the number of failing
 *  entries and reports the worst relative error in *worst (and prints the first few
 *  failures with the label). */
int tk_check_jacobian(tk_vecfn F, void *ctx, int m, int n, const double *x,
                      const double *J, const double *scale, double step, double rtol,
                      double atol, double *worst, const char *label);

#endif
