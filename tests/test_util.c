/* Tests of the utilities: INI reading with line numbers, typed getters, CSC assembly,
 * allocation-failure injection. */
#include "testkit.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "railopt/alloc.h"
#include "railopt/csc.h"
#include "railopt/ini.h"
#include "railopt/version.h"

#include <stdlib.h>

static const char *write_tmp(const char *name, const char *text)
{
  static char path[512];
  snprintf(path, sizeof path, "/tmp/railopt_test_%s.ini", name);
  FILE *fp = fopen(path, "w");
  if (fp) {
    fputs(text, fp);
    fclose(fp);
  }
  return path;
}

static void test_ini_lines(void)
{
  const char *p = write_tmp("lines", "; comment\n[route]\nradius = 600\n\n[vehicle]\nspeed = 24.26\n");
  ro_ini *ini = NULL;
  ro_error err;
  CU_ASSERT_EQUAL(ro_ini_load(p, &ini, &err), RO_OK);
  if (!ini) return;
  const ro_ini_entry *e = ro_ini_find(ini, "vehicle", "speed");
  CU_ASSERT_PTR_NOT_NULL(e);
  if (e) CU_ASSERT_EQUAL(e->line, 6);
  CU_ASSERT_EQUAL(ro_ini_section_line(ini, "route"), 2);
  double v = 0;
  CU_ASSERT_EQUAL(ro_ini_get_double(ini, "vehicle", "speed", 1, 0, ro_range_gt(0), &v, &err), RO_OK);
  CU_ASSERT_DOUBLE_EQUAL(v, 24.26, 0.0);
  ro_ini_free(ini);
}

static void test_ini_errors(void)
{
  ro_ini *ini = NULL;
  ro_error err;
  const char *p = write_tmp("dup", "[route]\nradius = 600\nradius = 700\n");
  CU_ASSERT_EQUAL(ro_ini_load(p, &ini, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, ":3: radius: duplicate"));
  p = write_tmp("range", "[route]\nradius = -5\nname = x\n");
  CU_ASSERT_EQUAL(ro_ini_load(p, &ini, &err), RO_OK);
  double R;
  CU_ASSERT_EQUAL(ro_ini_get_double(ini, "route", "radius", 1, 0, ro_range_gt(0), &R, &err),
                  RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, ":2: radius: -5 is out of range (allowed (0, inf))"));
  CU_ASSERT_EQUAL(ro_ini_get_double(ini, "route", "name", 1, 0, ro_range_gt(0), &R, &err),
                  RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "is not a number"));
  CU_ASSERT_EQUAL(ro_ini_get_double(ini, "route", "cant", 1, 0, ro_range_ge(0), &R, &err),
                  RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, ":1: cant: missing in [route]"));
  static const ro_ini_key schema[] = {{"route", "radius"}};
  CU_ASSERT_EQUAL(ro_ini_check_keys(ini, schema, 1, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, ":3: name: unknown key in [route]"));
  ro_ini_free(ini);
  CU_ASSERT_EQUAL(ro_ini_load("/nonexistent/x.ini", &ini, &err), RO_ERR_IO);
}

static void test_ini_nomem(void)
{
  const char *p = write_tmp("nomem", "[a]\nx = 1\ny = 2\n[b]\nz = 3\n");
  for (long k = 0; k < 40; k++) {
    ro_ini *ini = NULL;
    ro_error err;
    ro_alloc_fail_after(k);
    ro_status st = ro_ini_load(p, &ini, &err);
    ro_alloc_fail_after(-1);
    CU_ASSERT(st == RO_OK || st == RO_ERR_NOMEM);
    CU_ASSERT((st == RO_OK) == (ini != NULL));
    ro_ini_free(ini);
  }
}

static void test_csc_compress(void)
{
  /* 3x3 with a duplicate (1,1) and unsorted rows */
  ro_int ti[] = {2, 0, 1, 1, 0};
  ro_int tj[] = {0, 0, 1, 1, 2};
  ro_int map[5];
  ro_csc *A = ro_csc_compress(3, 3, 5, ti, tj, map);
  CU_ASSERT_PTR_NOT_NULL_FATAL(A);
  CU_ASSERT_EQUAL(A->p[3], 4);
  CU_ASSERT_EQUAL(A->i[0], 0);
  CU_ASSERT_EQUAL(A->i[1], 2);
  CU_ASSERT_EQUAL(map[0], 1);
  CU_ASSERT_EQUAL(map[2], map[3]);
  CU_ASSERT(ro_csc_has(A, 2, 0));
  CU_ASSERT(!ro_csc_has(A, 1, 0));
  ro_csc_free(A);
}

/* The version: the macros, the string, ro_version() and meson's project version (given
 * by the test's environment, RAILOPT_PROJECT_VERSION) are one. */
static void test_version(void)
{
  char v[64];
  snprintf(v, sizeof v, "%d.%d.%d", RAILOPT_VERSION_MAJOR, RAILOPT_VERSION_MINOR,
           RAILOPT_VERSION_PATCH);
  const char *meson = getenv("RAILOPT_PROJECT_VERSION");
  printf("\n    ro_version() %s, macros %s, meson %s ", ro_version(), v, meson ? meson : "?");
  CU_ASSERT_STRING_EQUAL(ro_version(), RAILOPT_VERSION_STRING);
  CU_ASSERT_STRING_EQUAL(v, RAILOPT_VERSION_STRING);
  CU_ASSERT_PTR_NOT_NULL(meson);
  CU_ASSERT_STRING_EQUAL(meson ? meson : "", ro_version());
  CU_ASSERT_EQUAL(RAILOPT_VERSION_NUMBER, RAILOPT_VERSION_MAJOR * 10000 +
                  RAILOPT_VERSION_MINOR * 100 + RAILOPT_VERSION_PATCH);
}

/* The pattern of a square matrix plus its diagonal: rows stay sorted, an existing
 * diagonal entry is not repeated. */
static void test_csc_add_diag(void)
{
  /* 4x4, column-major mask: col 0 {1, 3}, col 1 {1}, col 2 {} , col 3 {0, 2} */
  const unsigned char mask[16] = {0, 1, 0, 1, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 1, 0};
  ro_csc *P = ro_csc_from_mask(4, 4, mask), *D = P ? ro_csc_add_diag(P, 1) : NULL;
  CU_ASSERT_PTR_NOT_NULL(D);
  if (D) {
    const ro_int p[5] = {0, 3, 4, 5, 8}, i[8] = {0, 1, 3, 1, 2, 0, 2, 3};
    CU_ASSERT_EQUAL(D->p[4], 8);
    for (int k = 0; k < 5; k++) CU_ASSERT_EQUAL(D->p[k], p[k]);
    for (int k = 0; k < 8; k++) CU_ASSERT_EQUAL(D->i[k], i[k]);
    CU_ASSERT_PTR_NOT_NULL(D->x);
  }
  ro_csc *R = ro_csc_alloc(2, 3, 0, 0);
  CU_ASSERT_PTR_NULL(R ? ro_csc_add_diag(R, 0) : NULL);  /* not square */
  ro_csc_free(R), ro_csc_free(D), ro_csc_free(P);
}

int main(void)
{
  CU_TestInfo ini_tests[] = {
      {"line numbers and typed getters", test_ini_lines},
      {"errors name file, line, key, range", test_ini_errors},
      {"allocation failures are clean", test_ini_nomem},
      CU_TEST_INFO_NULL};
  CU_TestInfo csc_tests[] = {{"triplet compression and map", test_csc_compress},
                             {"pattern plus diagonal", test_csc_add_diag},
                             CU_TEST_INFO_NULL};
  CU_TestInfo version_tests[] = {{"ro_version, macros, meson", test_version},
                                 CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"ini", NULL, NULL, NULL, NULL, ini_tests},
                           {"csc", NULL, NULL, NULL, NULL, csc_tests},
                           {"version", NULL, NULL, NULL, NULL, version_tests},
                           CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
