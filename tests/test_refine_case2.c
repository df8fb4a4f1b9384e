/* Long runs of issue 10 (suite slow; tests/test_refine.c covers the same code on
 * abs-sine in the fast suite): the observed order of QF1 in case 2's mesh study
 * (ro_design_mesh_study, each level warm-started from the last), against
 * docs/collocation.md section 5.4: Radau IIA at h = 2, 1, 0.5 m at least 4.5 (measured
 * 4.86); Hermite-Simpson at 1, 0.5, 0.25 m at least 2.5 (measured 2.79: order reduction
 * on the stiff model, not the objective, which converges at order 4 on abs-sine). */
#include "testkit.h"

#include <math.h>
#include <stdio.h>

#include "railopt/pipeline.h"
#include "railopt/railopt.h"

static void study(ro_scheme sch, double h, double min_order)
{
  static ro_problem p;
  ro_error err;
  CU_ASSERT_EQUAL_FATAL(ro_problem_load(tk_path("problems/zboinski2021/case02.ini"), &p, &err), RO_OK);
  p.mesh.scheme = sch;
  p.mesh.h_max = p.mesh.h_min = h;
  p.solver.progress = 0;
  ro_mesh_level lev[3];
  CU_ASSERT_EQUAL_FATAL(ro_design_mesh_study(&p, 3, lev, &err), RO_OK);
  for (int k = 0; k < 3; k++) {
    printf("\n    %s h %g: %d iterations, QF1 %.12f (CVODES %.12f) ", ro_scheme_name(sch),
           lev[k].h_max, lev[k].iterations, lev[k].objective, lev[k].objective_sim);
    CU_ASSERT(lev[k].status == RO_SOLVE_CONVERGED || lev[k].status == RO_SOLVE_ACCEPTABLE);
  }
  printf("order %.2f ", lev[2].order);
  CU_ASSERT(lev[2].order >= min_order);
}

static void test_radau(void) { study(RO_SCHEME_RADAU3, 2.0, 4.5); }
static void test_hermite_simpson(void) { study(RO_SCHEME_HERMITE_SIMPSON, 1.0, 2.5); }

int main(void)
{
  CU_TestInfo tests[] = {{"case 2 mesh study, Radau IIA: order >= 4.5", test_radau},
                         {"case 2 mesh study, Hermite-Simpson: order >= 2.5", test_hermite_simpson},
                         CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"refine_case2", NULL, NULL, NULL, NULL, tests}, CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
