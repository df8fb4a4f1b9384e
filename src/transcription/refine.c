/* Adaptive mesh refinement from the per-interval error estimates (docs/collocation.md
 * section 13): split where the estimate is large, merge where it is tiny. */
#include "colloc_impl.h"
#include "railopt/alloc.h"

#include <math.h>

/* Node s is a breakpoint of the OCP (or the end of its rest piece). */
static int is_break(const ro_colloc *c, double s)
{
  for (ro_int b = 0; b < c->ocp->nbreak; b++)
    if (c->ocp->breaks[b] == s) return 1;
  return 0;
}

/* Parts interval k is split into: its objective estimate against its share b_k of
 * tol_obj (the error density falls as h^p), its state estimate against tol_state (the
 * interval's error falls as h^q). */
static int parts(const ro_colloc *c, ro_int k, const double *eo, const double *es,
                 double tol_obj, double tol_state)
{
  double b = tol_obj * c->iv[k].h / c->L, m = 1.0;
  int p = c->sch->order, q = c->nf + 1;
  if (eo && tol_obj > 0 && eo[k] > b) m = fmax(m, ceil(pow(eo[k] / b, 1.0 / p)));
  if (es && tol_state > 0 && es[k] > tol_state) m = fmax(m, ceil(pow(es[k] / tol_state, 1.0 / q)));
  return (int)fmin(m, RO_REFINE_MAX_SPLIT);
}

/* Both estimates of interval k so small that it could be twice as wide (a quarter of
 * the target after doubling). */
static int tiny(const ro_colloc *c, ro_int k, const double *eo, const double *es,
                double tol_obj, double tol_state)
{
  double b = tol_obj * c->iv[k].h / c->L;
  int p = c->sch->order, q = c->nf + 1;
  return (!eo || eo[k] * ldexp(1.0, p + 1) <= 0.25 * b) &&
         (!es || es[k] * ldexp(1.0, q) <= 0.25 * tol_state);
}

/* The m - 1 inner nodes and the end of interval I: uniform, or, after a breakpoint (where
 * a stiff component's boundary layer sits at the interval's start), growing by
 * RO_REFINE_GRADE from the start. */
static void split(const ro_colloc *c, const cinterval *I, int m, double *x, ro_int *n)
{
  double w = 1.0, sum = 0.0, part[RO_REFINE_MAX_SPLIT];
  int graded = m > 1 && I->s > c->ocp->s0 && is_break(c, I->s);
  for (int j = 0; j < m; j++, w *= graded ? RO_REFINE_GRADE : 1.0) part[j] = w, sum += w;
  double at = 0.0;
  for (int j = 0; j + 1 < m; j++) x[(*n)++] = I->s + I->h * (at += part[j]) / sum;
  x[(*n)++] = I->s + I->h;
}

ro_status ro_colloc_refine(const ro_colloc *c, const double *eo, const double *es,
                           double tol_obj, double tol_state, double h_cap, double **nodes,
                           ro_int *nnodes, ro_error *err)
{
  ro_int cap = c->nint * RO_REFINE_MAX_SPLIT + 2, n = 0;
  double *x = ro_malloc(sizeof(double) * (size_t)cap);
  if (!x) return ro_error_set(err, RO_ERR_NOMEM, "mesh refinement: out of memory");
  x[n++] = c->iv[0].s;
  for (ro_int k = 0; k < c->nint; k++) {
    const cinterval *I = &c->iv[k];
    int m = k == c->rest_iv ? 1 : parts(c, k, eo, es, tol_obj, tol_state);
    if (m == 1 && k + 1 < c->nint && k != c->rest_iv && !is_break(c, I->s + I->h) &&
        I->h + c->iv[k + 1].h <= h_cap && parts(c, k + 1, eo, es, tol_obj, tol_state) == 1 &&
        tiny(c, k, eo, es, tol_obj, tol_state) && tiny(c, k + 1, eo, es, tol_obj, tol_state)) {
      x[n++] = c->iv[k + 1].s + c->iv[k + 1].h; /* merged with its right neighbour */
      k++;
      continue;
    }
    split(c, I, m, x, &n);
  }
  x[n - 1] = c->ocp->s1;
  if (n - 1 > RO_MESH_MAX_INTERVALS) {
    ro_free(x);
    return ro_error_set(err, RO_ERR_INPUT, "mesh refinement: the refined mesh would need %d "
                        "intervals (allowed at most %d; raise mesh_tol)", (int)(n - 1),
                        RO_MESH_MAX_INTERVALS);
  }
  *nodes = x;
  *nnodes = n;
  return RO_OK;
}
