/* [objective] and [constraints] of a problem file (docs/problem-file.md).  Names are
 * checked later against the model's outputs and the geometry fields; lines are kept. */
#include "problem_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>


/* Scenario i's output NAME.output into q. */
static ro_status scenario_name(ro_pb_reader *rd, ro_int i, const char *output, char *q)
{
  ro_problem *p = rd->p;
  int n = snprintf(q, RO_NAME_LEN, "%s.%s", p->scen[i].name, output);
  if (n < 0 || n >= RO_NAME_LEN)
    return ro_error_set(rd->err, RO_ERR_INPUT, "%s:%d: [objective] output: '%s.%s' is too long "
                        "(allowed fewer than %d characters)", rd->ini->path, p->objective_line,
                        p->scen[i].name, output, RO_NAME_LEN);
  return RO_OK;
}

/* Several objective scenarios, or one of weight other than 1: the weighted sum of their
 * objectives, one term NAME.output per scenario (docs/problem-file.md "[scenario NAME]"). */
static ro_status scenario_terms(ro_pb_reader *rd, const char *output)
{
  ro_problem *p = rd->p;
  ro_objective_spec *o = &p->objective;
  int n = 0, plain = 1;
  for (ro_int i = 0; i < p->nscen; i++)
    if (p->scen[i].role == RO_ROLE_OBJECTIVE) n++, plain &= p->scen[i].weight == 1.0;
  if (n == 1 && plain) return RO_OK;
  for (ro_int i = 0; i < p->nscen; i++) {
    if (p->scen[i].role != RO_ROLE_OBJECTIVE) continue;
    ro_objective_term *t = &o->term[o->nterm++];
    t->weight = p->scen[i].weight, t->kind = o->kind;
    ro_status st = scenario_name(rd, i, output, t->output);
    if (st != RO_OK) return st;
  }
  return RO_OK;
}

/* With scenarios the objective's output is the objective scenarios': "NAME.output". */
static ro_status scenario_output(ro_pb_reader *rd)
{
  ro_problem *p = rd->p;
  if (p->nscen == 0) return RO_OK;
  char out[RO_NAME_LEN], q[RO_NAME_LEN]; /* output is a plain name (read_objective) */
  memcpy(out, p->objective.output, sizeof out);
  ro_status st = scenario_name(rd, p->scen_obj, out, q);
  if (st == RO_OK) memcpy(p->objective.output, q, sizeof q), st = scenario_terms(rd, out);
  return st;
}

/* KIND(NAME) in b: the kind into *k and NAME's start returned (b cut at ')'); NULL if b
 * has no parentheses (a plain NAME), an unknown kind or text after ')'. */
static const char *kind_call(char *b, int *k, int *bad)
{
  char *open = strchr(b, '('), *close = strrchr(b, ')');
  *bad = 0;
  if (!open && !close) return b;
  char *e = open;
  while (e > b && (e[-1] == ' ' || e[-1] == '\t')) e--;
  *bad = !open || !close || close < open || close[1] != '\0';
  if (*bad) return NULL;
  *e = '\0', *close = '\0';
  *k = ro_objective_from_name(b);
  *bad = *k < 0;
  char *name = open + 1;
  while (*name == ' ' || *name == '\t') name++;
  for (e = close; e > name && (e[-1] == ' ' || e[-1] == '\t');) *--e = '\0';
  return name;
}

/* One term "W*KIND(NAME)", "KIND(NAME)", "W*NAME" or "NAME" (weight 1, the section's
 * kind) of [objective] terms, text[0, n). */
static int parse_term(const char *text, size_t n, ro_objective_kind kind, ro_objective_term *t)
{
  char b[96], *star;
  while (n && (*text == ' ' || *text == '\t')) text++, n--;
  while (n && (text[n - 1] == ' ' || text[n - 1] == '\t')) n--;
  if (n == 0 || n >= sizeof b) return -1;
  memcpy(b, text, n), b[n] = '\0';
  char *name = b;
  t->weight = 1.0;
  if ((star = strchr(b, '*'))) {
    char *w = b, *e = star;
    *star = '\0', name = star + 1;
    while (e > w && (e[-1] == ' ' || e[-1] == '\t')) *--e = '\0';
    while (*name == ' ' || *name == '\t') name++;
    if (ro_parse_double(w, &t->weight) || !(t->weight > 0 && t->weight <= 1e6)) return -1;
  }
  int k = (int)kind, bad;
  const char *out = kind_call(name, &k, &bad);
  if (bad || !ro_pb_is_name(out) || strlen(out) >= RO_NAME_LEN) return -1;
  t->kind = (ro_objective_kind)k;
  snprintf(t->output, sizeof t->output, "%s", out);
  return 0;
}

/* [objective] terms = W*KIND(NAME) + W*NAME ...: a weighted sum over outputs of the one
 * vehicle, each term of its own kind or of the section's (docs/problem-file.md,
 * "[objective]"). */
static ro_status read_terms(ro_pb_reader *rd, const ro_ini_entry *e)
{
  ro_objective_spec *o = &rd->p->objective;
  if (ro_ini_find(rd->ini, "objective", "output") || rd->p->nscen > 0)
    return ro_ini_error(rd->ini, e, rd->err, "not with %s (allowed: terms or output; with "
                        "scenarios their weight)", rd->p->nscen ? "[scenario NAME] sections"
                                                                 : "output");
  for (const char *s = e->value; ; ) {
    while (*s == ' ' || *s == '\t') s++;
    const char *plus = strchr(s, '+');
    size_t n = plus ? (size_t)(plus - s) : strlen(s);
    if (o->nterm >= RO_OCP_MAX_OBJ_TERMS || parse_term(s, n, o->kind, &o->term[o->nterm]))
      return ro_ini_error(rd->ini, e, rd->err, "'%.*s' is not a term (allowed: at most %d "
                          "terms W*KIND(NAME), KIND(NAME), W*NAME or NAME joined by +, W in "
                          "(0, 1e6], KIND mean_abs, mean_square, max_abs or integral (default "
                          "the section's kind), NAME a model output)", (int)n, s,
                          RO_OCP_MAX_OBJ_TERMS);
    o->nterm++;
    if (!plus) break;
    s = plus + 1;
  }
  rd->p->objective_line = e->line;
  snprintf(o->output, sizeof o->output, "%s", o->term[0].output);
  return RO_OK;
}

static ro_status read_objective(ro_pb_reader *rd)
{
  ro_problem *p = rd->p;
  const char *names[RO_OBJ_COUNT + 1];
  for (int i = 0; i < RO_OBJ_COUNT; i++) names[i] = ro_objective_name((ro_objective_kind)i);
  names[RO_OBJ_COUNT] = NULL;
  int k = RO_OBJ_MEAN_ABS;
  ro_status st = ro_ini_get_choice(rd->ini, "objective", "kind", 0, RO_OBJ_MEAN_ABS, names,
                                   &k, rd->err);
  if (st != RO_OK) return st;
  p->objective.kind = (ro_objective_kind)k;
  const ro_ini_entry *e = ro_ini_find(rd->ini, "objective", "terms");
  if (e) return read_terms(rd, e);
  e = ro_ini_find(rd->ini, "objective", "output");
  if (!e) return RO_OK;
  if (!ro_pb_is_name(e->value))
    return ro_ini_error(rd->ini, e, rd->err, "'%s' is not a name (allowed: a model output "
                        "such as a_b or a_t)", e->value);
  p->objective_line = e->line;
  return ro_pb_copy(rd, e, p->objective.output, sizeof p->objective.output);
}

/* One end of a bound: a number, -inf, inf or +inf. */
static int parse_end(const char *text, double *x)
{
  char t[64];
  size_t n = strlen(text);
  while (n && (text[n - 1] == ' ' || text[n - 1] == '\t')) n--;
  while (n && (*text == ' ' || *text == '\t')) text++, n--;
  if (n == 0 || n >= sizeof t) return -1;
  memcpy(t, text, n);
  t[n] = '\0';
  if (strcmp(t, "inf") == 0 || strcmp(t, "+inf") == 0) return *x = HUGE_VAL, 0;
  if (strcmp(t, "-inf") == 0) return *x = -HUGE_VAL, 0;
  return ro_parse_double(t, x);
}

/* NAME or, with scenarios, SCENARIO.NAME (a scenario's output or state). */
static int is_quantity(const ro_problem *p, const char *key)
{
  const char *dot = strchr(key, '.');
  if (!dot || p->nscen == 0) return ro_pb_is_name(key);
  char head[RO_NAME_LEN];
  if (dot - key >= (long)sizeof head) return 0;
  snprintf(head, sizeof head, "%.*s", (int)(dot - key), key);
  return ro_pb_is_name(head) && ro_pb_is_name(dot + 1);
}

/* cant_rate = lo, hi (v dh/ds, m/s) as a bound on dh: the tightest over the speeds (each
 * scenario's), so that every scenario's v dh/ds keeps within it (docs/problem-file.md). */
static void cant_rate_to_dh(const ro_problem *p, double *lo, double *hi)
{
  double l = -INFINITY, h = INFINITY;
  for (ro_int i = 0; i < (p->nscen ? p->nscen : 1); i++) {
    double v = p->nscen ? p->scen[i].v : p->v;
    l = fmax(l, *lo / v), h = fmin(h, *hi / v);
  }
  *lo = l, *hi = h;
}

static ro_status read_bound(ro_pb_reader *rd, const ro_ini_entry *e)
{
  ro_problem *p = rd->p;
  if (!is_quantity(p, e->key) || strlen(e->key) >= RO_NAME_LEN)
    return ro_ini_error(rd->ini, e, rd->err, "not a quantity name (allowed: a model output, "
                        "state or geometry field, with scenarios SCENARIO.output, of fewer "
                        "than %d characters)", RO_NAME_LEN);
  if (p->nbounds >= RO_MAX_BOUNDS)
    return ro_ini_error(rd->ini, e, rd->err, "too many bounds (allowed at most %d)",
                        RO_MAX_BOUNDS);
  const char *comma = strchr(e->value, ',');
  char lo_text[64] = "";
  double lo, hi;
  if (comma && (size_t)(comma - e->value) < sizeof lo_text)
    snprintf(lo_text, sizeof lo_text, "%.*s", (int)(comma - e->value), e->value);
  if (!comma || strchr(comma + 1, ',') || parse_end(lo_text, &lo) || parse_end(comma + 1, &hi))
    return ro_ini_error(rd->ini, e, rd->err, "'%s' is not a bound (allowed: lo, hi with "
                        "numbers or -inf, inf)", e->value);
  if (!(lo <= hi) || (isinf(lo) && lo > 0) || (isinf(hi) && hi < 0))
    return ro_ini_error(rd->ini, e, rd->err, "empty bound %s (allowed: lo <= hi)", e->value);
  if (isinf(lo) && isinf(hi))
    return ro_ini_error(rd->ini, e, rd->err, "bounds nothing (allowed: at least one finite "
                        "end)");
  ro_bound_spec *b = &p->bounds[p->nbounds++];
  snprintf(b->name, sizeof b->name, "%s", e->key);
  if (strcmp(e->key, "cant_rate") == 0) /* v dh/ds in m/s: a bound on dh (problem-file.md) */
    snprintf(b->name, sizeof b->name, "dh"), cant_rate_to_dh(p, &lo, &hi);
  if (!(lo <= hi)) /* a cant_rate with lo > 0 or hi < 0 and scenarios of different speeds */
    return ro_ini_error(rd->ini, e, rd->err, "%s as dh/ds is empty over the scenarios' "
                        "speeds (%g > %g; allowed: lo, hi that one dh/ds meets at every speed)", e->value, lo, hi);
  b->lo = lo;
  b->hi = hi;
  b->line = e->line;
  return RO_OK;
}

/* [objective] combine = sum | worst (docs/problem-file.md "[objective]"): the worst case
 * needs two terms or objective scenarios at least. */
static ro_status read_combine(ro_pb_reader *rd)
{
  static const char *const names[] = {"sum", "worst", NULL};
  ro_objective_spec *o = &rd->p->objective;
  int k = 0;
  ro_status st = ro_ini_get_choice(rd->ini, "objective", "combine", 0, 0, names, &k, rd->err);
  if (st != RO_OK || k == 0) return st;
  o->worst = 1;
  if (o->nterm < 2)
    return ro_ini_error(rd->ini, ro_ini_find(rd->ini, "objective", "combine"), rd->err,
                        "worst of %d term%s (allowed: with at least 2 terms or objective "
                        "scenarios; sum otherwise)", o->nterm ? o->nterm : 1,
                        o->nterm > 1 ? "s" : "");
  return RO_OK;
}

ro_status ro_pb_read_objective(ro_pb_reader *rd)
{
  ro_status st = read_objective(rd);
  if (st == RO_OK) st = scenario_output(rd);
  if (st == RO_OK) st = read_combine(rd);
  if (st == RO_OK) st = ro_pb_read_pct(rd);
  for (ro_int i = 0; st == RO_OK && i < rd->ini->n; i++) {
    const ro_ini_entry *e = &rd->ini->e[i];
    if (strcmp(e->section, "constraints") != 0) continue;
    st = ro_pb_is_pct_bound(e->key) ? ro_pb_read_pct_bound(rd, e) : read_bound(rd, e);
  }
  return st;
}
