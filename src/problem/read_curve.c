/* [curve] of a problem file: family, degree, knots, starting curve (docs/problem-file.md). */
#include "problem_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const initial_names[] = {"standard", "parabola", "coefficients", NULL};

/* A key that only some families accept. */
static ro_status reject_key(ro_pb_reader *rd, const char *key, const char *families)
{
  const ro_ini_entry *e = ro_ini_find(rd->ini, "curve", key);
  if (!e) return RO_OK;
  return ro_ini_error(rd->ini, e, rd->err, "not used by family = %s (allowed only with "
                      "family = %s)", ro_family_name(rd->p->route.curve.family), families);
}

static ro_status read_family(ro_pb_reader *rd)
{
  const char *names[RO_FAM_COUNT + 1];
  for (int i = 0; i < RO_FAM_COUNT; i++) names[i] = ro_family_name((ro_family)i);
  names[RO_FAM_COUNT] = NULL;
  int f = RO_FAM_POLY;
  ro_status st = ro_ini_get_choice(rd->ini, "curve", "family", 0, RO_FAM_POLY, names, &f,
                                   rd->err);
  rd->p->route.curve.family = (ro_family)f;
  return st;
}

static ro_status read_degree(ro_pb_reader *rd)
{
  ro_curve *c = &rd->p->route.curve;
  if (c->family != RO_FAM_POLY && c->family != RO_FAM_STANDARD) {
    c->degree = 0;
    return reject_key(rd, "degree", "polynomial or standard");
  }
  ro_status st = ro_ini_get_int(rd->ini, "curve", "degree", 0, 9, 3, RO_MAX_DEGREE,
                                &c->degree, rd->err);
  const ro_ini_entry *e = ro_ini_find(rd->ini, "curve", "degree");
  if (st == RO_OK && c->family == RO_FAM_STANDARD && c->degree % 2 == 0)
    return ro_ini_error(rd->ini, e, rd->err, "%d: the standard family needs an odd degree "
                        "(allowed 3, 5, ..., %d)", c->degree, RO_MAX_DEGREE);
  return st;
}

/* Coefficients A3..An given with initial = coefficients; absent ones are 0. */
static ro_status read_coefficients(ro_pb_reader *rd)
{
  ro_curve *c = &rd->p->route.curve;
  for (int i = 3; i <= RO_MAX_DEGREE; i++) {
    char key[8];
    snprintf(key, sizeof key, "A%d", i);
    const ro_ini_entry *e = ro_ini_find(rd->ini, "curve", key);
    if (!e) continue;
    if (c->family != RO_FAM_POLY) return reject_key(rd, key, "polynomial");
    if (rd->p->initial != RO_INIT_COEFFICIENTS)
      return ro_ini_error(rd->ini, e, rd->err, "coefficients are read only with initial = "
                          "coefficients (allowed: set [curve] initial = coefficients)");
    if (i > c->degree)
      return ro_ini_error(rd->ini, e, rd->err, "above the degree n = %d (allowed A3 .. A%d)",
                          c->degree, c->degree);
    ro_status st = ro_ini_get_double(rd->ini, "curve", key, 1, 0.0,
                                     ro_range_ge(-HUGE_VAL), &c->A[i - 3], rd->err);
    if (st != RO_OK) return st;
  }
  return RO_OK;
}

/* The starting curve of the polynomial family. */
static ro_status read_initial(ro_pb_reader *rd)
{
  ro_curve *c = &rd->p->route.curve;
  int init = RO_INIT_STANDARD;
  ro_status st = ro_ini_get_choice(rd->ini, "curve", "initial", 0, RO_INIT_STANDARD,
                                   initial_names, &init, rd->err);
  if (st != RO_OK) return st;
  rd->p->initial = (ro_initial_curve)init;
  int n = c->degree;
  ro_error sub;
  if (init == RO_INIT_STANDARD && ro_curve_standard(n, c, &sub) != RO_OK) {
    const ro_ini_entry *e = ro_ini_find(rd->ini, "curve", "initial");
    if (!e) e = ro_ini_find(rd->ini, "curve", "degree");
    return ro_ini_error(rd->ini, e, rd->err, "degree %d has no standard curve (allowed: an "
                        "odd degree, or initial = parabola or coefficients)", n);
  }
  if (init == RO_INIT_PARABOLA) st = ro_curve_parabola(n, c, rd->err);
  if (init == RO_INIT_COEFFICIENTS) {
    memset(c->A, 0, sizeof c->A);
    c->ncoef = n - 2;
  }
  c->family = RO_FAM_POLY;
  c->degree = n;
  return st;
}

/* Default number of uniform knots of the spline family. */
#define KNOTS_DEFAULT 8

/* One comma-separated field of a knot list into *v; 0 on success. */
static int parse_field(const char *a, const char *b, double *v)
{
  char buf[64];
  while (a < b && (*a == ' ' || *a == '\t')) a++;
  while (b > a && (b[-1] == ' ' || b[-1] == '\t')) b--;
  if (b - a <= 0 || b - a >= (long)sizeof buf) return -1;
  memcpy(buf, a, (size_t)(b - a));
  buf[b - a] = '\0';
  return ro_parse_double(buf, v);
}

/* knots = N (uniform) or a list of knots as fractions of l0 (docs/problem-file.md). */
static ro_status read_knots(ro_pb_reader *rd, ro_int *n, double *x, int *given)
{
  const ro_ini_entry *e = ro_ini_find(rd->ini, "curve", "knots");
  *n = KNOTS_DEFAULT, *given = 0;
  if (!e) return RO_OK;
  if (!strchr(e->value, ',')) {
    int count = KNOTS_DEFAULT;
    ro_status st = ro_ini_get_int(rd->ini, "curve", "knots", 0, KNOTS_DEFAULT, 2,
                                  RO_MAX_KNOTS, &count, rd->err);
    *n = count;
    return st;
  }
  const char *a = e->value;
  for (*n = 0;; a++) {
    const char *b = strchr(a, ',');
    if (!b) b = a + strlen(a);
    if (*n == RO_MAX_KNOTS)
      return ro_ini_error(rd->ini, e, rd->err, "more than %d knots (allowed 2..%d)",
                          RO_MAX_KNOTS, RO_MAX_KNOTS);
    if (parse_field(a, b, &x[*n]) != 0)
      return ro_ini_error(rd->ini, e, rd->err, "knot %d is not a number (allowed: a count "
                          "2..%d, or fractions of l0 0, ..., 1 separated by commas)",
                          (int)*n + 1, RO_MAX_KNOTS);
    (*n)++;
    if (!*b) break;
    a = b;
  }
  *given = 1;
  return RO_OK;
}

/* The spline family: knots, the starting ramp f = x (initial = parabola only). */
static ro_status read_spline(ro_pb_reader *rd)
{
  static const char *const spline_initial[] = {"parabola", NULL};
  ro_int n = 0;
  int given = 0, init = 0;
  double x[RO_MAX_KNOTS];
  ro_status st = reject_key(rd, "h_cg", "viennese");
  if (st == RO_OK)
    st = ro_ini_get_choice(rd->ini, "curve", "initial", 0, 0, spline_initial, &init, rd->err);
  if (st == RO_OK) st = read_knots(rd, &n, x, &given);
  if (st != RO_OK) return st;
  rd->p->initial = RO_INIT_PARABOLA;
  ro_error sub;
  if (ro_curve_spline(n, given ? x : NULL, &rd->p->route.curve, &sub) != RO_OK)
    return ro_ini_error(rd->ini, ro_ini_find(rd->ini, "curve", "knots"), rd->err, "%s",
                        sub.msg + strlen("curve.knots: "));
  return RO_OK;
}

/* A family without free coefficients, built by the geometry (ro_curve_init). */
static ro_status init_fixed(ro_pb_reader *rd)
{
  ro_curve *c = &rd->p->route.curve;
  double h_cg = 0.0;
  ro_status st = RO_OK;
  if (c->family == RO_FAM_VIENNESE)
    st = ro_ini_get_double(rd->ini, "curve", "h_cg", 0, RO_HCG_DEFAULT,
                           ro_range_closed(0.0, RO_HCG_MAX), &h_cg, rd->err);
  else st = reject_key(rd, "h_cg", "viennese");
  if (st == RO_OK) st = reject_key(rd, "initial", "polynomial");
  if (st != RO_OK) return st;
  ro_error sub;
  if (ro_curve_init(c, c->family, c->degree, h_cg, &sub) != RO_OK)
    return ro_error_set(rd->err, RO_ERR_INPUT, "%s: [curve]: %s", rd->ini->path, sub.msg);
  return RO_OK;
}

ro_status ro_pb_read_curve(ro_pb_reader *rd)
{
  ro_curve *c = &rd->p->route.curve;
  memset(c, 0, sizeof *c);
  ro_status st = read_family(rd);
  if (st == RO_OK) st = read_degree(rd);
  if (st == RO_OK && c->family != RO_FAM_SPLINE) st = reject_key(rd, "knots", "spline");
  if (st == RO_OK && c->family == RO_FAM_SPLINE) {
    st = read_spline(rd);
  } else if (st == RO_OK && c->family == RO_FAM_POLY) {
    st = read_initial(rd);
    if (st == RO_OK) st = reject_key(rd, "h_cg", "viennese");
  } else if (st == RO_OK) {
    st = init_fixed(rd);
  }
  if (st == RO_OK) st = read_coefficients(rd);
  return st;
}
