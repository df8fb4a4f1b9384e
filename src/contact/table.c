/* Contact tables over a grid of lateral shifts, and delta r between the rows
 * (docs/contact.md section 2). */
#include "contact/contact_impl.h"

#include <math.h>

#include "railopt/alloc.h"

ro_status ro_contact_table_build(const ro_contact_setup *s, double step,
                                 ro_contact_table *t, ro_error *err)
{
  t->n = 0, t->row = NULL;
  if (!(step > 0 && step <= s->umax))
    return ro_error_set(err, RO_ERR_INPUT, "contact: step %g mm is out of range "
                        "(allowed (0, %g])", step, s->umax);
  ro_int half = (ro_int)floor(s->umax / step + 1e-9), n = 2 * half + 1;
  if (!(t->row = ro_calloc((size_t)n, sizeof(ro_contact_row))))
    return ro_error_set(err, RO_ERR_NOMEM, "out of memory");
  ro_contact_hint h = {0};
  for (ro_int i = 0; i < n; i++) {
    ro_status st = ro_contact_at_hint(s, (i - half) * step, &h, &t->row[i], err);
    if (st != RO_OK) {
      ro_contact_table_clear(t);
      return st;
    }
  }
  t->n = n;
  return RO_OK;
}

void ro_contact_table_clear(ro_contact_table *t)
{
  if (!t) return;
  ro_free(t->row);
  t->row = NULL;
  t->n = 0;
}

double ro_contact_dr(const ro_contact_table *t, double u)
{
  const ro_contact_row *r = t->row;
  ro_int n = t->n;
  if (n == 1 || u <= r[0].u) return r[0].dr;
  if (u >= r[n - 1].u) return r[n - 1].dr;
  double h = (r[n - 1].u - r[0].u) / (n - 1);
  ro_int i = (ro_int)floor((u - r[0].u) / h);
  if (i > n - 2) i = n - 2;
  double w = (u - r[i].u) / h;
  return (1 - w) * r[i].dr + w * r[i + 1].dr;
}
