/* Tests of `railopt validate` run as a program ($RAILOPT_CLI): the JSON rows of a mesh
 * sequence against the analytic optima (docs/validation.md), the observed order of the
 * trapezoidal rule, derivative checks, and usage errors. */
#include "pkit.h"
#include "testkit.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int setup(void) { return getenv("RAILOPT_CLI") ? 0 : 1; }
static int cleanup(void) { return 0; }

/* Parse stdout of `railopt validate args...` as a JSON array; *rc its exit status. */
static cJSON *run_json(const char *const *args, int *rc)
{
  char *so = NULL, *se = NULL;
  *rc = pk_run(args, &so, &se);
  cJSON *j = so ? cJSON_Parse(so) : NULL;
  free(so), free(se);
  return j;
}

/* Minimum-energy double integrator, J* = 6 (Pontryagin): the trapezoidal error falls as
 * h^2, so the observed order between levels is 2 within 0.1. */
static void test_trapezoidal_order(void)
{
  const char *args[] = {"validate", "min-energy", "--scheme", "trapezoidal", "--levels", "3",
                        "--json", NULL};
  int rc;
  cJSON *j = run_json(args, &rc);
  CU_ASSERT_EQUAL(rc, 0);
  CU_ASSERT_PTR_NOT_NULL_FATAL(j);  /* nothing owned yet */
  TK_ASSERT_OR(cJSON_GetArraySize(j) == 3, done);
  for (int m = 0; m < 3; m++) {
    const cJSON *r = cJSON_GetArrayItem(j, m);
    CU_ASSERT_STRING_EQUAL(cJSON_GetObjectItem(r, "status")->valuestring, "converged");
    CU_ASSERT_DOUBLE_EQUAL(cJSON_GetObjectItem(r, "reference")->valuedouble, 6.0, 1e-15);
    double e = cJSON_GetObjectItem(r, "error")->valuedouble;
    CU_ASSERT(e > 0 && e < 0.1);
    const cJSON *o = cJSON_GetObjectItem(r, "observed_order");
    if (m == 0) {
      CU_ASSERT_TRUE(cJSON_IsNull(o));
    } else {
      CU_ASSERT_DOUBLE_EQUAL(o->valuedouble, 2.0, 0.1);
    }
  }
done:
  cJSON_Delete(j);
}

/* Hermite-Simpson on the hypersensitive problem (J* = 1.673093978373, closed form in
 * docs/validation.md): order 4 within 0.2; derivative checks pass. */
static void test_hermite_simpson_checked(void)
{
  const char *args[] = {"validate", "hypersensitive", "--scheme", "hermite-simpson",
                        "--levels", "2", "--check-derivatives", "--json", NULL};
  int rc;
  cJSON *j = run_json(args, &rc);
  CU_ASSERT_EQUAL(rc, 0);
  CU_ASSERT_PTR_NOT_NULL_FATAL(j);  /* nothing owned yet */
  TK_ASSERT_OR(cJSON_GetArraySize(j) == 2, done);
  const cJSON *r = cJSON_GetArrayItem(j, 1);
  CU_ASSERT_DOUBLE_EQUAL(cJSON_GetObjectItem(r, "observed_order")->valuedouble, 4.0, 0.2);
  CU_ASSERT(fabs(cJSON_GetObjectItem(r, "error")->valuedouble) < 1e-6);
  CU_ASSERT(cJSON_GetObjectItem(r, "jacobian_worst")->valuedouble <= 1e-6);
  CU_ASSERT(cJSON_GetObjectItem(r, "hessian_worst")->valuedouble <= 1e-4);
done:
  cJSON_Delete(j);
}

/* An unknown problem or scheme, a bad level count: exit 2 with one line naming it. */
static void test_usage(void)
{
  const char *a1[] = {"validate", "no-such-problem", NULL};
  const char *a2[] = {"validate", "--scheme", "euler", NULL};
  const char *a3[] = {"validate", "--levels", "9", NULL};
  const char *const *all[] = {a1, a2, a3};
  const char *word[] = {"no-such-problem", "euler", "--levels"};
  for (int k = 0; k < 3; k++) {
    char *so = NULL, *se = NULL;
    CU_ASSERT_EQUAL(pk_run(all[k], &so, &se), 2);
    CU_ASSERT_PTR_NOT_NULL(se && strstr(se, word[k]));
    CU_ASSERT_EQUAL(se ? pk_lines(se) : 0, 1);
    free(so), free(se);
  }
}

int main(void)
{
  CU_TestInfo tests[] = {{"trapezoidal: order 2 against J* = 6", test_trapezoidal_order},
                         {"Hermite-Simpson: order 4, derivatives checked", test_hermite_simpson_checked},
                         {"usage errors: exit 2, one line", test_usage},
                         CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"validate cli", setup, cleanup, NULL, NULL, tests}, CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
