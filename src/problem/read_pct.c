/* EN 12299's P_CT as the objective (`[objective] pct = standing | seated`) or as a bound
 * (`[constraints] pct_standing = -inf, P`): three max_abs terms over the comfort
 * wrapper's a_pf, jerk_pf and roll_f appended to the objective (docs/comfort.md section
 * 10, docs/problem-file.md "[objective]"). */
#include "problem_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int ro_pb_is_pct_bound(const char *key)
{
  return strcmp(key, "pct_standing") == 0 || strcmp(key, "pct_seated") == 0;
}

/* The objective as terms (the one output as its first, weight 1), then the three P_CT
 * terms of weight w. */
static ro_status add_terms(ro_pb_reader *rd, const ro_ini_entry *e, double w)
{
  ro_objective_spec *o = &rd->p->objective;
  static const char *const out[3] = {"a_pf", "jerk_pf", "roll_f"};
  if (o->nterm == 0 && w == 0.0) {
    o->term[0].weight = 1.0, o->term[0].kind = o->kind, o->nterm = 1;
    snprintf(o->term[0].output, sizeof o->term[0].output, "%s", o->output);
  }
  if (o->pct || o->pct_bound || o->nterm + 3 > RO_OCP_MAX_OBJ_TERMS || rd->p->nscen)
    return ro_ini_error(rd->ini, e, rd->err, "%s with %d other term%s%s (allowed: one P_CT, "
                        "objective or bound, with at most %d other terms, without scenarios)",
                        o->pct || o->pct_bound ? "a second P_CT" : "P_CT", o->nterm,
                        o->nterm == 1 ? "" : "s", rd->p->nscen ? " and scenarios" : "",
                        RO_OCP_MAX_OBJ_TERMS - 3);
  o->pct_term = o->nterm;
  for (int k = 0; k < 3; k++) {
    ro_objective_term *t = &o->term[o->nterm++];
    snprintf(t->output, sizeof t->output, "%s", out[k]);
    t->weight = w, t->kind = RO_OBJ_MAX_ABS;
  }
  if (w > 0) snprintf(o->output, sizeof o->output, "%s", o->term[0].output);
  return RO_OK;
}

ro_status ro_pb_read_pct(ro_pb_reader *rd)
{
  static const char *const names[] = {"none", "standing", "seated", NULL};
  int k = 0;
  ro_status st = ro_ini_get_choice(rd->ini, "objective", "pct", 0, 0, names, &k, rd->err);
  if (st != RO_OK || k == 0) return st;
  const ro_ini_entry *e = ro_ini_find(rd->ini, "objective", "pct");
  ro_objective_spec *o = &rd->p->objective;
  if (o->nterm || o->worst || ro_ini_find(rd->ini, "objective", "output") ||
      ro_ini_find(rd->ini, "objective", "kind"))
    return ro_ini_error(rd->ini, e, rd->err, "not with [objective] kind, output, terms or "
                        "combine (allowed: pct alone)");
  st = add_terms(rd, e, 1.0);
  o->pct = k, o->worst = 1, o->kind = RO_OBJ_MAX_ABS; /* --json objective_kind, _output: the first term */
  return st;
}

ro_status ro_pb_read_pct_bound(ro_pb_reader *rd, const ro_ini_entry *e)
{
  const char *comma = strchr(e->value, ',');
  char lo[64] = "";
  double hi;
  if (comma && (size_t)(comma - e->value) < sizeof lo)
    snprintf(lo, sizeof lo, "%.*s", (int)(comma - e->value), e->value);
  char *l = lo + strspn(lo, " \t");
  l[strcspn(l, " \t")] = '\0';
  if (!comma || strcmp(l, "-inf") != 0 || ro_parse_double(comma + 1 + strspn(comma + 1, " \t"), &hi) ||
      !(hi > 0) || !isfinite(hi))
    return ro_ini_error(rd->ini, e, rd->err, "'%s' is not a P_CT bound (allowed: -inf, P "
                        "with P > 0)", e->value);
  ro_objective_spec *o = &rd->p->objective;
  ro_status st = add_terms(rd, e, 0.0);
  o->pct_bound = strcmp(e->key, "pct_standing") == 0 ? 1 : 2, o->pct_hi = hi;
  return st;
}
