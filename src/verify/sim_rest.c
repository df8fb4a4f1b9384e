/* A model at its rest state (sim.h, ro_sim_rest_loads; model.h: x = 0 with zero
 * geometry samples): its static wheel loads. */
#include "railopt/sim.h"
#include "railopt/alloc.h"

#include <math.h>

ro_status ro_sim_rest_loads(const ro_model *m, double *qmin, double *qmax, ro_error *err)
{
  *qmin = *qmax = NAN;
  double *buf = ro_calloc((size_t)(2 * m->nx + m->ng + m->ny + 1), sizeof(double));
  if (!buf) return ro_error_set(err, RO_ERR_NOMEM, "%s: out of memory", m->name);
  double *x = buf, *f = x + m->nx, *g = f + m->nx, *y = g + m->ng;  /* x = 0, g = 0 */
  int rc = m->eval(m->data, 0.0, x, g, f, y, NULL, NULL, NULL, NULL);
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (ro_int k = 0; !rc && m->output_kind && k < m->ny; k++)
    if (m->output_kind[k] == RO_OUT_WHEEL_LOAD) lo = fmin(lo, y[k]), hi = fmax(hi, y[k]);
  ro_free(buf);
  if (rc) return ro_error_set(err, RO_ERR_NUMERIC, "%s: the model could not be evaluated at "
                              "rest", m->name);
  if (lo <= hi) *qmin = lo, *qmax = hi;
  return RO_OK;
}
