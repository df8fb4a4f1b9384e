/* CVODES callbacks of the simulation with forward sensitivities: the sensitivity
 * right-hand side, the objective's quadrature and its sensitivities, the root
 * functions (docs/shooting.md sections 2-3).  The state right-hand side and its
 * Jacobian are the plain simulation's (sim_cb.c). */
#include "sim_sens_impl.h"

#include <math.h>
#include <string.h>

/* d samples / dA at every position, relative to the body frame by the same linear map
 * as the samples themselves (ro_samples_rebase with the derivatives of position 0's
 * Psi and Y as reference; docs/simulation.md section 3). */
static void samples_dA(ro_sim_sens *S, double s, int side)
{
  const ro_model *m = S->c.m;
  double tmp[RO_GS_N];
  for (ro_int j = 0; j < m->npos; j++) {
    ro_route_eval_dA(&S->route, s + m->offsets[j], side, S->dgeom);
    for (ro_int i = 0; i < S->nA; i++) {
      ro_geom_samples(&S->dgeom[i], tmp);
      memcpy(S->dgA + S->ng * i + j * RO_GS_N, tmp, sizeof tmp);
    }
  }
  for (ro_int i = 0; i < S->nA; i++) {
    double *col = S->dgA + S->ng * i;
    ro_samples_rebase(m->offsets, m->npos, col[RO_GS_PSI], col[RO_GS_Y], col, 1);
  }
}

/* G = (dg/dA) T, f_p = f_g G, y_p = y_g(out, :) G. */
static void chain_p(ro_sim_sens *S)
{
  const ro_int ng = S->ng, nx = S->nx, nA = S->nA, ny = S->c.m->ny, out = S->spec.out;
  for (ro_int c = 0; c < S->np; c++) {
    double *Gc = S->G + ng * c;
    for (ro_int q = 0; q < ng; q++) {
      double acc = 0.0;
      for (ro_int i = 0; i < nA; i++) acc += S->dgA[q + ng * i] * S->T[i + nA * c];
      Gc[q] = acc;
    }
    double yp = 0.0;
    for (ro_int r = 0; r < nx; r++) S->fp[r + nx * c] = 0.0;
    for (ro_int q = 0; q < ng; q++) {
      if (Gc[q] == 0.0) continue;
      for (ro_int r = 0; r < nx; r++) S->fp[r + nx * c] += S->fg[r + nx * q] * Gc[q];
      yp += S->c.yg[out + ny * q] * Gc[q];
    }
    S->yp[c] = yp;
  }
}

/* The model's value and Jacobians at (s, side, x), unless already cached. */
static int sens_point(ro_sim_sens *S, double s, int side, const double *x)
{
  sens_cache *K = &S->cache;
  sim_ctx *c = &S->c;
  size_t nb = sizeof(double) * (size_t)S->nx;
  if (K->valid && K->s == s && K->side == side && memcmp(K->x, x, nb) == 0) return 0;
  K->valid = 0;
  if (!ro_sim_finite_(x, S->nx)) return ro_sim_checked_(c, s, 1);
  ro_sim_samples(c, s, side);
  int rc = c->m->eval(c->m->data, s, x, c->g, NULL, c->y, c->fx, S->fg, c->yx, c->yg);
  if (rc) return ro_sim_checked_(c, s, rc);
  if (!ro_sim_finite_(c->fx, S->nx * S->nx) || !ro_sim_finite_(S->fg, S->nx * S->ng))
    return ro_sim_checked_(c, s, 1);
  samples_dA(S, s, side);
  chain_p(S);
  memcpy(S->fxs, c->fx, nb * (size_t)S->nx);
  for (ro_int k = 0; k < S->nx; k++) S->yxo[k] = c->yx[S->spec.out + c->m->ny * k];
  S->yo = c->y[S->spec.out];
  K->s = s, K->side = side, K->valid = 1;
  memcpy(K->x, x, nb);
  return 0;
}

int ro_sens_rhs1(int Ns, double s, N_Vector x, N_Vector xdot, int iS, N_Vector yS,
                 N_Vector ySdot, void *data, N_Vector t1, N_Vector t2)
{
  ro_sim_sens *S = data;
  (void)Ns, (void)xdot, (void)t1, (void)t2;
  int rc = sens_point(S, s, ro_sim_side(&S->c, s), N_VGetArrayPointer(x));
  if (rc) return rc;
  const double *v = N_VGetArrayPointer(yS), *fx = S->fxs, *fp = S->fp + S->nx * iS;
  double *d = N_VGetArrayPointer(ySdot);
  /* S_i' = f_x S_i + f_g (dg/dA) T e_i (docs/shooting.md section 2) */
  for (ro_int r = 0; r < S->nx; r++) d[r] = fp[r];
  for (ro_int k = 0; k < S->nx; k++) {
    if (v[k] == 0.0) continue;
    for (ro_int r = 0; r < S->nx; r++) d[r] += fx[r + S->nx * k] * v[k];
  }
  return 0;
}

/* The objective's output at (s, x) without Jacobians. */
static int output(ro_sim_sens *S, double s, const double *x, double *y)
{
  sim_ctx *c = &S->c;
  if (!ro_sim_finite_(x, S->nx)) return ro_sim_checked_(c, s, 1);
  ro_sim_samples(c, s, ro_sim_side(c, s));
  int rc = c->m->eval(c->m->data, s, x, c->g, NULL, c->y, NULL, NULL, NULL, NULL);
  if (rc) return ro_sim_checked_(c, s, rc);
  *y = c->y[S->spec.out];
  return isfinite(*y) ? 0 : ro_sim_checked_(c, s, 1);
}

int ro_sens_quad(double s, N_Vector x, N_Vector q, void *data)
{
  ro_sim_sens *S = data;
  double y;
  int rc = output(S, s, N_VGetArrayPointer(x), &y);
  if (rc) return rc;
  N_VGetArrayPointer(q)[0] = S->spec.square ? y * y : y;  /* q' = y or y^2 */
  return 0;
}

int ro_sens_quad_sens(int Ns, double s, N_Vector x, N_Vector *yS, N_Vector q,
                      N_Vector *qS, void *data, N_Vector t1, N_Vector tq)
{
  ro_sim_sens *S = data;
  (void)q, (void)t1, (void)tq;
  int rc = sens_point(S, s, ro_sim_side(&S->c, s), N_VGetArrayPointer(x));
  if (rc) return rc;
  double w = S->spec.square ? 2.0 * S->yo : 1.0;  /* d(y^2) = 2 y dy */
  for (int i = 0; i < Ns; i++) {
    const double *v = N_VGetArrayPointer(yS[i]);
    /* dq_i' = y_x S_i + y_g (dg/dA) T e_i */
    double d = S->yp[i];
    for (ro_int k = 0; k < S->nx; k++) d += S->yxo[k] * v[k];
    N_VGetArrayPointer(qS[i])[0] = w * d;
  }
  return 0;
}

int ro_sens_root(double s, N_Vector x, double *gout, void *data)
{
  ro_sim_sens *S = data;
  double y;
  int rc = output(S, s, N_VGetArrayPointer(x), &y);
  if (rc) return rc < 0 ? rc : -1;  /* root functions cannot ask for a retry */
  const sim_kinds *K = &S->c.kinds;
  if (!S->spec.square) gout[0] = y;
  for (ro_int j = K->first[RO_OUT_WHEEL_LOAD]; j < K->first[RO_OUT_WHEEL_LOAD + 1]; j++)
    gout[S->root_lift0 + j - K->first[RO_OUT_WHEEL_LOAD]] = S->c.y[K->idx[j]];
  /* an exact zero would stop CVODES ("root found at and very near t"; sim_cb.c) */
  for (int k = 0; k < S->nroots; k++)
    if (gout[k] == 0.0) gout[k] = RO_SIM_ROOT_ZERO;
  return 0;
}
