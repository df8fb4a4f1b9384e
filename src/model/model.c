/* Generic functions of the model interface (model.h). */
#include "railopt/model.h"
#include "railopt/alloc.h"
#include "railopt/vehicle.h"
#include "railopt/wagon2.h"

#include <string.h>

void ro_model_free(ro_model *m)
{
  if (!m) return;
  if (m->destroy) m->destroy(m->data);
  ro_free(m);
}

ro_int ro_model_state_index(const ro_model *m, const char *name)
{
  if (!m || !name) return -1;
  for (ro_int i = 0; i < m->nx; i++)
    if (strcmp(m->state_names[i], name) == 0) return i;
  return -1;
}

ro_int ro_model_output_index(const ro_model *m, const char *name)
{
  if (!m || !name) return -1;
  for (ro_int i = 0; i < m->ny; i++)
    if (strcmp(m->output_names[i], name) == 0) return i;
  return -1;
}

ro_status ro_model_create(const char *name, const char *param_file, double v,
                          ro_model **out, ro_error *err)
{
  *out = NULL;
  if (name && strcmp(name, "vehicle") == 0) {
    if (!param_file) return ro_error_set(err, RO_ERR_INPUT, "model: 'vehicle' needs a vehicle file");
    return ro_vehicle_load(param_file, v, out, err);
  }
  if (!name || strcmp(name, "wagon2") != 0)
    return ro_error_set(err, RO_ERR_INPUT, "model: unknown model '%s' (allowed: wagon2, vehicle)",
                        name ? name : "(null)");
  ro_wagon2_params p = ro_wagon2_params_default();
  if (param_file) {
    ro_status st = ro_wagon2_params_load(param_file, &p, err);
    if (st != RO_OK) return st;
  }
  return ro_wagon2_create(&p, v, out, err);
}
