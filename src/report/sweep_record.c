/* The record of one case of a sweep as JSON, written atomically and read back exactly
 * (report.h; docs/study.md, "Files").  Numbers are printed by libcjson with enough digits
 * for an exact round trip, so a report built from read-back records equals one built
 * from the originals.  NaN is written as null. */
#include "railopt/report.h"
#include "report/json_util.h"
#include "railopt/alloc.h"
#include "railopt/fileio.h"
#include "util/util_impl.h"
#include "report/sweep_report_impl.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

/* Version of the record layout; a reader rejects other versions. */
#define RECORD_VERSION 1

typedef struct dfield { const char *key; size_t off; } dfield;
typedef struct sfield { const char *key; size_t off, len; } sfield;

#define D_(k, f) {k, offsetof(ro_sweep_case, f)}
static const dfield dnum[] = {
  D_("R", R), D_("H", H), D_("v", v), D_("l0", l0), D_("l0_rule", l0_rule),
  D_("l0_printed", l0_printed), D_("a_unb", a_unb), D_("k_end_R", k_end_R),
  D_("qf1_collocation", qf1_colloc), D_("qf1_optimum", qf1_opt),
  D_("qf1_standard", qf1_std), D_("qf1_parabola", qf1_par),
  D_("qf1_seed_optimum", qf1_seed), D_("defect_max", defect_max),
  D_("kkt_error", kkt_error), D_("qf1_relative_difference", rel_diff), D_("wall_s", wall_s),
  D_("printed_qf1_optimum", qf1_printed_opt), D_("printed_qf1_parabola", qf1_printed_par),
  D_("printed_qf1_standard", qf1_printed_std),
  D_("printed_ratio_optimum_parabola", ratio_printed_par),
  D_("printed_ratio_optimum_standard", ratio_printed_std),
};
static const dfield inum[] = {
  D_("case", case_number), D_("degree", degree), D_("l0_flagged", l0_flagged),
  D_("type_printed", type_printed), D_("ok", ok), D_("iterations", iterations),
};
#undef D_
#define S_(k, f) {k, offsetof(ro_sweep_case, f), sizeof(((ro_sweep_case *)0)->f)}
static const sfield str[] = {
  S_("id", id), S_("file", file), S_("name", name), S_("status", status), S_("message", message),
};
#undef S_
#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

void ro_sweep_case_init(ro_sweep_case *c)
{
  memset(c, 0, sizeof *c);
  for (size_t k = 0; k < COUNT(dnum); k++) *(double *)((char *)c + dnum[k].off) = NAN;
  for (int i = 0; i < RO_MAX_COEF; i++) c->A[i] = c->A_printed[i] = NAN;
  snprintf(c->status, sizeof c->status, "not_run");
  c->iterations = -1;
}

cJSON *ro_sweep_case_json_(const ro_sweep_case *c, int with_wall)
{
  cJSON *o = cJSON_CreateObject();
  if (!o) return NULL;
  cJSON_AddStringToObject(o, "record", "railopt sweep case");
  cJSON_AddNumberToObject(o, "version", RECORD_VERSION);
  for (size_t k = 0; k < COUNT(str); k++)
    cJSON_AddStringToObject(o, str[k].key, (const char *)c + str[k].off);
  for (size_t k = 0; k < COUNT(inum); k++)
    cJSON_AddNumberToObject(o, inum[k].key, *(const int *)((const char *)c + inum[k].off));
  for (size_t k = 0; k < COUNT(dnum); k++)
    if (with_wall || dnum[k].off != offsetof(ro_sweep_case, wall_s))
      ro_json_add_num_(o, dnum[k].key, *(const double *)((const char *)c + dnum[k].off));
  ro_json_add_coeffs_(o, "coefficients", c->A, c->ncoef);
  if (c->has_printed_A) ro_json_add_coeffs_(o, "printed_coefficients", c->A_printed, c->ncoef);
  return o;
}

ro_status ro_sweep_case_write(const char *path, const ro_sweep_case *c, ro_error *err)
{
  cJSON *o = ro_sweep_case_json_(c, 1);
  if (!o) return ro_error_set(err, RO_ERR_NOMEM, "%s: out of memory", path);
  ro_status st = ro_json_write_(path, o, err);
  cJSON_Delete(o);
  return st;
}

/* Number of a JSON item: NaN for null or absent. */
static double num_of(const cJSON *o, const char *key)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* Coefficients object A3..: the count found (consecutive from A3). */
static ro_int read_coeffs(const cJSON *o, const char *key, double *A)
{
  const cJSON *c = cJSON_GetObjectItemCaseSensitive(o, key);
  ro_int n = 0;
  for (; c && n < RO_MAX_COEF; n++) {
    char name[16];
    snprintf(name, sizeof name, "A%d", (int)n + 3);
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(c, name);
    if (!v) break;
    A[n] = cJSON_IsNumber(v) ? v->valuedouble : NAN;
  }
  return n;
}

static ro_status from_json(const char *path, const cJSON *o, ro_sweep_case *c, ro_error *err)
{
  const cJSON *kind = cJSON_GetObjectItemCaseSensitive(o, "record");
  if (!cJSON_IsString(kind) || strcmp(kind->valuestring, "railopt sweep case") != 0 ||
      num_of(o, "version") != RECORD_VERSION)
    return ro_error_set(err, RO_ERR_INPUT, "%s: not a railopt sweep record of version %d",
                        path, RECORD_VERSION);
  ro_sweep_case_init(c);
  for (size_t k = 0; k < COUNT(str); k++) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, str[k].key);
    if (!cJSON_IsString(v))
      return ro_error_set(err, RO_ERR_INPUT, "%s: %s: missing or not a string", path, str[k].key);
    snprintf((char *)c + str[k].off, str[k].len, "%s", v->valuestring);
  }
  for (size_t k = 0; k < COUNT(inum); k++) {
    double v = num_of(o, inum[k].key);
    *(int *)((char *)c + inum[k].off) = isfinite(v) ? (int)v : 0;
  }
  for (size_t k = 0; k < COUNT(dnum); k++)
    *(double *)((char *)c + dnum[k].off) = num_of(o, dnum[k].key);
  c->ncoef = read_coeffs(o, "coefficients", c->A);
  c->has_printed_A = read_coeffs(o, "printed_coefficients", c->A_printed) > 0;
  return RO_OK;
}

ro_status ro_sweep_case_read(const char *path, ro_sweep_case *c, ro_error *err)
{
  cJSON *o = NULL;
  ro_status st = ro_json_read_(path, &o, err);
  if (st == RO_OK) st = from_json(path, o, c, err);
  cJSON_Delete(o);
  return st;
}
