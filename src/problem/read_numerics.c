/* [collocation], [solver], [ipopt] and [simulation] of a problem file
 * (docs/problem-file.md). */
#include "problem_impl.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const linsol_list[] = {"dense", "klu", NULL};

/* abs_quadrature, mesh_tol and mesh_max_refine (docs/problem-file.md). */
static ro_status read_refinement(ro_pb_reader *rd, ro_mesh_settings *m)
{
  const char *aq[RO_ABS_COUNT + 1];
  for (int i = 0; i < RO_ABS_COUNT; i++) aq[i] = ro_abs_quad_name((ro_abs_quad)i);
  aq[RO_ABS_COUNT] = NULL;
  int a = (int)m->abs_quad;
  ro_status st = ro_ini_get_choice(rd->ini, "collocation", "abs_quadrature", 0, a, aq, &a, rd->err);
  m->abs_quad = (ro_abs_quad)a;
  if (st == RO_OK)
    st = ro_ini_get_double(rd->ini, "collocation", "mesh_tol", 0, m->tol,
                           ro_range_closed(0.0, 1e-2), &m->tol, rd->err);
  if (st == RO_OK)
    st = ro_ini_get_int(rd->ini, "collocation", "mesh_max_refine", 0, m->max_refine, 0, 50,
                        &m->max_refine, rd->err);
  return st;
}

static ro_status read_collocation(ro_pb_reader *rd)
{
  const ro_ini *ini = rd->ini;
  ro_mesh_settings *m = &rd->p->mesh;
  const char *schemes[RO_SCHEME_COUNT + 1];
  for (int i = 0; i < RO_SCHEME_COUNT; i++) schemes[i] = ro_scheme_name((ro_scheme)i);
  schemes[RO_SCHEME_COUNT] = NULL;
  int s = (int)m->scheme;
  ro_status st = ro_ini_get_choice(ini, "collocation", "scheme", 0, s, schemes, &s, rd->err);
  m->scheme = (ro_scheme)s;
  if (st == RO_OK)
    st = ro_ini_get_double(ini, "collocation", "h_max", 0, m->h_max,
                           ro_range_left_open(0.0, 50.0), &m->h_max, rd->err);
  if (st == RO_OK) /* default h_min = h_max: uniform intervals */
    st = ro_ini_get_double(ini, "collocation", "h_min", 0, m->h_max,
                           ro_range_left_open(0.0, m->h_max), &m->h_min, rd->err);
  if (st == RO_OK) /* default 0: the first mesh is h_max's (also when h_max is rescaled) */
    st = ro_ini_get_double(ini, "collocation", "h_first", 0, m->h_first,
                           ro_range_closed(m->h_max, 50.0), &m->h_first, rd->err);
  if (st == RO_OK)
    st = ro_ini_get_double(ini, "collocation", "growth", 0, m->growth,
                           ro_range_left_open(1.0, 10.0), &m->growth, rd->err);
  if (st == RO_OK) st = read_refinement(rd, m);
  return st;
}

static ro_status read_solver(ro_pb_reader *rd)
{
  const ro_ini *ini = rd->ini;
  ro_solver_settings *s = &rd->p->solver;
  ro_error *err = rd->err;
  int h = (int)s->hessian;
  const char *hessian_list[RO_HESSIAN_COUNT + 1]; /* in the order of ro_hessian */
  for (int k = 0; k < RO_HESSIAN_COUNT; k++) hessian_list[k] = ro_hessian_name((ro_hessian)k);
  hessian_list[RO_HESSIAN_COUNT] = NULL;
  ro_status st = ro_ini_get_double(ini, "solver", "tol", 0, s->tol,
                                   ro_range_left_open(0.0, 1e-2), &s->tol, err);
  if (st == RO_OK)
    st = ro_ini_get_int(ini, "solver", "max_iter", 0, s->max_iter, 0, 1000000, &s->max_iter, err);
  if (st == RO_OK)
    st = ro_ini_get_double(ini, "solver", "time_limit", 0, s->time_limit, ro_range_ge(0.0),
                           &s->time_limit, err);
  if (st == RO_OK) st = ro_ini_get_choice(ini, "solver", "hessian", 0, h, hessian_list, &h, err);
  s->hessian = (ro_hessian)h;
  if (st == RO_OK)
    st = ro_ini_get_int(ini, "solver", "print_level", 0, s->print_level, 0, 12,
                        &s->print_level, err);
  if (st == RO_OK)
    st = ro_ini_get_int(ini, "solver", "progress", 0, s->progress, 0, 1, &s->progress, err);
  if (st == RO_OK)
    st = ro_ini_get_int(ini, "solver", "feasibility", 0, rd->p->feasibility, 0, 1,
                        &rd->p->feasibility, err);
  const ro_ini_entry *e = ro_ini_find(ini, "solver", "option_file");
  if (st == RO_OK && e) st = ro_pb_ipopt_file(rd, e);
  if (st == RO_OK && e) st = ro_pb_path(rd, e, s->option_file, sizeof s->option_file);
  return st;
}

/* An Ipopt option name: lower-case letters, digits and '_'. */
static int ipopt_name(const char *k)
{
  if (!islower((unsigned char)*k)) return 0;
  for (; *k; k++)
    if (!(islower((unsigned char)*k) || isdigit((unsigned char)*k) || *k == '_')) return 0;
  return 1;
}

static ro_status read_ipopt(ro_pb_reader *rd)
{
  ro_solver_settings *s = &rd->p->solver;
  for (ro_int i = 0; i < rd->ini->n; i++) {
    const ro_ini_entry *e = &rd->ini->e[i];
    if (strcmp(e->section, "ipopt") != 0) continue;
    if (!ipopt_name(e->key) || strlen(e->key) >= sizeof s->opt[0].key)
      return ro_ini_error(rd->ini, e, rd->err, "not an Ipopt option name (allowed: lower-case "
                          "letters, digits, '_', fewer than %zu characters)",
                          sizeof s->opt[0].key);
    if (s->nopt >= RO_SOLVER_MAX_OPTIONS)
      return ro_ini_error(rd->ini, e, rd->err, "too many Ipopt options (allowed at most %d)",
                          RO_SOLVER_MAX_OPTIONS);
    if (e->value[0] == '\0')
      return ro_ini_error(rd->ini, e, rd->err, "empty value (allowed: a number or a word)");
    ro_ipopt_option *o = &s->opt[s->nopt];
    int file = strcmp(e->key, "output_file") == 0 || strcmp(e->key, "option_file_name") == 0;
    ro_status st = file ? ro_pb_ipopt_file(rd, e) : RO_OK;
    if (st == RO_OK)
      st = file ? ro_pb_join(rd, e, o->value, sizeof o->value)  /* from the file's folder */
                : ro_pb_copy(rd, e, o->value, sizeof o->value);
    if (st != RO_OK) return st;
    snprintf(o->key, sizeof o->key, "%s", e->key);
    o->line = e->line;
    s->nopt++;
  }
  return RO_OK;
}

static ro_status read_simulation(ro_pb_reader *rd)
{
  const ro_ini *ini = rd->ini;
  ro_sim_settings *s = &rd->p->sim;
  ro_error *err = rd->err;
  int ls = (int)s->linsol, steps = (int)s->max_steps;
  ro_status st = ro_ini_get_double(ini, "simulation", "rtol", 0, s->rtol,
                                   ro_range_closed(1e-12, 1e-3), &s->rtol, err);
  if (st == RO_OK)
    st = ro_ini_get_double(ini, "simulation", "atol", 0, s->atol, ro_range_closed(0.0, 1e-3),
                           &s->atol, err);
  if (st == RO_OK) st = ro_ini_get_choice(ini, "simulation", "linsol", 0, ls, linsol_list, &ls, err);
  s->linsol = (ro_linsol)ls;
  if (st == RO_OK)
    st = ro_ini_get_double(ini, "simulation", "ds_out", 0, s->ds_out,
                           ro_range_closed(0.0, 100.0), &s->ds_out, err);
  if (st == RO_OK)
    st = ro_ini_get_int(ini, "simulation", "max_steps", 0, steps, 1, 1000000000, &steps, err);
  s->max_steps = steps;
  if (st == RO_OK)
    st = ro_ini_get_double(ini, "simulation", "verify_rtol", 0, rd->p->verify_rtol,
                           ro_range_closed(1e-12, 1e-3), &rd->p->verify_rtol, err);
  return st;
}

ro_status ro_pb_read_numerics(ro_pb_reader *rd)
{
  ro_status st = read_collocation(rd);
  if (st == RO_OK) st = read_solver(rd);
  if (st == RO_OK) st = read_ipopt(rd);
  if (st == RO_OK) st = read_simulation(rd);
  return st;
}
