/* The report of a sweep folder (report.h, ro_sweep_report_write): report.md, the tables
 * as CSV, sweep.json (records and derived values), all written atomically; and
 * timings.csv, the one file that depends on the run (wall times). */
#include "railopt/report.h"
#include "report/json_util.h"
#include "railopt/alloc.h"
#include "railopt/fileio.h"
#include "util/util_impl.h"
#include "report/sweep_report_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef void (*writer_fn)(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows);

/* Write out/name atomically with fn. */
static ro_status write_with(const char *out, const char *name, writer_fn fn,
                            const ro_sweep_set *set, const ro_sweep_row_ *rows, ro_error *err)
{
  char path[RO_PATH_LEN + 32];
  snprintf(path, sizeof path, "%s/%s", out, name);
  ro_afile *f;
  ro_status st = ro_afile_open(path, &f, err);
  if (st != RO_OK) return st;
  fn(f->fp, set, rows);
  return ro_afile_commit(f, err);
}

/* CSV number: %.10g, empty when absent. */
static const char *cn(char *b, double v) { return ro_fmt_(b, "%.10g", v, ""); }

static void csv_table1(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows)
{
  (void)rows;
  char b[9][48];
  fprintf(fp, "case,file,degree,R_m,H_m,v_m_s,a_unb_m_s2,l0_m,l0_rule_m,l0_printed_m,l0_rule_minus_printed_m,flagged\n");
  for (ro_int i = 0; i < set->n; i++) {
    const ro_sweep_case *c = &set->c[i];
    fprintf(fp, "%d,%s,%d,%s,%s,%s,%s,%s,%s,%s,%s,%d\n", c->case_number, c->file, c->degree,
            cn(b[0], c->R), cn(b[1], c->H), cn(b[2], c->v), cn(b[3], c->a_unb), cn(b[4], c->l0),
            cn(b[5], c->l0_rule), cn(b[6], c->l0_printed), cn(b[7], c->l0_rule - c->l0_printed),
            c->l0_flagged);
  }
}

static void csv_table2(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows)
{
  char b[8][48];
  fprintf(fp, "case,file,degree,status,type_printed,type,type_name,dev_line,dev_std,alpha,above,below,"
              "sign_changes_f_minus_x,sign_changes_ddf,x_inflection,type_of_printed_coefficients\n");
  for (ro_int i = 0; i < set->n; i++) {
    const ro_sweep_row_ *r = &rows[i];
    const ro_curv_class *k = &r->cls;
    int h = r->has_cls;
    fprintf(fp, "%d,%s,%d,%s,%d,%d,%s,%s,%s,%s,%s,%s,%d,%d,%s,%d\n", r->c->case_number, r->c->file,
            r->c->degree, r->c->status, r->c->type_printed, h ? (int)k->type : 0,
            h ? ro_curv_type_name(k->type) : "", cn(b[0], h ? k->dev_line : NAN),
            cn(b[1], h ? k->dev_std : NAN), cn(b[2], h ? k->alpha : NAN), cn(b[3], h ? k->above : NAN),
            cn(b[4], h ? k->below : NAN), h ? k->changes_e : -1, h ? k->changes_ddf : -1,
            cn(b[5], h ? k->x_inflection : NAN), r->has_cls_printed ? (int)r->cls_printed.type : 0);
  }
}

static void csv_table3(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows)
{
  (void)rows;
  char b[2][48];
  fprintf(fp, "case,file,status,coefficient,ours,printed\n");
  for (ro_int i = 0; i < set->n; i++) {
    const ro_sweep_case *c = &set->c[i];
    for (ro_int k = c->ncoef - 1; k >= 0; k--)
      fprintf(fp, "%d,%s,%s,A%d,%s,%s\n", c->case_number, c->file, c->status, (int)k + 3,
              ro_fmt_(b[0], "%.17g", c->A[k], ""),
              c->has_printed_A ? ro_fmt_(b[1], "%.17g", c->A_printed[k], "") : "");
  }
}

static void csv_qf1(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows)
{
  char b[13][48];
  fprintf(fp, "case,file,status,qf1_optimum,qf1_collocation,qf1_parabola,qf1_standard,"
              "optimum_over_parabola,optimum_over_standard,parabola_over_standard,qf1_seed_optimum,"
              "printed_qf1_optimum,printed_qf1_parabola,printed_qf1_standard,"
              "printed_optimum_over_parabola,printed_optimum_over_standard\n");
  for (ro_int i = 0; i < set->n; i++) {
    const ro_sweep_row_ *r = &rows[i];
    const ro_sweep_case *c = r->c;
    fprintf(fp, "%d,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", c->case_number, c->file,
            c->status, cn(b[0], c->qf1_opt), cn(b[1], c->qf1_colloc), cn(b[2], c->qf1_par),
            cn(b[3], c->qf1_std), cn(b[4], r->r_par), cn(b[5], r->r_std), cn(b[6], r->r_par_std),
            cn(b[7], c->qf1_seed), cn(b[8], c->qf1_printed_opt), cn(b[9], c->qf1_printed_par),
            cn(b[10], c->qf1_printed_std), cn(b[11], c->ratio_printed_par),
            cn(b[12], c->ratio_printed_std));
  }
}

static void csv_timings(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows)
{
  (void)rows;
  char b[48];
  fprintf(fp, "case,file,status,iterations,wall_s\n");
  for (ro_int i = 0; i < set->n; i++) {
    const ro_sweep_case *c = &set->c[i];
    fprintf(fp, "%d,%s,%s,%d,%s\n", c->case_number, c->file, c->status, c->iterations,
            ro_fmt_(b, "%.3f", c->wall_s, ""));
  }
}

static void md(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows)
{
  ro_sweep_md_(fp, set, rows);
}

/* The derived values of a row as JSON. */
static void add_derived(cJSON *o, const ro_sweep_row_ *r)
{
  const ro_curv_class *k = &r->cls;
  cJSON *d = cJSON_AddObjectToObject(o, "derived");
  if (!d) return;
  cJSON_AddNumberToObject(d, "type", r->has_cls ? (int)k->type : 0);
  cJSON_AddStringToObject(d, "type_name", r->has_cls ? ro_curv_type_name(k->type) : "");
  ro_json_add_num_(d, "dev_line", r->has_cls ? k->dev_line : NAN);
  ro_json_add_num_(d, "dev_std", r->has_cls ? k->dev_std : NAN);
  ro_json_add_num_(d, "alpha", r->has_cls ? k->alpha : NAN);
  ro_json_add_num_(d, "above", r->has_cls ? k->above : NAN);
  ro_json_add_num_(d, "below", r->has_cls ? k->below : NAN);
  cJSON_AddNumberToObject(d, "sign_changes_f_minus_x", r->has_cls ? k->changes_e : -1);
  cJSON_AddNumberToObject(d, "sign_changes_ddf", r->has_cls ? k->changes_ddf : -1);
  ro_json_add_num_(d, "x_inflection", r->has_cls ? k->x_inflection : NAN);
  cJSON_AddNumberToObject(d, "type_of_printed_coefficients", r->has_cls_printed ? (int)r->cls_printed.type : 0);
  ro_json_add_num_(d, "k_end_R_printed", r->k_end_printed);
  ro_json_add_num_(d, "optimum_over_parabola", r->r_par);
  ro_json_add_num_(d, "optimum_over_standard", r->r_std);
  ro_json_add_num_(d, "parabola_over_standard", r->r_par_std);
}

static ro_status write_json(const char *out, const ro_sweep_set *set, const ro_sweep_row_ *rows,
                            ro_error *err)
{
  cJSON *root = cJSON_CreateObject();
  cJSON *arr = root ? cJSON_AddArrayToObject(root, "cases") : NULL;
  int ok = arr != NULL;
  for (ro_int i = 0; ok && i < set->n; i++) {
    cJSON *o = ro_sweep_case_json_(&set->c[i], 0);
    ok = o != NULL;
    if (o) add_derived(o, &rows[i]), cJSON_AddItemToArray(arr, o);
  }
  if (ok) cJSON_AddNumberToObject(root, "shards_missing", set->nshards_missing);
  char path[RO_PATH_LEN + 32];
  snprintf(path, sizeof path, "%s/sweep.json", out);
  ro_status st = ok ? ro_json_write_(path, root, err) : ro_error_set(err, RO_ERR_NOMEM, "%s: out of memory", path);
  cJSON_Delete(root);
  return st;
}

ro_status ro_sweep_report_write(const char *out_dir, const ro_sweep_set *set, ro_error *err)
{
  static const struct { const char *name; writer_fn fn; } files[] = {
    {"report.md", md}, {"table1.csv", csv_table1}, {"table2.csv", csv_table2},
    {"table3.csv", csv_table3}, {"qf1.csv", csv_qf1}, {"timings.csv", csv_timings}};
  /* sweep.json, written last, is the report's commit marker: the old one goes first */
  static const char *const stale[] = {"sweep.json", "report.md", "table1.csv", "table2.csv",
                                      "table3.csv", "qf1.csv", "timings.csv"};
  ro_status st = ro_outdir_clean(out_dir, stale, (int)(sizeof stale / sizeof stale[0]), err);
  if (st != RO_OK) return st;
  ro_sweep_row_ *rows = ro_calloc((size_t)set->n + 1, sizeof *rows);
  if (!rows) return ro_error_set(err, RO_ERR_NOMEM, "report: out of memory");
  ro_sweep_rows_(set, rows);
  for (size_t k = 0; st == RO_OK && k < sizeof files / sizeof files[0]; k++)
    st = write_with(out_dir, files[k].name, files[k].fn, set, rows, err);
  if (st == RO_OK) st = write_json(out_dir, set, rows, err);
  ro_free(rows);
  return st;
}
