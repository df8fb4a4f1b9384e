/* Independent check of an NLP point: residuals and objective recomputed from the OCP,
 * not from the solver's report (docs/collocation.md, "Verification"). */
#include "colloc_impl.h"
#include "railopt/alloc.h"

#include <math.h>
#include <string.h>

static double defect_max(ro_colloc *c, const double *v)
{
  const ro_ocp *o = c->ocp;
  const scheme_table *t = c->sch;
  double worst = 0.0;
  for (ro_int k = 0; k < c->nint; k++) {
    const cinterval *I = &c->iv[k];
    for (int r = 0; r < t->ndef; r++)
      for (ro_int i = 0; i < o->nx; i++) {
        double d = 0.0;
        for (int j = 0; j < t->npts; j++) {
          d += t->alpha[r][j] * v[I->xv[j] + i];
          if (t->beta[r][j] != 0.0 && I->pt[j] >= 0)
            d += I->h * t->beta[r][j] * c->buf[I->pt[j]].f[i];
        }
        worst = fmax(worst, fabs(d) / o->x_scale[i]);
      }
  }
  return worst;
}

static double viol(double x, double lo, double hi)
{
  return fmax(0.0, fmax(lo - x, x - hi));
}

static double path_viol(const ro_colloc *c)
{
  const ro_ocp *o = c->ocp;
  double worst = 0.0;
  for (ro_int q = 0; q < c->npt; q++)
    for (ro_int k = 0; k < o->ny; k++) worst = fmax(worst, viol(c->buf[q].y[k], o->y_lo[k], o->y_hi[k]));
  return worst;
}

static double endpoint_viol(const ro_colloc *c, const double *v)
{
  const ro_ocp *o = c->ocp;
  const double *x0 = v + c->node_slot[0], *x1 = v + c->node_slot[c->nnode - 1];
  double worst = 0.0;
  for (ro_int r = 0; r < o->nlinend; r++) {
    double s = 0.0;
    for (ro_int i = 0; i < o->nx; i++) s += o->E0[r * o->nx + i] * x0[i] + o->E1[r * o->nx + i] * x1[i];
    worst = fmax(worst, viol(s, o->e_lo[r], o->e_hi[r]));
  }
  return worst;
}

ro_status ro_colloc_verify(ro_colloc *c, const double *v, ro_colloc_check *chk,
                           ro_error *err)
{
  if (ro_colloc_eval_points(c, v, 0))
    return ro_error_set(err, RO_ERR_NUMERIC, "verification: the problem cannot be evaluated at the point (code %d)", c->eval_error);
  chk->defect_max = defect_max(c, v);
  chk->bound_viol = path_viol(c);
  chk->endpoint_viol = endpoint_viol(c, v);
  chk->objective = ro_colloc_obj_total(c, v);
  ro_colloc_f_cb(c, v, 1, &chk->objective_nlp);
  double *b = ro_malloc(sizeof(double) * (size_t)(2 * c->nvar + 2 * c->ncon + 1));
  if (!b) return ro_error_set(err, RO_ERR_NOMEM, "verification: out of memory");
  ro_colloc_bounds_cb(c, b, b + c->nvar, b + 2 * c->nvar, b + 2 * c->nvar + c->ncon);
  chk->var_bound_viol = 0.0;
  for (ro_int k = 0; k < c->nvar; k++)
    chk->var_bound_viol = fmax(chk->var_bound_viol, viol(v[k], b[k], b[c->nvar + k]));
  ro_free(b);
  return RO_OK;
}
