/* Variable and constraint bounds, and the scaling handed to Ipopt
 * (docs/collocation.md, "Bounds" and "Scaling"). */
#include "colloc_impl.h"

#include <math.h>

static void state_bounds(const ro_colloc *c, double *xl, double *xu)
{
  const ro_ocp *o = c->ocp;
  for (ro_int s = 0; s < c->nslot; s++)
    for (ro_int i = 0; i < o->nx; i++) {
      xl[o->np + s * o->nx + i] = o->x_lo[i];
      xu[o->np + s * o->nx + i] = o->x_hi[i];
    }
  ro_int v0 = c->node_slot[0], v1 = c->node_slot[c->nnode - 1];
  for (ro_int i = 0; i < o->nx; i++) {
    xl[v0 + i] = fmax(xl[v0 + i], o->x0_lo[i]);
    xu[v0 + i] = fmin(xu[v0 + i], o->x0_hi[i]);
    xl[v1 + i] = fmax(xl[v1 + i], o->x1_lo[i]);
    xu[v1 + i] = fmin(xu[v1 + i], o->x1_hi[i]);
  }
}

int ro_colloc_bounds_cb(void *d, double *xl, double *xu, double *gl, double *gu)
{
  ro_colloc *c = d;
  const ro_ocp *o = c->ocp;
  for (ro_int k = 0; k < o->np; k++) xl[k] = o->p_lo[k], xu[k] = o->p_hi[k];
  state_bounds(c, xl, xu);
  for (ro_int q = 0; q < c->npt; q++)
    for (ro_int k = 0; k < o->nu; k++) {
      xl[c->pt[q].uv + k] = o->u_lo[k];
      xu[c->pt[q].uv + k] = o->u_hi[k];
    }
  /* Slacks are free: sigma >= +-y already implies sigma >= 0, and a bound sigma >= 0
   * would make three constraints active with dependent gradients wherever y = 0 (the
   * straight before the transition), breaking LICQ (docs/collocation.md).  The eta of
   * the interpolant are free too. */
  for (ro_int q = 0; q < c->npt; q++)
    for (int t = 0; c->pt[q].sv >= 0 && t < c->nsv; t++)
      xl[c->pt[q].sv + t] = -HUGE_VAL, xu[c->pt[q].sv + t] = HUGE_VAL;
  for (int t = 0; t < c->nterm; t++)
    if (c->ttau[t] >= 0) /* a positive floor keeps tau^e's Hessian finite (section 5.8) */
      xl[c->ttau[t]] = t < o->obj_nterm && o->obj_tau_lo[t] > 0 ? o->obj_tau_lo[t] : -HUGE_VAL,
      xu[c->ttau[t]] = HUGE_VAL;
  for (ro_int r = 0; r < c->n_def_rows; r++) gl[r] = gu[r] = 0.0;
  for (ro_int r = 0; r < c->n_path_rows; r++) {
    gl[c->row_path + r] = o->y_lo[c->path_out[r]];
    gu[c->row_path + r] = o->y_hi[c->path_out[r]];
  }
  for (ro_int r = 0; r < c->n_slack_rows; r++) { /* sigma -+ y >= 0, or eta - y = 0 */
    int k, t = ro_colloc_obj_row_term(c, c->row_slack + r, &k);
    gl[c->row_slack + r] = 0.0, gu[c->row_slack + r] = ro_colloc_term_interp(c, t) ? 0.0 : HUGE_VAL;
    if (ro_colloc_off_window(c, t, c->qpt[r / c->prow]))
      gl[c->row_slack + r] = -HUGE_VAL; /* outside the term's window (section 5.8) */
  }
  for (ro_int r = 0; r < o->nlinend; r++) gl[c->row_end + r] = o->e_lo[r], gu[c->row_end + r] = o->e_hi[r];
  if (c->zeta >= 0) xl[c->zeta] = -HUGE_VAL, xu[c->zeta] = HUGE_VAL;
  for (ro_int r = 0; r < c->n_wc_rows; r++) gl[c->row_wc + r] = -HUGE_VAL, gu[c->row_wc + r] = 0.0;
  for (int r = 0; c->ncomp && !c->worst && r < c->ncomp; r++) /* composite bound rows */
    gl[c->row_wc + r] = o->obj_comp[r].lo, gu[c->row_wc + r] = o->obj_comp[r].hi;
  return 0;
}

/* Typical size of composite row r: |c0| + sum_t |c_t| y_scale_t^e_t (section 5.8). */
static double comp_scale(const ro_colloc *c, int r)
{
  const ro_ocp_comp *g = &c->ocp->obj_comp[r];
  double s = fabs(g->c0);
  for (int t = 0; t < c->nterm; t++)
    if (g->c[t] != 0.0) s += fabs(g->c[t]) * pow(c->ocp->y_scale[c->tout[t]], g->e[t]);
  return s > 0 ? s : 1.0;
}

int ro_colloc_scaling_cb(void *d, double *obj, double *xs, double *gs)
{
  ro_colloc *c = d;
  const ro_ocp *o = c->ocp;
  double ys = c->obj >= 0 ? 0.0 : 1.0; /* the objective's typical size: sum_t w_t y_scale_t */
  for (int t = 0; t < c->nterm; t++) /* (its square for mean_square) */
    ys += c->tw[t] * o->y_scale[c->tout[t]] * (c->tkind[t] == RO_OBJ_MEAN_SQUARE ? o->y_scale[c->tout[t]] : 1.0);
  /* The objective is an average over the route, but Ipopt's inertia regularisation
   * delta |dx|^2 acts on every scaled state of the mesh: scaling the objective by the
   * number of quadrature points keeps their ratio independent of the mesh
   * (docs/collocation.md, "Scaling"). */
  double nq = c->nq > 0 ? (double)c->nq : 1.0;
  *obj = nq / ys;
  for (ro_int k = 0; k < o->np; k++) xs[k] = 1.0 / o->p_scale[k];
  for (ro_int s = 0; s < c->nslot; s++)
    for (ro_int i = 0; i < o->nx; i++) xs[o->np + s * o->nx + i] = 1.0 / o->x_scale[i];
  for (ro_int q = 0; q < c->npt; q++) {
    for (ro_int k = 0; k < o->nu; k++) xs[c->pt[q].uv + k] = 1.0 / o->u_scale[k];
    for (int t = 0; c->pt[q].sv >= 0 && t < c->nterm; t++)
      if (c->tsv[t] >= 0) xs[c->pt[q].sv + c->tsv[t]] = 1.0 / o->y_scale[c->tout[t]];
  }
  for (int t = 0; t < c->nterm; t++)
    if (c->ttau[t] >= 0) xs[c->ttau[t]] = 1.0 / o->y_scale[c->tout[t]];
  for (ro_int k = 0; k < c->nint; k++)
    for (ro_int r = 0; r < c->sch->ndef; r++)
      for (ro_int i = 0; i < o->nx; i++) gs[c->iv[k].row + r * o->nx + i] = 1.0 / o->x_scale[i];
  for (ro_int r = 0; r < c->n_path_rows; r++) gs[c->row_path + r] = 1.0 / o->y_scale[c->path_out[r]];
  for (ro_int r = 0; r < c->n_slack_rows; r++) { /* rows by point, then term */
    int k, t = ro_colloc_obj_row_term(c, c->row_slack + r, &k);
    gs[c->row_slack + r] = 1.0 / o->y_scale[c->tout[t]];
  }
  for (ro_int r = 0; r < o->nlinend; r++) gs[c->row_end + r] = 1.0;
  if (c->zeta >= 0) xs[c->zeta] = 1.0 / ys; /* zeta and its rows: units of the objective */
  for (ro_int r = 0; r < c->n_wc_rows; r++) gs[c->row_wc + r] = 1.0 / ys;
  for (int r = 0; c->ncomp && !c->worst && r < c->ncomp; r++) /* g_r at the outputs' scales */
    gs[c->row_wc + r] = 1.0 / comp_scale(c, r);
  return 0;
}
