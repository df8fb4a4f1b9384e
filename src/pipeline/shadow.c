/* Shadow prices of the bounds of [constraints] at a converged solve
 * (docs/sensitivity.md 5): d f* / d b = -(sum of the multipliers of the side's active
 * rows), Ipopt's signs (mult > 0 on an upper bound, < 0 on a lower one).  Path bounds
 * on outputs are NLP rows; bounds on states are variable bounds. */
#include "solve_impl.h"
#include "railopt/alloc.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Sums of the multipliers pressing on each side of bound B. */
typedef struct side_sum {
  double lo, hi;
  ro_int nlo, nhi;
} side_sum;

/* Active: the multiplier at least the slack (as ro_nlp_sensitivity). */
static void add(side_sum *s, double x, double lo, double hi, double mult)
{
  if (mult < 0 && isfinite(lo) && -mult >= x - lo) s->lo -= mult, s->nlo++;
  if (mult > 0 && isfinite(hi) && mult >= hi - x) s->hi -= mult, s->nhi++;
}

static void rows_of(const solve_ctx *c, ro_int k, const ro_bound_spec *B, const double *g,
                    side_sum *s)
{
  const ro_nlp *nlp = ro_colloc_nlp(c->col);
  for (ro_int i = 0; i < nlp->m; i++)
    if (ro_colloc_row_output(c->col, i) == k) add(s, g[i], B->lo, B->hi, c->mg[i]);
}

/* Variables that are slots of state `name` ("state NAME at s = ..."). */
static void vars_of(const solve_ctx *c, const ro_bound_spec *B, side_sum *s)
{
  const ro_nlp *nlp = ro_colloc_nlp(c->col);
  char want[RO_NAME_LEN + 16], got[RO_DERIV_NAME_LEN];
  snprintf(want, sizeof want, "state %s at", B->name);
  for (ro_int j = 0; j < nlp->n; j++) {
    ro_colloc_var_name(c->col, j, got, sizeof got);
    if (strncmp(got, want, strlen(want)) != 0) continue;
    add(s, c->v[j], B->lo, B->hi, -c->ml[j]);
    add(s, c->v[j], B->lo, B->hi, c->mu[j]);
  }
}

static void keep(ro_sens_result *S, const ro_bound_spec *B, int upper, double price, ro_int n)
{
  if (n == 0 || S->nshadow >= RO_SENS_MAX_SHADOW) return;
  ro_shadow_price *P = &S->shadow[S->nshadow++];
  snprintf(P->name, sizeof P->name, "%s", B->name);
  P->line = B->line, P->upper = upper;
  P->bound = upper ? B->hi : B->lo;
  P->price = price, P->nactive = n;
}

void ro_solve_shadow_prices(const solve_ctx *c, ro_design_result *res)
{
  const ro_problem *p = c->p;
  const ro_nlp *nlp = ro_colloc_nlp(c->col);
  double *g = ro_malloc(sizeof(double) * (size_t)(nlp->m + 1));
  res->sens.nshadow = 0;
  if (!g || nlp->eval_g(nlp->data, c->v, 1, g)) {
    ro_free(g);
    return;
  }
  for (ro_int b = 0; b < p->nbounds; b++) {
    const ro_bound_spec *B = &p->bounds[b];
    ro_int k = ro_ocp_output_index(c->ocp, B->name);
    side_sum s = {0};
    if (k >= 0) rows_of(c, k, B, g, &s);
    else vars_of(c, B, &s);
    keep(&res->sens, B, 0, s.lo, s.nlo);
    keep(&res->sens, B, 1, s.hi, s.nhi);
  }
  ro_free(g);
}
