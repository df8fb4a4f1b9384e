/* Table of a front (report.h, ro_pareto_json, ro_pareto_write; docs/cli.md, "railopt
 * pareto"): pareto.csv, one row per point, and pareto.json with the same figures and
 * the coefficients. */
#include "railopt/report.h"
#include "report/json_util.h"
#include "railopt/alloc.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* 1 if p's objective is QF1 (mean |a_b|): then "qf1" is the collocation objective. */
static int is_qf1(const ro_problem *p)
{
  return p->objective.kind == RO_OBJ_MEAN_ABS && strcmp(p->objective.output, "a_b") == 0;
}

static cJSON *point_item(const ro_problem *p, const ro_pareto *f, int k)
{
  const ro_pareto_point *pt = &f->pt[k];
  cJSON *o = cJSON_CreateObject();
  if (!o) return NULL;
  cJSON_AddNumberToObject(o, "point", k + 1);
  ro_json_add_num_(o, "value", pt->value);
  cJSON_AddBoolToObject(o, "converged", pt->outcome.converged);
  cJSON_AddStringToObject(o, "status", ro_solve_status_name(pt->outcome.status));
  if (pt->error != RO_OK) cJSON_AddStringToObject(o, "error", pt->message);
  else cJSON_AddNullToObject(o, "error");
  cJSON_AddBoolToObject(o, "warm", pt->warm);
  cJSON_AddBoolToObject(o, "predicted", pt->predicted);
  cJSON_AddNumberToObject(o, "iterations", pt->outcome.iterations);
  ro_json_add_num_(o, "objective", pt->outcome.objective);
  ro_json_add_num_(o, "objective_simulated", pt->outcome.objective_sim);
  ro_json_add_num_(o, "qf1", is_qf1(p) ? pt->outcome.objective : NAN);
  ro_json_add_num_(o, "qf1_simulated", pt->outcome.qf1_sim);
  ro_json_add_num_(o, "max_abs", pt->max_abs);
  ro_json_add_num_(o, "l0", pt->l0);
  ro_json_add_num_(o, "wall_s", pt->wall_s);
  if (pt->error == RO_OK) ro_json_add_coeffs_(o, "coefficients", pt->outcome.A, f->ncoef);
  return o;
}

char *ro_pareto_json(const ro_problem *p, const ro_pareto *f)
{
  cJSON *root = cJSON_CreateObject(), *a = NULL;
  if (root) {
    ro_json_add_path_(root, "file", p->path);
    cJSON_AddStringToObject(root, "mode", f->spec.mode == RO_PARETO_PARAM ? "param" : "epsilon");
    cJSON_AddStringToObject(root, "name", f->spec.name);
    ro_json_add_num_(root, "from", f->spec.from);
    ro_json_add_num_(root, "to", f->spec.to);
    ro_json_add_num_(root, "step", f->spec.step);
    cJSON_AddBoolToObject(root, "cold", f->spec.cold);
    cJSON_AddStringToObject(root, "objective", p->objective.output);
    ro_json_add_num_(root, "wall_s", f->t_total);
    a = cJSON_AddArrayToObject(root, "points");
  }
  for (int k = 0; a && k < f->npoints; k++) {
    cJSON *o = point_item(p, f, k);
    if (!o || !cJSON_AddItemToArray(a, o)) cJSON_Delete(o), a = NULL;
  }
  if (!a) cJSON_Delete(root), root = NULL;
  return ro_json_text_(root);
}

/* pareto.csv: one row per point. */
static ro_status write_csv(const char *dir, const ro_problem *p, const ro_pareto *f, ro_error *err)
{
  char path[RO_PATH_LEN + 16];
  snprintf(path, sizeof path, "%s/pareto.csv", dir);
  ro_afile *af;
  ro_status st = ro_afile_open(path, &af, err);
  if (st != RO_OK) return st;
  fprintf(af->fp, "point,%s,status,converged,warm,iterations,objective,objective_simulated,"
                  "qf1,qf1_simulated,max_abs,l0,wall_s", f->spec.name);
  for (ro_int i = 0; i < f->ncoef; i++) fprintf(af->fp, ",A%d", (int)i + 3);
  fputc('\n', af->fp);
  for (int k = 0; k < f->npoints; k++) {
    const ro_pareto_point *pt = &f->pt[k];
    const ro_solve_outcome *o = &pt->outcome;
    fprintf(af->fp, "%d,%.17g,%s,%d,%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.3f", k + 1,
            pt->value, pt->error != RO_OK ? "error" : ro_solve_status_name(o->status),
            o->converged, pt->warm, o->iterations, o->objective, o->objective_sim,
            is_qf1(p) ? o->objective : NAN, o->qf1_sim, pt->max_abs, pt->l0, pt->wall_s);
    for (ro_int i = 0; i < f->ncoef; i++) fprintf(af->fp, ",%.17g", pt->error ? NAN : o->A[i]);
    fputc('\n', af->fp);
  }
  return ro_afile_commit(af, err);
}

ro_status ro_pareto_write(const char *dir, const ro_problem *p, const ro_pareto *f, ro_error *err)
{
  ro_status st = ro_mkdir_p(dir, err);
  if (st == RO_OK) st = write_csv(dir, p, f, err);
  char *json = st == RO_OK ? ro_pareto_json(p, f) : NULL;
  if (st == RO_OK && !json) st = ro_error_set(err, RO_ERR_NOMEM, "report: out of memory");
  if (st == RO_OK) st = ro_write_text_(dir, "pareto.json", json, err);
  ro_free(json);
  return st;
}
