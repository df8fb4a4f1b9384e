/* Composite rows over the bound variables of the max_abs terms (docs/collocation.md
 * section 5.8):
 *
 *   g_r(tau) = c0_r + sum_t c_rt tau_t^e_rt,
 *
 * a bound row lo_r <= g_r <= hi_r, or with the worst case a row g_r - zeta <= 0 in
 * place of the per-term rows of worst.c.  Their Hessian is diagonal in tau:
 * sum_r lam_r c_rt e_rt (e_rt - 1) tau_t^(e_rt - 2), one triplet per term with a
 * non-linear exponent, appended after the objective's own block (obj_hess.c). */
#include "colloc_impl.h"

#include <math.h>

ro_status ro_colloc_comp_check(const ro_ocp *o, ro_error *err)
{
  if (o->obj_ncomp < 0 || o->obj_ncomp > RO_OCP_MAX_COMP || (o->obj_ncomp && o->obj_nterm < 1))
    return ro_error_set(err, RO_ERR_INPUT, "collocation: %d composite rows over %d terms "
                        "(allowed: 0 to %d, over weighted terms)", o->obj_ncomp,
                        (int)o->obj_nterm, RO_OCP_MAX_COMP);
  for (int r = 0; r < o->obj_ncomp; r++)
    for (ro_int t = 0; t < o->obj_nterm; t++) {
      const ro_ocp_comp *g = &o->obj_comp[r];
      int maxabs = o->obj_kind[t] == RO_OBJ_MAX_ABS + 1;
      if ((g->c[t] != 0.0 && (!maxabs || !(g->e[t] > 0))) || (o->obj_worst && !maxabs))
        return ro_error_set(err, RO_ERR_INPUT, "collocation: composite row %d, term %d: "
                            "kind %d, coefficient %g, exponent %g (allowed: non-zero "
                            "coefficients on max_abs terms, exponent > 0; with the worst "
                            "case every term max_abs)", r, (int)t, o->obj_kind[t] - 1,
                            g->c[t], g->e[t]);
    }
  return RO_OK;
}

double ro_colloc_comp_value(const ro_colloc *c, const double *tau, int r)
{
  const ro_ocp_comp *g = &c->ocp->obj_comp[r];
  double f = g->c0;
  for (int t = 0; t < c->nterm; t++)
    if (g->c[t] != 0.0) f += g->c[t] * pow(tau[t], g->e[t]);
  return f;
}

/* The terms' tau at v (0 for the other kinds). */
static void taus(const ro_colloc *c, const double *v, double *tau)
{
  for (int t = 0; t < c->nterm; t++) tau[t] = c->ttau[t] >= 0 ? v[c->ttau[t]] : 0.0;
}

double ro_colloc_comp_at(const ro_colloc *c, const double *v, int r)
{
  double tau[RO_OCP_MAX_OBJ_TERMS];
  taus(c, v, tau);
  return ro_colloc_comp_value(c, tau, r);
}

void ro_colloc_comp_grad(const ro_colloc *c, const double *v, int r, double *gr)
{
  const ro_ocp_comp *g = &c->ocp->obj_comp[r];
  for (int t = 0; t < c->nterm; t++)
    if (g->c[t] != 0.0) {
      double tau = v[c->ttau[t]];
      gr[c->ttau[t]] += g->e[t] == 1.0 ? g->c[t] : g->c[t] * g->e[t] * pow(tau, g->e[t] - 1.0);
    }
}

/* 1 if term t has a non-linear exponent in some composite row. */
static int curved(const ro_colloc *c, int t)
{
  for (int r = 0; r < c->ncomp; r++)
    if (c->ocp->obj_comp[r].c[t] != 0.0 && c->ocp->obj_comp[r].e[t] != 1.0) return 1;
  return 0;
}

ro_int ro_colloc_comp_hess_walk(ro_colloc *c, ro_int n)
{
  c->hess_comp = n;
  for (int t = 0; t < c->nterm; t++)
    if (curved(c, t)) {
      if (c->hrow) c->hrow[n] = c->hcol[n] = c->ttau[t];
      n++;
    }
  return n;
}

void ro_colloc_comp_hess(ro_colloc *c, const double *v, const double *lam, double *val)
{
  ro_int n = c->hess_comp;
  for (int t = 0; t < c->nterm; t++) {
    if (!curved(c, t)) continue;
    double h = 0.0, tau = v[c->ttau[t]];
    for (int r = 0; r < c->ncomp; r++) {
      const ro_ocp_comp *g = &c->ocp->obj_comp[r];
      if (g->c[t] != 0.0)
        h += lam[c->row_wc + r] * g->c[t] * g->e[t] * (g->e[t] - 1.0) * pow(tau, g->e[t] - 2.0);
    }
    val[n++] = h;
  }
}
