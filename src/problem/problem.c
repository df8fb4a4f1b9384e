/* Problem files: defaults, the schema, loading (problem.h, docs/problem-file.md). */
#include "problem_impl.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

/* Every allowed section and key ("*": any key, checked by the section's reader). */
static const ro_ini_key schema[] = {
    {"problem", "name"}, {"problem", "case"}, {"problem", "l0_printed"},
    {"problem", "type_printed"}, {"problem", "description"},
    {"route", "radius"}, {"route", "cant"}, {"route", "length"}, {"route", "f_adm"},
    {"route", "straight"}, {"route", "arc"}, {"route", "rail_spacing"},
    {"route", "length_min"}, {"route", "length_max"}, {"route", "length_cost"},
    {"route", "length_start"},
    {"curve", "family"}, {"curve", "degree"}, {"curve", "initial"}, {"curve", "h_cg"},
    {"curve", "knots"},
    {"curve", "A3"}, {"curve", "A4"}, {"curve", "A5"}, {"curve", "A6"}, {"curve", "A7"},
    {"curve", "A8"}, {"curve", "A9"}, {"curve", "A10"}, {"curve", "A11"}, {"curve", "A12"},
    {"curve", "A13"}, {"curve", "A14"}, {"curve", "A15"},
    {"boundary", "*"},
    {"vehicle", "model"}, {"vehicle", "parameters"}, {"vehicle", "file"}, {"vehicle", "speed"},
    {"scenario *", "model"}, {"scenario *", "parameters"}, {"scenario *", "file"},
    {"scenario *", "speed"}, {"scenario *", "weight"}, {"scenario *", "role"},
    {"objective", "kind"}, {"objective", "output"}, {"objective", "terms"}, {"objective", "combine"}, {"objective", "pct"},
    {"constraints", "*"},
    {"collocation", "scheme"}, {"collocation", "h_max"}, {"collocation", "h_min"}, {"collocation", "h_first"},
    {"collocation", "growth"}, {"collocation", "abs_quadrature"}, {"collocation", "mesh_tol"},
    {"collocation", "mesh_max_refine"},
    {"solver", "tol"}, {"solver", "max_iter"}, {"solver", "time_limit"},
    {"solver", "hessian"}, {"solver", "print_level"}, {"solver", "progress"},
    {"solver", "option_file"}, {"solver", "feasibility"},
    {"ipopt", "*"},
    {"simulation", "rtol"}, {"simulation", "atol"}, {"simulation", "linsol"},
    {"simulation", "ds_out"}, {"simulation", "max_steps"}, {"simulation", "verify_rtol"},
    {"output", "dir"},
};

void ro_problem_default(ro_problem *p)
{
  memset(p, 0, sizeof *p);
  ro_curve c;
  ro_curve_init(&c, RO_FAM_POLY, 9, 0.0, NULL);
  p->route = ro_route_make(0.0, 0.0, 0.0, c);
  p->length_from_rule = 1;
  p->f_adm = RO_F_ADM_DEFAULT;
  p->initial = RO_INIT_STANDARD;
  snprintf(p->model, sizeof p->model, "wagon2");
  p->objective.kind = RO_OBJ_MEAN_ABS;
  snprintf(p->objective.output, sizeof p->objective.output, "a_b");
  p->mesh = ro_mesh_settings_default();
  p->solver = ro_solver_settings_default();
  p->sim = ro_sim_settings_default();
  p->verify_rtol = 1e-10;
  p->feasibility = 1;
}

/* Folder of path into dir ("." when it has none). */
static void folder_of(const char *path, char *dir, size_t len)
{
  const char *slash = strrchr(path, '/');
  if (!slash) snprintf(dir, len, ".");
  else if (slash == path) snprintf(dir, len, "/");
  else snprintf(dir, len, "%.*s", (int)(slash - path), path);
}

ro_status ro_problem_load(const char *path, ro_problem *p, ro_error *err)
{
  return ro_problem_load_flags(path, 0u, p, err);
}

ro_status ro_problem_load_flags(const char *path, unsigned flags, ro_problem *p,
                                ro_error *err)
{
  ro_error_clear(err);
  ro_problem_default(p);
  if (strlen(path) >= sizeof p->path)
    return ro_error_set(err, RO_ERR_INPUT, "%s: path too long (allowed < %d characters)",
                        path, RO_PATH_LEN);
  snprintf(p->path, sizeof p->path, "%s", path);
  ro_ini *ini = NULL;
  ro_status st = ro_ini_load(path, &ini, err);
  if (st != RO_OK) return st;
  ro_pb_reader rd = {ini, p, err, "", flags};
  folder_of(path, rd.dir, sizeof rd.dir);
  st = ro_ini_check_keys(ini, schema, (ro_int)(sizeof schema / sizeof schema[0]), err);
  ro_status (*const readers[])(ro_pb_reader *) = {
      ro_pb_read_meta,     ro_pb_read_curve,     ro_pb_read_vehicle, ro_pb_read_route,
      ro_pb_check_vehicle,
      ro_pb_read_boundary, ro_pb_read_objective, ro_pb_read_numerics, ro_pb_check_sizes,  ro_pb_read_output};
  for (size_t i = 0; st == RO_OK && i < sizeof readers / sizeof readers[0]; i++)
    st = readers[i](&rd);
  ro_error sub;
  if (st == RO_OK && ro_route_check(&p->route, &sub) != RO_OK) /* a guard: not expected */
    st = ro_error_set(err, RO_ERR_INPUT, "%s: route: %s", path, sub.msg);
  ro_ini_free(ini);
  return st;
}

double ro_problem_a_unb_at(const ro_problem *p, double v)
{
  const ro_route *r = &p->route;
  return v * v / r->R - RO_G * r->H / (2.0 * r->b0); /* docs/problem-file.md */
}

double ro_problem_a_unb(const ro_problem *p) { return ro_problem_a_unb_at(p, p->v); }

int ro_problem_l0_flagged(const ro_problem *p)
{
  if (!(p->l0_rule > 0) || !(p->l0_printed > 0)) return 0;
  return fabs(p->l0_printed - p->l0_rule) > RO_L0_FLAG_RTOL * p->l0_rule;
}

ro_status ro_pb_copy(ro_pb_reader *rd, const ro_ini_entry *e, char *dst, size_t len)
{
  if (strlen(e->value) >= len)
    return ro_ini_error(rd->ini, e, rd->err, "value too long (allowed up to %zu characters)",
                        len - 1);
  snprintf(dst, len, "%s", e->value);
  return RO_OK;
}

ro_status ro_pb_join(ro_pb_reader *rd, const ro_ini_entry *e, char *dst, size_t len)
{
  char full[2 * RO_PATH_LEN];
  if (e->value[0] == '/' || strcmp(rd->dir, ".") == 0) snprintf(full, sizeof full, "%s", e->value);
  else snprintf(full, sizeof full, "%s/%s", rd->dir, e->value);
  if (strlen(full) >= len)
    return ro_ini_error(rd->ini, e, rd->err, "path too long (allowed up to %zu characters)",
                        len - 1);
  snprintf(dst, len, "%s", full);
  return RO_OK;
}

ro_status ro_pb_ipopt_file(ro_pb_reader *rd, const ro_ini_entry *e)
{
  if (rd->flags & RO_LOAD_ALLOW_IPOPT_FILES) return RO_OK;
  return ro_ini_error(rd->ini, e, rd->err, "an Ipopt file option is refused from a problem "
                      "file (allowed: only with the command-line flag --allow-ipopt-files; "
                      "docs/problem-file.md)");
}

ro_status ro_pb_path(ro_pb_reader *rd, const ro_ini_entry *e, char *dst, size_t len)
{
  char full[2 * RO_PATH_LEN];
  if (e->value[0] == '\0')
    return ro_ini_error(rd->ini, e, rd->err, "empty path (allowed: a readable file)");
  if (e->value[0] == '/') snprintf(full, sizeof full, "%s", e->value);
  else snprintf(full, sizeof full, "%s/%s", rd->dir, e->value);
  if (strlen(full) >= len)
    return ro_ini_error(rd->ini, e, rd->err, "path too long (allowed up to %zu characters)",
                        len - 1);
  struct stat sb;
  FILE *fp = (stat(full, &sb) == 0 && S_ISREG(sb.st_mode)) ? fopen(full, "r") : NULL;
  if (!fp)
    return ro_ini_error(rd->ini, e, rd->err,
                        "cannot read '%s' (allowed: a readable file; a relative path is "
                        "taken from the problem file's folder)", full);
  fclose(fp);
  snprintf(dst, len, "%s", full);
  return RO_OK;
}

int ro_pb_is_name(const char *s)
{
  if (!(isalpha((unsigned char)*s) || *s == '_')) return 0;
  for (s++; *s; s++)
    if (!(isalnum((unsigned char)*s) || *s == '_')) return 0;
  return 1;
}
