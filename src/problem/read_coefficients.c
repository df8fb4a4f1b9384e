/* Curves named on the command line and coefficients files (problem.h;
 * docs/cli.md, "railopt simulate"). */
#include "railopt/problem.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

ro_status ro_curve_by_name(const char *name, int n, ro_curve *c, ro_error *err)
{
  if (n < 3) n = 9;
  if (strcmp(name, "standard") == 0) return ro_curve_standard(n, c, err);
  /* the parabola's curvature is linear in l: the clothoid (docs/geometry.md) */
  if (strcmp(name, "parabola") == 0 || strcmp(name, "clothoid") == 0)
    return ro_curve_parabola(n, c, err);
  int f = ro_family_from_name(name);
  if (f < 0 || f == RO_FAM_POLY || f == RO_FAM_STANDARD || f == RO_FAM_SPLINE)
    return ro_error_set(err, RO_ERR_INPUT, "%s: unknown curve (allowed standard, "
                        "parabola or clothoid, bloss, cosine, sine, helmert, viennese)", name);
  memset(c, 0, sizeof *c);
  c->family = (ro_family)f, c->degree = n, c->h_cg = RO_HCG_DEFAULT;
  return RO_OK;
}

/* Coefficient i of `A<i>` (0 when the key is not of that form). */
static long coefficient_index(const ro_ini_entry *e)
{
  char *end;
  long i = e->key[0] == 'A' ? strtol(e->key + 1, &end, 10) : 0;
  return (i > 0 && *end == '\0' && !e->section[0]) ? i : 0;
}

ro_status ro_curve_read_coefficients(const char *path, ro_curve *c, ro_error *err)
{
  ro_ini *ini = NULL;
  ro_status st = ro_ini_load(path, &ini, err);
  if (st != RO_OK) return st;
  ro_curve q = *c;
  q.family = RO_FAM_POLY;
  q.ncoef = q.degree - 2;
  memset(q.A, 0, sizeof q.A);
  for (ro_int k = 0; k < ini->n && st == RO_OK; k++) {
    const ro_ini_entry *e = &ini->e[k];
    long i = coefficient_index(e);
    if (i < 3 || i > q.degree)
      st = ro_ini_error(ini, e, err, "not a coefficient of degree %d (allowed A3 ... A%d, "
                        "no [section])", q.degree, q.degree);
    else if (ro_parse_double(e->value, &q.A[i - 3]) || !isfinite(q.A[i - 3]))
      st = ro_ini_error(ini, e, err, "'%s' is not a number", e->value);
  }
  ro_ini_free(ini);
  if (st == RO_OK) *c = q;
  return st;
}
