/* Reading a vehicle file without building its profile contact tables (veh_file.c). */
#ifndef RAILOPT_VEH_LOAD_H
#define RAILOPT_VEH_LOAD_H

#include "railopt/vehicle.h"

/* ro_vehicle_spec_load with tables = 1; with tables = 0 every key is validated but the
 * contact tables of model = profile are not built (about 1 s each, docs/contact.md 8.2):
 * for the problem reader's checks (b0, front offset), never for a model. */
ro_status veh_spec_load_opts(const char *path, int tables, ro_vehicle_spec **out,
                             ro_error *err);

#endif
