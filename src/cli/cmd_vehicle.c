/* railopt vehicle FILE [--speed V] [--vmax V] [--outputs] [--json] (docs/cli.md,
 * docs/vehicle-model.md section 10): what a vehicle file holds, its static wheel loads,
 * its least damped mode at a speed and its linear critical speed on straight track. */
#include "cli.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railopt/model.h"
#include "railopt/sim.h"
#include "railopt/vehicle.h"

static const char usage[] =
    "usage: railopt vehicle FILE [--speed V] [--vmax V] [--outputs] [--json]\n"
    "\n"
    "Describes a vehicle: a vehicle file (docs/vehicle-file.md) or a wagon2 parameter\n"
    "file (docs/model.md).  Prints its bodies and elements, states and outputs, the\n"
    "static wheel loads, the least damped mode at the speed (eigenvalues of v df/dx at\n"
    "rest on straight track) and the linear critical speed (the lowest speed in\n"
    "[1, vmax] at which a mode turns unstable; docs/vehicle-model.md section 10).\n"
    "  --speed V   speed of the modal figures, m/s (default 24.26, the seed's case 2)\n"
    "  --vmax V    top of the critical-speed scan, m/s (default 150; 0: no scan)\n"
    "  --outputs   list every output with its unit\n"
    "  --json      print one JSON object instead of the text\n"
    "Exit status: 0 ok, 1 eigenvalues could not be computed, 2 bad file or usage,\n"
    "3 input/output error.\n";

/* What the command reports. */
typedef struct vehicle_report {
  const char *path, *model;
  int elements;               /* 1: an element-based vehicle file */
  ro_vehicle_info info;       /* elements only */
  char name[64];
  double qmin, qmax;          /* static wheel loads, N (NaN: no wheel-load outputs) */
  ro_stability st;
  double vcrit, vmax;
} vehicle_report;

static void print_text(const vehicle_report *r, const ro_model *m, int outputs)
{
  printf("vehicle     %s (%s, model %s)\n", r->name, r->path, r->model);
  if (r->elements)
    printf("bodies      %d car body, %d bogie frames, %d wheelsets; %d suspension elements, "
           "%d measuring points\nmass        %.1f kg; first to last wheelset %.3f m\n",
           r->info.ncarbody, r->info.nframe, r->info.nwheelset, r->info.nelement, r->info.npoint,
           r->info.mass, r->info.length);
  printf("model       %d states, %d outputs, %d route positions, Hessian %s\n", (int)m->nx,
         (int)m->ny, (int)m->npos, m->hess ? "exact" : "by differences");
  printf("rest        static wheel loads %.1f ... %.1f N\n", r->qmin, r->qmax);
  printf("at %.2f m/s largest real part %.4g 1/s (%s); least damped mode %.3f Hz, "
         "damping ratio %.4f, wavelength %.2f m\n", r->st.v, r->st.max_re,
         r->st.max_re < 0 ? "stable" : "unstable", r->st.freq_hz, r->st.damping, r->st.wavelength);
  if (r->vmax > 0 && isnan(r->vcrit)) printf("critical    above %.1f m/s (stable throughout)\n", r->vmax);
  else if (r->vmax > 0) printf("critical    %.3f m/s (%.1f km/h), linear, straight track\n", r->vcrit, 3.6 * r->vcrit);
  if (!outputs) return;
  printf("outputs\n");
  for (ro_int k = 0; k < m->ny; k++) printf("  %-24s %s\n", m->output_names[k], m->output_units[k]);
}

static void add_num(cJSON *o, const char *key, double v)
{
  if (isfinite(v)) cJSON_AddNumberToObject(o, key, v);
  else cJSON_AddNullToObject(o, key);
}

static int print_json(const vehicle_report *r, const ro_model *m)
{
  cJSON *o = cJSON_CreateObject(), *a = NULL;
  if (!o) return 0;
  cJSON_AddStringToObject(o, "name", r->name);
  cJSON_AddStringToObject(o, "file", r->path);
  cJSON_AddStringToObject(o, "model", r->model);
  if (r->elements) {
    cJSON_AddNumberToObject(o, "car_bodies", r->info.ncarbody);
    cJSON_AddNumberToObject(o, "frames", r->info.nframe);
    cJSON_AddNumberToObject(o, "wheelsets", r->info.nwheelset);
    cJSON_AddNumberToObject(o, "elements", r->info.nelement);
    cJSON_AddNumberToObject(o, "points", r->info.npoint);
    add_num(o, "mass", r->info.mass);
  }
  cJSON_AddNumberToObject(o, "states", (double)m->nx);
  cJSON_AddNumberToObject(o, "positions", (double)m->npos);
  cJSON_AddBoolToObject(o, "exact_hessian", m->hess != NULL);
  add_num(o, "static_wheel_load_min", r->qmin);
  add_num(o, "static_wheel_load_max", r->qmax);
  add_num(o, "speed", r->st.v);
  add_num(o, "max_real_part", r->st.max_re);
  add_num(o, "least_damped_hz", r->st.freq_hz);
  add_num(o, "least_damped_ratio", r->st.damping);
  add_num(o, "least_damped_wavelength", r->st.wavelength);
  add_num(o, "critical_speed", r->vcrit);
  add_num(o, "critical_scan_max", r->vmax);
  if ((a = cJSON_AddArrayToObject(o, "outputs")) != NULL)
    for (ro_int k = 0; k < m->ny; k++) {
      cJSON *e = cJSON_CreateObject();
      if (!e) break;
      cJSON_AddStringToObject(e, "name", m->output_names[k]);
      cJSON_AddStringToObject(e, "unit", m->output_units[k]);
      cJSON_AddItemToArray(a, e);
    }
  char *s = cJSON_Print(o);
  if (s) printf("%s\n", s);
  free(s);
  cJSON_Delete(o);
  return s != NULL;
}

/* Load the file as either kind of vehicle and fill the report's figures. */
static ro_status describe(vehicle_report *r, double v, ro_model **m, ro_error *err)
{
  int kind = ro_vehicle_file_is_elements(r->path);
  if (kind < 0) return ro_error_set(err, RO_ERR_IO, "%s: cannot read the file", r->path);
  r->elements = kind;
  r->model = kind ? "vehicle" : "wagon2";
  ro_status st = RO_OK;
  if (kind) {
    ro_vehicle_spec *s = NULL;
    st = ro_vehicle_spec_load(r->path, &s, err);
    if (st == RO_OK) {
      ro_vehicle_spec_info(s, &r->info);
      snprintf(r->name, sizeof r->name, "%s", ro_vehicle_spec_name(s));
      st = ro_vehicle_create(s, v, m, err);
    }
    ro_vehicle_spec_free(s);
  } else {
    st = ro_model_create("wagon2", r->path, v, m, err);
    if (st == RO_OK) snprintf(r->name, sizeof r->name, "%s", (*m)->name);
  }
  if (st == RO_OK) st = ro_sim_rest_loads(*m, &r->qmin, &r->qmax, err);
  if (st == RO_OK) st = ro_model_stability(*m, &r->st, err);
  if (st == RO_OK && r->vmax > 0)
    st = ro_model_critical_speed(r->model, r->path, 1.0, r->vmax, 150, &r->vcrit, err);
  return st;
}

int cli_cmd_vehicle(int argc, char **argv)
{
  const char *speed = NULL, *vmax = NULL, *pos[1];
  int json = 0, outputs = 0, npos;
  const cli_opt opts[] = {{"speed", 0, &speed, NULL}, {"vmax", 0, &vmax, NULL},
                          {"outputs", 0, NULL, &outputs}, {"json", 0, NULL, &json}};
  const cli_spec spec = {"vehicle", usage, opts, 4, 1, 1};
  int rc = cli_parse(&spec, argc, argv, pos, &npos);
  if (rc != CLI_GO) return rc;
  double v = 24.26, vm = 150.0;
  if (speed && (rc = cli_number("vehicle", "--speed", speed, ro_range_left_open(0.0, 150.0), &v)) != CLI_GO)
    return rc;
  if (vmax && (rc = cli_number("vehicle", "--vmax", vmax, ro_range_closed(0.0, 500.0), &vm)) != CLI_GO)
    return rc;
  if (vm > 0 && vm <= 1.0) return cli_usage_error("vehicle", "--vmax %g: allowed 0 or above 1 m/s", vm);
  vehicle_report r = {.path = pos[0], .vcrit = NAN, .vmax = vm};
  ro_model *m = NULL;
  ro_error err;
  ro_status st = describe(&r, v, &m, &err);
  if (st != RO_OK) rc = cli_fail(&err);
  else if (json) rc = print_json(&r, m) ? CLI_EXIT_OK : CLI_EXIT_ERROR;
  else print_text(&r, m, outputs), rc = CLI_EXIT_OK;
  ro_model_free(m);
  return rc;
}
