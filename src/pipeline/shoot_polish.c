/* Polishing a collocation optimum by shooting (docs/shooting.md section 9): the problem
 * with its starting curve replaced by the collocation's coefficients. */
#include <math.h>
#include <string.h>

#include "railopt/alloc.h"
#include "railopt/shoot.h"

ro_status ro_shoot_polish(const ro_problem *p, const ro_design_result *colloc,
                          const ro_shoot_options *opt, ro_progress_fn progress,
                          void *progress_ctx, ro_design_result *res, ro_error *err)
{
  memset(res, 0, sizeof *res);
  if (colloc->ncoef != p->route.curve.ncoef)
    return ro_error_set(err, RO_ERR_INPUT, "%s: polish: the collocation result has %d "
                        "coefficients, the problem %d", p->path, (int)colloc->ncoef,
                        (int)p->route.curve.ncoef);
  ro_problem *q = ro_malloc(sizeof *q);  /* a problem is large: not on the stack */
  if (!q) return ro_error_set(err, RO_ERR_NOMEM, "%s: polish: out of memory", p->path);
  *q = *p;
  q->initial = RO_INIT_COEFFICIENTS;
  memcpy(q->route.curve.A, colloc->A, sizeof(double) * (size_t)colloc->ncoef);
  ro_status st = ro_shoot_solve(q, opt, progress, progress_ctx, res, err);
  ro_free(q);
  return st;
}

void ro_shoot_polish_change(const ro_design_result *colloc, const ro_design_result *pol,
                            double *dA, double *rel)
{
  *dA = 0.0;
  for (ro_int i = 0; i < pol->ncoef; i++) *dA = fmax(*dA, fabs(pol->A[i] - colloc->A[i]));
  *rel = pol->objective_sim / colloc->objective_sim - 1.0;
}
