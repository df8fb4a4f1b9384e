/* [boundary] of a problem file: conditions k^(j)(0), k^(j)(l0) on the polynomial
 * family, collected as ro_bc_cond entries (checked later by ro_bc_setup; bc.h). */
#include "problem_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FORMS "k_end, dk_start, dk_end, ddk_start, ddk_end, d<j>k_start, d<j>k_end (j >= 3)"

/* Parse "k", "dk", "ddk", "d<j>k" followed by "_start" or "_end": order and end, or -1. */
static int parse_key(const char *key, int *at_end)
{
  const char *u = strrchr(key, '_');
  if (!u) return -1;
  if (strcmp(u, "_start") == 0) *at_end = 0;
  else if (strcmp(u, "_end") == 0) *at_end = 1;
  else return -1;
  size_t n = (size_t)(u - key);
  if (n == 1 && key[0] == 'k') return 0;
  if (n == 2 && strncmp(key, "dk", 2) == 0) return 1;
  if (n == 3 && strncmp(key, "ddk", 3) == 0) return 2;
  if (n < 3 || key[0] != 'd' || key[n - 1] != 'k') return -1;
  char *end;
  long j = strtol(key + 1, &end, 10);
  if (end != key + n - 1 || j < 3 || key[1] == '0' || key[1] == '+') return -1;
  return (int)j;
}

/* Value of one condition: a number, "free", or (k_end) "1/R".  *has = 0 for free. */
static ro_status cond_value(ro_pb_reader *rd, const ro_ini_entry *e, int order, int at_end,
                            double *val, int *has)
{
  *has = 1;
  if (strcmp(e->value, "free") == 0) {
    *has = 0;
    return RO_OK;
  }
  if (order == 0 && at_end && strcmp(e->value, "1/R") == 0) {
    *val = 1.0 / rd->p->route.R;
    return RO_OK;
  }
  if (ro_parse_double(e->value, val) == 0) return RO_OK;
  return ro_ini_error(rd->ini, e, rd->err, "'%s' is not a number (allowed: a number in "
                      "1/m^%d, free%s)", e->value, order + 1, order == 0 ? ", 1/R" : "");
}

/* Highest derivative order and number of conditions the curve allows: the polynomial's
 * n - 2 and n - 2, the spline's 3 and N + 1. */
static int max_order(const ro_curve *c) { return c->family == RO_FAM_SPLINE ? 3 : c->degree - 2; }
static int max_conds(const ro_curve *c)
{
  return c->family == RO_FAM_SPLINE ? (int)c->ncoef : c->degree - 2;
}

static ro_status add_cond(ro_pb_reader *rd, const ro_ini_entry *e, int order, int at_end,
                          double val)
{
  ro_problem *p = rd->p;
  const ro_curve *c = &p->route.curve;
  if (p->nbc >= RO_MAX_BC || p->nbc >= max_conds(c)) {
    if (c->family == RO_FAM_SPLINE)
      return ro_ini_error(rd->ini, e, rd->err, "too many conditions (allowed at most knots + 1 "
                          "= %d for %d knots)", max_conds(c), (int)c->nknot);
    return ro_ini_error(rd->ini, e, rd->err, "too many conditions (allowed at most n - 2 = %d "
                        "for degree %d)", c->degree - 2, c->degree);
  }
  p->bc[p->nbc] = (ro_bc_cond){order, at_end, val};
  p->bc_line[p->nbc++] = e ? e->line : 0;
  return RO_OK;
}

/* One key of [boundary]. */
static ro_status read_entry(ro_pb_reader *rd, const ro_ini_entry *e)
{
  const ro_curve *c = &rd->p->route.curve;
  int at_end = 0, n = c->degree, top = max_order(c);
  int order = parse_key(e->key, &at_end);
  if (order < 0)
    return ro_ini_error(rd->ini, e, rd->err, "unknown key in [boundary] (allowed: " FORMS ")");
  if (order == 0 && !at_end) {
    double v;
    if (ro_parse_double(e->value, &v) == 0 && v == 0.0) return RO_OK;
    return ro_ini_error(rd->ini, e, rd->err, "k(0) = 0 holds by construction of the "
                        "polynomial family (its curvature has no constant term; allowed: 0)");
  }
  if (order > top && c->family == RO_FAM_SPLINE)
    return ro_ini_error(rd->ini, e, rd->err, "derivative order %d exceeds 3 for the spline "
                        "(its curvature is cubic between knots; allowed orders 0 .. 3)", order);
  if (order > top)
    return ro_ini_error(rd->ini, e, rd->err, "derivative order %d exceeds n - 2 = %d for "
                        "degree %d (allowed orders 0 .. %d)", order, n - 2, n, n - 2);
  double val = 0.0;
  int has = 0;
  ro_status st = cond_value(rd, e, order, at_end, &val, &has);
  if (st == RO_OK && has) st = add_cond(rd, e, order, at_end, val);
  return st;
}

ro_status ro_pb_read_boundary(ro_pb_reader *rd)
{
  ro_problem *p = rd->p;
  p->nbc = 0;
  if (!ro_curve_has_coeffs(&p->route.curve)) {
    if (!ro_ini_has_section(rd->ini, "boundary")) return RO_OK;
    return ro_error_set(rd->err, RO_ERR_INPUT, "%s:%d: [boundary]: not used by family = %s "
                        "(allowed only with family = polynomial or spline; the other families meet "
                        "their end conditions by construction)", rd->ini->path,
                        ro_ini_section_line(rd->ini, "boundary"),
                        ro_family_name(p->route.curve.family));
  }
  if (!ro_ini_find(rd->ini, "boundary", "k_end")) /* the default k(l0) = 1/R */
    add_cond(rd, NULL, 0, 1, 1.0 / p->route.R);
  for (ro_int i = 0; i < rd->ini->n; i++) {
    const ro_ini_entry *e = &rd->ini->e[i];
    if (strcmp(e->section, "boundary") != 0) continue;
    ro_status st = read_entry(rd, e);
    if (st != RO_OK) return st;
  }
  return RO_OK;
}
