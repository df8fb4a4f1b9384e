/* [vehicle] of a problem file: model, parameter file or vehicle file, speed
 * (docs/problem-file.md). */
#include "problem_impl.h"
#include "railopt/model.h"
#include "railopt/vehicle.h"
#include "railopt/wagon2.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Models ro_model_create() knows: wagon2, and "vehicle" for a vehicle file. */
static const char *const model_names[] = {"wagon2", "vehicle", NULL};

/* `file = ...`: an element-based vehicle file (docs/vehicle-file.md); excludes
 * `parameters`, implies model = vehicle. */
static ro_status read_file(ro_pb_reader *rd, const ro_ini_entry *f, int model_given)
{
  ro_problem *p = rd->p;
  const ro_ini_entry *e = ro_ini_find(rd->ini, "vehicle", "parameters");
  if (e) return ro_ini_error(rd->ini, e, rd->err, "not used with file = (a vehicle file holds its parameters)");
  if (model_given && strcmp(p->model, "vehicle") != 0)
    return ro_ini_error(rd->ini, f, rd->err, "a vehicle file needs model = vehicle (or no model key)");
  ro_status st = ro_pb_path(rd, f, p->vehicle_file, sizeof p->vehicle_file);
  if (st == RO_OK && ro_vehicle_file_is_elements(p->vehicle_file) != 1)
    st = ro_ini_error(rd->ini, f, rd->err, "'%s' is not a vehicle file (allowed: a file with a "
                      "[vehicle] section, docs/vehicle-file.md)", p->vehicle_file);
  snprintf(p->model, sizeof p->model, "vehicle");
  return st;
}

ro_status ro_pb_read_vehicle(ro_pb_reader *rd)
{
  ro_problem *p = rd->p;
  int m = 0;
  ro_status st = ro_ini_get_choice(rd->ini, "vehicle", "model", 0, 0, model_names, &m,
                                   rd->err);
  if (st != RO_OK) return st;
  snprintf(p->model, sizeof p->model, "%s", model_names[m]);
  const ro_ini_entry *f = ro_ini_find(rd->ini, "vehicle", "file");
  if (f) st = read_file(rd, f, ro_ini_find(rd->ini, "vehicle", "model") != NULL);
  else if (m == 1)
    st = ro_error_set(rd->err, RO_ERR_INPUT, "%s:%d: file: missing in [vehicle] (required with model = vehicle)",
                      rd->ini->path, ro_ini_section_line(rd->ini, "vehicle"));
  if (st != RO_OK) return st;
  const ro_ini_entry *e = ro_ini_find(rd->ini, "vehicle", "parameters");
  if (e && !f) st = ro_pb_path(rd, e, p->vehicle_file, sizeof p->vehicle_file);
  if (st != RO_OK) return st;
  /* speed: (0, 150] m/s, far above any railway speed yet finite */
  return ro_ini_get_double(rd->ini, "vehicle", "speed", 1, 0.0, ro_range_left_open(0.0, 150.0),
                           &p->v, rd->err);
}

/* A vehicle's b0 against the route's rail_spacing = 2 b0 (relative 1e-9, as
 * ro_vehicle_spec_b0_mismatch): the cant angle asin(h / (2 b0)) and the contact geometry
 * use the same points. */
static int b0_matches(const ro_problem *p, double b0)
{
  return fabs(p->route.b0 - b0) <= 1e-9 * p->route.b0;
}

/* What the route needs of a vehicle file, read without its contact tables: the first
 * contact law whose b0 differs from the route's (*line 0: none; its b0 and name), and
 * the front offset. */
static ro_status elements_fit(const ro_problem *p, const char *path, int *line, double *b0,
                              char *name, size_t nname, double *front, ro_error *err)
{
  ro_vehicle_spec *s = NULL;
  ro_status st = ro_vehicle_spec_load_checks(path, &s, err);
  if (st != RO_OK) return st;
  ro_vehicle_info info;
  *b0 = p->route.b0;
  *line = ro_vehicle_spec_b0_mismatch(s, p->route.b0, b0, name, nname);
  ro_vehicle_spec_info(s, &info);
  *front = info.front;
  ro_vehicle_spec_free(s);
  return RO_OK;
}

/* The [route] entry of key, or the [route] section line when the key is absent (its
 * default applies). */
static ro_ini_entry route_entry(const ro_pb_reader *rd, const char *key)
{
  const ro_ini_entry *e = ro_ini_find(rd->ini, "route", key);
  if (e) return *e;
  ro_ini_entry d = {"route", (char *)key, "", ro_ini_section_line(rd->ini, "route")};
  return d;
}

/* The straight must hold the vehicle's front offset: the simulation and the
 * transcription start at rest with every body on the straight (docs/problem-file.md). */
static ro_status check_front(const ro_pb_reader *rd, double front)
{
  if (!(front > rd->p->route.Ls)) return RO_OK;
  ro_ini_entry e = route_entry(rd, "straight");
  return ro_ini_error(rd->ini, &e, rd->err, "%g m is shorter than the vehicle's front offset "
                      "%g m (allowed >= %g m: every body starts on the straight)",
                      rd->p->route.Ls, front, front);
}

/* wagon2: its b0 against the rail spacing, its front wheelset (+a) on the straight. */
static ro_status check_wagon2(ro_pb_reader *rd)
{
  ro_problem *p = rd->p;
  ro_wagon2_params w = ro_wagon2_params_default();
  ro_status st = p->vehicle_file[0] ? ro_wagon2_params_load(p->vehicle_file, &w, rd->err) : RO_OK;
  if (st != RO_OK) return st;
  if (!b0_matches(p, w.b0)) {
    const ro_ini_entry *e = ro_ini_find(rd->ini, "route", "rail_spacing");
    if (!e) e = ro_ini_find(rd->ini, "vehicle", "parameters");
    return ro_ini_error(rd->ini, e, rd->err, "rail_spacing = %g m but the wagon2 parameters have "
                        "2 b0 = %g m (allowed: equal, the distance between the contact points)",
                        2.0 * p->route.b0, 2.0 * w.b0);
  }
  return check_front(rd, w.a);
}

/* A vehicle file: every contact law's b0 against the rail spacing, the front body on the
 * straight. */
static ro_status check_elements(ro_pb_reader *rd)
{
  ro_problem *p = rd->p;
  int line = 0;
  double b0 = 0, front = 0;
  char name[64] = "";
  ro_status st = elements_fit(p, p->vehicle_file, &line, &b0, name, sizeof name, &front,
                              rd->err);
  if (st != RO_OK) return st;
  if (line) {
    ro_ini_entry e = route_entry(rd, "rail_spacing");
    return ro_error_set(rd->err, RO_ERR_INPUT, "%s:%d: [contact %s] b0: %g m but %s:%d: "
                        "rail_spacing = %g m has b0 = %g m (allowed: equal, half the distance "
                        "between the contact points)", p->vehicle_file, line, name, b0,
                        rd->ini->path, e.line, 2.0 * p->route.b0, p->route.b0);
  }
  return check_front(rd, front);
}

ro_status ro_pb_check_vehicle(ro_pb_reader *rd)
{
  return strcmp(rd->p->model, "wagon2") == 0 ? check_wagon2(rd) : check_elements(rd);
}

/* --vehicle PATH against the problem's route: b0 and the front offset (as at load). */
static ro_status check_cli_vehicle(const ro_problem *p, const char *path, double b0,
                                   double front, ro_error *err)
{
  if (!b0_matches(p, b0))
    return ro_error_set(err, RO_ERR_INPUT, "--vehicle %s: b0: 2 b0 = %g m but the problem's "
                        "rail_spacing is %g m (allowed: equal)", path, 2.0 * b0,
                        2.0 * p->route.b0);
  if (front > p->route.Ls)
    return ro_error_set(err, RO_ERR_INPUT, "--vehicle %s: the front offset %g m is longer than "
                        "%s's straight %g m (allowed straight >= %g m)", path, front, p->path,
                        p->route.Ls, front);
  return RO_OK;
}

/* Loads a vehicle file or a wagon2 parameter file for --vehicle and checks it. */
static ro_status load_cli_vehicle(const ro_problem *p, const char *path, int kind,
                                  ro_error *err)
{
  if (!kind) {
    ro_wagon2_params w = ro_wagon2_params_default();
    ro_status st = ro_wagon2_params_load(path, &w, err);
    return st != RO_OK ? st : check_cli_vehicle(p, path, w.b0, w.a, err);
  }
  int line = 0;
  double b0 = 0, front = 0;
  char name[64];
  ro_status st = elements_fit(p, path, &line, &b0, name, sizeof name, &front, err);
  return st != RO_OK ? st : check_cli_vehicle(p, path, b0, front, err);
}

ro_status ro_problem_set_vehicle(ro_problem *p, const char *path, ro_error *err)
{
  int kind = ro_vehicle_file_is_elements(path);
  if (kind < 0) return ro_error_set(err, RO_ERR_IO, "--vehicle %s: cannot read the file", path);
  if (strlen(path) >= sizeof p->vehicle_file)
    return ro_error_set(err, RO_ERR_INPUT, "--vehicle %s: path longer than %d characters", path,
                        (int)sizeof p->vehicle_file - 1);
  ro_status st = load_cli_vehicle(p, path, kind, err);
  if (st != RO_OK) return st;
  snprintf(p->model, sizeof p->model, "%s", kind ? "vehicle" : "wagon2");
  snprintf(p->vehicle_file, sizeof p->vehicle_file, "%s", path);
  return RO_OK;
}

/* The wagon2 model with p's parameter override (veh_key). */
static ro_status wagon2_override(const ro_problem *p, ro_model **out, ro_error *err)
{
  ro_wagon2_params w = ro_wagon2_params_default();
  ro_status st = p->vehicle_file[0] ? ro_wagon2_params_load(p->vehicle_file, &w, err) : RO_OK;
  if (st == RO_OK && !ro_wagon2_param_set(&w, p->veh_key, p->veh_value))
    st = ro_error_set(err, RO_ERR_INPUT, "wagon2.%s: unknown parameter", p->veh_key);
  if (st == RO_OK) st = ro_wagon2_params_check(&w, err);
  return st == RO_OK ? ro_wagon2_create(&w, p->v, out, err) : st;
}

ro_status ro_problem_model(const ro_problem *p, ro_model **out, ro_error *err)
{
  *out = NULL;
  if (p->veh_key[0] && strcmp(p->model, "wagon2") == 0) return wagon2_override(p, out, err);
  return ro_model_create(p->model, p->vehicle_file[0] ? p->vehicle_file : NULL, p->v, out, err);
}

ro_status ro_problem_check_objective(const ro_problem *p, const ro_model *m, ro_error *err)
{
  if (ro_model_output_index(m, p->objective.output) >= 0) return RO_OK;
  return ro_error_set(err, RO_ERR_INPUT, "%s:%d: [objective] output: '%s' is not an output of "
                      "%s%s%s (list them: railopt vehicle FILE --outputs)", p->path,
                      p->objective_line, p->objective.output, m->name,
                      p->vehicle_file[0] ? ", " : "", p->vehicle_file);
}
