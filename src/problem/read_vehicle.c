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

/* Where one vehicle's keys go: [vehicle] or a [scenario NAME] section. */
typedef struct veh_target {
  const char *section;  /* "vehicle" or "scenario NAME" */
  char *model;          /* [32] */
  char *file;           /* [RO_PATH_LEN] */
  double *v;
} veh_target;

/* `file = ...`: an element-based vehicle file (docs/vehicle-file.md); excludes
 * `parameters`, implies model = vehicle. */
static ro_status read_file(ro_pb_reader *rd, const veh_target *t, const ro_ini_entry *f,
                           int model_given)
{
  const ro_ini_entry *e = ro_ini_find(rd->ini, t->section, "parameters");
  if (e) return ro_ini_error(rd->ini, e, rd->err, "not used with file = (a vehicle file holds its parameters)");
  if (model_given && strcmp(t->model, "vehicle") != 0)
    return ro_ini_error(rd->ini, f, rd->err, "a vehicle file needs model = vehicle (or no model key)");
  ro_status st = ro_pb_path(rd, f, t->file, RO_PATH_LEN);
  if (st == RO_OK && ro_vehicle_file_is_elements(t->file) != 1)
    st = ro_ini_error(rd->ini, f, rd->err, "'%s' is not a vehicle file (allowed: a file with a "
                      "[vehicle] section, docs/vehicle-file.md)", t->file);
  snprintf(t->model, 32, "vehicle");
  return st;
}

/* model, file or parameters, speed of one section. */
static ro_status read_section(ro_pb_reader *rd, const veh_target *t)
{
  int m = 0;
  ro_status st = ro_ini_get_choice(rd->ini, t->section, "model", 0, 0, model_names, &m, rd->err);
  if (st != RO_OK) return st;
  snprintf(t->model, 32, "%s", model_names[m]);
  const ro_ini_entry *f = ro_ini_find(rd->ini, t->section, "file");
  if (f) st = read_file(rd, t, f, ro_ini_find(rd->ini, t->section, "model") != NULL);
  else if (m == 1)
    st = ro_error_set(rd->err, RO_ERR_INPUT, "%s:%d: file: missing in [%s] (required with model = vehicle)",
                      rd->ini->path, ro_ini_section_line(rd->ini, t->section), t->section);
  if (st != RO_OK) return st;
  const ro_ini_entry *e = ro_ini_find(rd->ini, t->section, "parameters");
  if (e && !f) st = ro_pb_path(rd, e, t->file, RO_PATH_LEN);
  if (st != RO_OK) return st;
  /* speed: (0, 150] m/s, far above any railway speed yet finite */
  return ro_ini_get_double(rd->ini, t->section, "speed", 1, 0.0, ro_range_left_open(0.0, 150.0),
                           t->v, rd->err);
}

static const char *const role_names[] = {"objective", "constraint", NULL};

/* A [scenario NAME] section: the [vehicle] keys, weight and role. */
static ro_status read_scenario(ro_pb_reader *rd, const char *section, int line)
{
  ro_problem *p = rd->p;
  const char *name = section + strlen("scenario ");
  if (p->nscen >= RO_MAX_SCENARIOS)
    return ro_error_set(rd->err, RO_ERR_INPUT, "%s:%d: [%s]: too many scenarios (allowed at "
                        "most %d)", rd->ini->path, line, section, RO_MAX_SCENARIOS);
  if (!ro_pb_is_name(name) || strlen(name) >= RO_SCENARIO_NAME_LEN)
    return ro_error_set(rd->err, RO_ERR_INPUT, "%s:%d: [%s]: '%s' is not a scenario name "
                        "(allowed: letters, digits and _, fewer than %d characters)",
                        rd->ini->path, line, section, name, RO_SCENARIO_NAME_LEN);
  ro_scenario *c = &p->scen[p->nscen++];
  snprintf(c->name, sizeof c->name, "%s", name);
  c->line = line;
  veh_target t = {section, c->model, c->vehicle_file, &c->v};
  ro_status st = read_section(rd, &t);
  int role = 0;
  /* weight: (0, 1e6], a relative weight */
  if (st == RO_OK)
    st = ro_ini_get_double(rd->ini, section, "weight", 0, 1.0, ro_range_left_open(0.0, 1e6),
                           &c->weight, rd->err);
  if (st == RO_OK)
    st = ro_ini_get_choice(rd->ini, section, "role", 0, 0, role_names, &role, rd->err);
  c->role = (ro_scenario_role)role;
  return st;
}

/* Every [scenario NAME] section; with some, at least one objective scenario (the first
 * is scen_obj) and no [vehicle]; p's model and file are then the first scenario's, its
 * speed the highest of theirs, the design speed of the length rule, cant_rate and a_unb
 * (docs/problem-file.md, "[scenario NAME]"). */
static ro_status read_scenarios(ro_pb_reader *rd)
{
  ro_problem *p = rd->p;
  ro_status st = RO_OK;
  for (ro_int s = 0; st == RO_OK && s < rd->ini->nsec; s++)
    if (strncmp(rd->ini->sec_name[s], "scenario ", 9) == 0)
      st = read_scenario(rd, rd->ini->sec_name[s], rd->ini->sec_line[s]);
  if (st != RO_OK || p->nscen == 0) return st;
  if (ro_ini_has_section(rd->ini, "vehicle"))
    return ro_error_set(rd->err, RO_ERR_INPUT, "%s:%d: [vehicle]: not used with [scenario NAME] "
                        "sections (allowed: one or the other)", rd->ini->path,
                        ro_ini_section_line(rd->ini, "vehicle"));
  p->scen_obj = -1;
  for (ro_int i = 0; i < p->nscen; i++) {
    if (p->scen[i].role == RO_ROLE_OBJECTIVE && p->scen_obj < 0) p->scen_obj = i;
  }
  if (p->scen_obj < 0)
    return ro_error_set(rd->err, RO_ERR_INPUT, "%s:%d: role: no scenario has role = "
                        "objective, [scenario %s] the first (allowed: at least one)",
                        rd->ini->path, p->scen[0].line, p->scen[0].name);
  snprintf(p->model, sizeof p->model, "%s", p->scen[0].model);
  snprintf(p->vehicle_file, sizeof p->vehicle_file, "%s", p->scen[0].vehicle_file);
  p->v = 0.0;
  for (ro_int i = 0; i < p->nscen; i++) p->v = fmax(p->v, p->scen[i].v);
  return RO_OK;
}

ro_status ro_pb_read_vehicle(ro_pb_reader *rd)
{
  ro_problem *p = rd->p;
  ro_status st = read_scenarios(rd);
  if (st != RO_OK || p->nscen > 0) return st;
  veh_target t = {"vehicle", p->model, p->vehicle_file, &p->v};
  return read_section(rd, &t);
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

/* wagon2 (parameter file `file`, "" for the defaults, of section `section`): its b0
 * against the rail spacing, its front wheelset (+a) on the straight. */
static ro_status check_wagon2(ro_pb_reader *rd, const char *section, const char *file)
{
  ro_problem *p = rd->p;
  ro_wagon2_params w = ro_wagon2_params_default();
  ro_status st = file[0] ? ro_wagon2_params_load(file, &w, rd->err) : RO_OK;
  if (st != RO_OK) return st;
  if (!b0_matches(p, w.b0)) {
    const ro_ini_entry *e = ro_ini_find(rd->ini, "route", "rail_spacing");
    if (!e) e = ro_ini_find(rd->ini, section, "parameters");
    ro_ini_entry d = route_entry(rd, "rail_spacing");
    return ro_ini_error(rd->ini, e ? e : &d, rd->err, "rail_spacing = %g m but the wagon2 "
                        "parameters have 2 b0 = %g m (allowed: equal, the distance between the "
                        "contact points)", 2.0 * p->route.b0, 2.0 * w.b0);
  }
  return check_front(rd, w.a);
}

/* A vehicle file: every contact law's b0 against the rail spacing, the front body on the
 * straight. */
static ro_status check_elements(ro_pb_reader *rd, const char *file)
{
  ro_problem *p = rd->p;
  int line = 0;
  double b0 = 0, front = 0;
  char name[64] = "";
  ro_status st = elements_fit(p, file, &line, &b0, name, sizeof name, &front, rd->err);
  if (st != RO_OK) return st;
  if (line) {
    ro_ini_entry e = route_entry(rd, "rail_spacing");
    return ro_error_set(rd->err, RO_ERR_INPUT, "%s:%d: [contact %s] b0: %g m but %s:%d: "
                        "rail_spacing = %g m has b0 = %g m (allowed: equal, half the distance "
                        "between the contact points)", file, line, name, b0,
                        rd->ini->path, e.line, 2.0 * p->route.b0, p->route.b0);
  }
  return check_front(rd, front);
}

static ro_status check_one(ro_pb_reader *rd, const char *section, const char *model,
                           const char *file)
{
  return strcmp(model, "wagon2") == 0 ? check_wagon2(rd, section, file)
                                      : check_elements(rd, file);
}

ro_status ro_pb_check_vehicle(ro_pb_reader *rd)
{
  ro_problem *p = rd->p;
  if (p->nscen == 0) return check_one(rd, "vehicle", p->model, p->vehicle_file);
  ro_status st = RO_OK;
  for (ro_int i = 0; st == RO_OK && i < p->nscen; i++) {
    char section[64];
    snprintf(section, sizeof section, "scenario %s", p->scen[i].name);
    st = check_one(rd, section, p->scen[i].model, p->scen[i].vehicle_file);
  }
  return st;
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
  if (p->nscen > 0)
    return ro_error_set(err, RO_ERR_INPUT, "--vehicle %s: not available with %s's [scenario "
                        "NAME] sections (allowed: a problem with one [vehicle])", path, p->path);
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

static ro_status comfort_model(const ro_problem *p, ro_model *m, ro_model **out, ro_error *err);

ro_status ro_problem_scenario_model(const ro_problem *p, ro_int i, ro_model **out,
                                    ro_error *err)
{
  const ro_scenario *c = &p->scen[i];
  ro_model *m = NULL;
  *out = NULL;
  ro_status st = ro_model_create(c->model, c->vehicle_file[0] ? c->vehicle_file : NULL, c->v,
                                 &m, err);
  return st == RO_OK ? comfort_model(p, m, out, err) : st;
}

/* The stacked model of p's scenarios (docs/problem-file.md, "[scenario NAME]"). */
static ro_status stacked_model(const ro_problem *p, ro_model **out, ro_error *err)
{
  ro_model *m[RO_MAX_SCENARIOS] = {NULL};
  const char *names[RO_MAX_SCENARIOS];
  ro_status st = p->veh_key[0] ? ro_error_set(err, RO_ERR_INPUT, "%s: a model parameter "
                                              "change is not available with scenarios", p->path)
                               : RO_OK;
  for (ro_int i = 0; st == RO_OK && i < p->nscen; i++) {
    names[i] = p->scen[i].name;
    st = ro_problem_scenario_model(p, i, &m[i], err);
  }
  if (st == RO_OK) return ro_model_stack(m, p->nscen, names, out, err);
  for (ro_int i = 0; i < p->nscen; i++) ro_model_free(m[i]);
  return st;
}

/* 1 if name ("output" or "NAME.output") is an output of the comfort wrapper. */
static int comfort_name(const char *name)
{
  static const char *const w[] = {"a_pf", "jerk_pf", "roll_f", "jerk_b"};
  const char *dot = strrchr(name, '.');
  const char *o = dot ? dot + 1 : name;
  for (size_t k = 0; k < sizeof w / sizeof w[0]; k++)
    if (strcmp(o, w[k]) == 0) return 1;
  return 0;
}

/* The first key that names an output of the comfort wrapper (docs/comfort.md section
 * 9): its line into *line, the key into *key ("[objective] output", "[objective] terms"
 * or the bound's), the output into *name; 0 if none: the model stays unwrapped. */
static int comfort_key(const ro_problem *p, int *line, const char **key, const char **name)
{
  const ro_objective_spec *o = &p->objective;
  for (int t = -1; t < o->nterm; t++) {
    *name = t < 0 ? o->output : o->term[t].output;
    *line = p->objective_line;
    *key = o->nterm && !p->nscen ? "[objective] terms" : "[objective] output";
    if (comfort_name(*name)) return 1;
  }
  for (ro_int b = 0; b < p->nbounds; b++) {
    *name = *key = p->bounds[b].name, *line = p->bounds[b].line;
    if (comfort_name(*name)) return 1;
  }
  return 0;
}

/* The model of one vehicle, wrapped when the problem needs the comfort outputs; an
 * input error names the key that asked for them. */
static ro_status comfort_model(const ro_problem *p, ro_model *m, ro_model **out, ro_error *err)
{
  int line;
  const char *key, *name;
  if (!comfort_key(p, &line, &key, &name)) return *out = m, RO_OK;
  ro_status st = ro_model_comfort(m, NULL, out, err);
  if (st == RO_ERR_INPUT && err) {
    char msg[RO_ERROR_LEN];
    snprintf(msg, sizeof msg, "%s", err->msg);
    ro_error_set(err, st, "%s:%d: %s: '%s' is an output of the comfort wrapper: %s (allowed: "
                 "a_pf, jerk_pf, roll_f, jerk_b only on a model with outputs a_p, "
                 "roll_rate_b and a_b, such as wagon2; not the element vehicles of vehicle "
                 "files; docs/comfort.md section 9)", p->path, line, key, name, msg);
  }
  return st;
}

static ro_status plain_model(const ro_problem *p, ro_model **out, ro_error *err)
{
  if (p->nscen > 0) return stacked_model(p, out, err);
  if (p->veh_key[0] && strcmp(p->model, "wagon2") == 0) return wagon2_override(p, out, err);
  return ro_model_create(p->model, p->vehicle_file[0] ? p->vehicle_file : NULL, p->v, out, err);
}

ro_status ro_problem_model(const ro_problem *p, ro_model **out, ro_error *err)
{
  *out = NULL;
  ro_model *m = NULL;
  ro_status st = plain_model(p, &m, err);
  return st == RO_OK && p->nscen == 0 ? comfort_model(p, m, out, err) : (*out = m, st);
}

ro_status ro_problem_check_objective(const ro_problem *p, const ro_model *m, ro_error *err)
{
  const ro_objective_spec *o = &p->objective;
  for (int t = 0; t <= o->nterm; t++) { /* the output, then every term's */
    const char *name = t == 0 ? o->output : o->term[t - 1].output;
    if (ro_model_output_index(m, name) < 0)
      return ro_error_set(err, RO_ERR_INPUT, "%s:%d: [objective] %s: '%s' is not an output "
                          "of %s%s%s (list them: railopt vehicle FILE --outputs)", p->path,
                          p->objective_line, o->nterm && !p->nscen ? "terms" : "output", name,
                          m->name, p->vehicle_file[0] ? ", " : "", p->vehicle_file);
  }
  return RO_OK;
}
