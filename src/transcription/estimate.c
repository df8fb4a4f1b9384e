/* A posteriori error estimates of a collocation solution, interval by interval
 * (docs/collocation.md section 13).
 *
 * Each interval is solved again from its start state X_0 on two half-steps of the 3-stage
 * Radau IIA scheme (local_solve.c; L-stable, order 5): Xf, a local solution far more
 * accurate than the interval's own (its error is 2^-5 of Radau IIA's on the interval,
 * and of higher order than the other schemes').  With Xf(c_j) its
 * values at the interval's own scheme points,
 *   state:     e_k = |Xf(1) - X_end|_i / x_scale_i, the local error of the states at the
 *              interval's end (as ODE integrators measure it; inside the interval, the
 *              stage values of a stiff component carry the boundary layer after a
 *              breakpoint, which the mesh cannot resolve at any sensible width);
 *   dynamics:  d_k = -sum_r lambda_{k,r}^T R_r(Xf(c)), the interval's defect rows at the
 *              local solution weighted by their multipliers (Ipopt's: grad f + J^T lambda
 *              = 0): the first-order change of the optimal objective when the rows are
 *              made exact, a dual-weighted residual (Becker & Rannacher 2001);
 *   objective: q_k = (Q_{h/2} - Q_h) / (1 - 2^-p), the scheme's quadrature of the
 *              objective on the two half-steps against its own on the interval, both on the
 *              local solution, extrapolated (the objective's error at fixed states).
 * J_exact - J_h ~ sum_k (q_k + d_k). */
#include "colloc_impl.h"
#include "estimate_impl.h"
#include "polyabs.h"
#include "railopt/alloc.h"

#include <math.h>
#include <string.h>

typedef struct est_work {
  loc_work L;
  double *Xc, *Fc, *y;  /* [npts nx] local solution at the scheme points, f there, [ny] */
  double *u, *x, *f;    /* [nu], [nx], [nx] */
} est_work;

static ro_status est_alloc(const ro_colloc *c, est_work *w, ro_error *err)
{
  const ro_ocp *o = c->ocp;
  memset(w, 0, sizeof *w);
  ro_local_setup(&w->L);
  const int np = c->sch->npts, nb = w->L.nb;
  ro_int N = nb * o->nx;
  size_t n = (size_t)(nb * (2 * o->nx + o->ny + o->nx * o->nx) + N + N * N + o->nu +
                      2 * np * o->nx + o->ny + o->nu + 2 * o->nx + 1);
  w->L.X = ro_calloc(n, sizeof(double));
  if (!w->L.X) return ro_error_set(err, RO_ERR_NOMEM, "error estimate: out of memory");
  w->L.F = w->L.X + N, w->L.Y = w->L.F + N, w->L.FX = w->L.Y + nb * o->ny;
  w->L.R = w->L.FX + nb * o->nx * o->nx, w->L.J = w->L.R + N, w->L.u = w->L.J + N * N;
  w->Xc = w->L.u + o->nu, w->Fc = w->Xc + np * o->nx, w->y = w->Fc + np * o->nx;
  w->u = w->y + o->ny, w->x = w->u + o->nu, w->f = w->x + o->nx;
  return RO_OK;
}

/* The scheme's quadrature of the objective on [0, 1] from values y[npts] at its points
 * (the NLP's form: the exact int |p| for the interpolant). */
static double quadrature(const ro_colloc *c, int term, const double *y)
{
  const scheme_table *t = c->sch;
  ro_objective_kind k = c->tkind[term];
  if (ro_colloc_term_interp(c, term)) return ro_poly_abs_integral(c->lagM, t->npts, y, NULL, NULL);
  double s = 0.0;
  for (int j = 0; j < t->npts; j++)
    s += t->w[j] * (k == RO_OBJ_MEAN_ABS ? fabs(y[j]) : k == RO_OBJ_MEAN_SQUARE ? y[j] * y[j] : y[j]);
  return s;
}

/* The local solution at t in [0, 1] of interval k: its state into x, f into f, the
 * objective terms' outputs into y[t * RO_SCHEME_MAXPTS] (side -1 at the interval's end). */
static int local_at(ro_colloc *c, const double *v, ro_int k, est_work *w, double t, double *x,
                    double *f, double *y)
{
  const ro_ocp *o = c->ocp;
  const cinterval *I = &c->iv[k];
  ro_local_interp(c, v, I, &w->L, t, x);
  ro_colloc_interp_u(c, v, k, t, w->u);
  if (o->eval(o->data, I->s + t * I->h, t == 1.0 ? -1 : 1, x, o->nu ? w->u : NULL, v, f, w->y,
              NULL, NULL, NULL, NULL, NULL, NULL))
    return 1;
  for (int t = 0; t < c->nterm; t++) y[t * RO_SCHEME_MAXPTS] = w->y[c->tout[t]];
  return 0;
}

/* The local solution at the interval's own scheme points, f and y there. */
static int at_coarse(ro_colloc *c, const double *v, ro_int k, est_work *w, double *yc)
{
  const ro_int nx = c->ocp->nx;
  for (int j = 0; j < c->sch->npts; j++)
    if (local_at(c, v, k, w, c->sch->c[j], w->Xc + j * nx, w->Fc + j * nx, &yc[j])) return 1;
  return 0;
}

/* d_k = -sum_r lambda_r^T (sum_j alpha_rj Xc_j + h sum_j beta_rj Fc_j). */
static double dwr_term(const ro_colloc *c, const cinterval *I, const est_work *w,
                       const double *mg)
{
  const ro_int nx = c->ocp->nx;
  const scheme_table *t = c->sch;
  double d = 0.0;
  for (int r = 0; r < t->ndef; r++)
    for (ro_int i = 0; i < nx; i++) {
      double R = 0.0;
      for (int j = 0; j < t->npts; j++)
        R += t->alpha[r][j] * w->Xc[j * nx + i] + I->h * t->beta[r][j] * w->Fc[j * nx + i];
      d -= mg[I->row + r * nx + i] * R;
    }
  return d;
}

/* q_k: the scheme's quadrature on both halves against the interval's, on the local
 * solution (its values at the half-steps' scheme points evaluated there); in the worst
 * case each term's weighted by the multiplier of its row (section 5.7). */
static int quad_term(ro_colloc *c, const double *v, const double *mg, ro_int k, est_work *w,
                     const double *yc, double *q)
{
  const cinterval *I = &c->iv[k];
  const int np = c->sch->npts;
  double yh[2][RO_OCP_MAX_OBJ_TERMS * RO_SCHEME_MAXPTS], d = 0.0;
  *q = 0.0;
  if (c->obj < 0) return 0;
  for (int half = 0; half < 2; half++)
    for (int j = 0; j < np; j++)
      if (local_at(c, v, k, w, 0.5 * (half + c->sch->c[j]), w->x, w->f, &yh[half][j])) return 1;
  for (int t = 0; t < c->nterm; t++) { /* sum_t w_t (section 5.6); max_abs: none */
    const double *a = yh[0] + t * RO_SCHEME_MAXPTS, *b = yh[1] + t * RO_SCHEME_MAXPTS;
    if (c->tkind[t] == RO_OBJ_MAX_ABS) continue;
    d += (c->worst ? (c->ncomp ? 0.0 : mg[c->row_wc + t]) : 1.0) * c->tl[t] * (0.5 * (quadrature(c, t, a) + quadrature(c, t, b)) -
                     quadrature(c, t, yc + t * RO_SCHEME_MAXPTS));
  }
  *q = I->h * d / (1.0 - ldexp(1.0, -c->sch->order));
  return 0;
}

/* The local error at the interval's end, as ODE integrators measure it. */
static double state_term(const ro_colloc *c, const double *v, const cinterval *I,
                         const est_work *w)
{
  const int j = c->sch->npts - 1;
  double e = 0.0;
  for (ro_int i = 0; i < c->ocp->nx; i++)
    e = fmax(e, fabs(w->Xc[j * c->ocp->nx + i] - v[I->xv[j] + i]) / c->ocp->x_scale[i]);
  return e;
}

ro_status ro_colloc_estimate(ro_colloc *c, const double *v, const double *mg, double *eta_obj,
                             double *eta_state, ro_colloc_estimate_info *est, ro_error *err)
{
  est_work w;
  memset(est, 0, sizeof *est);
  if (ro_colloc_eval_points(c, v, 1))
    return ro_error_set(err, RO_ERR_NUMERIC, "error estimate: the solution cannot be evaluated (code %d)", c->eval_error);
  ro_status st = est_alloc(c, &w, err);
  if (st != RO_OK) return st;
  double yc[RO_OCP_MAX_OBJ_TERMS * RO_SCHEME_MAXPTS];
  for (ro_int k = 0; k < c->nint; k++) {
    const cinterval *I = &c->iv[k];
    double q = 0.0, d = 0.0, e = HUGE_VAL;
    if (k == c->rest_iv || ro_local_solve(c, v, k, &w.L) < 0 || at_coarse(c, v, k, &w, yc) ||
        quad_term(c, v, mg, k, &w, yc, &q)) {
      est->nfail += k != c->rest_iv; /* no estimate: the interval is split */
      e = k == c->rest_iv ? 0.0 : HUGE_VAL, q = 0.0;
    } else {
      d = dwr_term(c, I, &w, mg), e = state_term(c, v, I, &w);
    }
    est->quad += q, est->dwr += d, est->bound += fabs(q + d);
    est->state = fmax(est->state, e);
    if (eta_obj) eta_obj[k] = isfinite(e) ? fabs(q + d) : HUGE_VAL;
    if (eta_state) eta_state[k] = e;
  }
  ro_free(w.L.X);
  est->objective = ro_colloc_obj_total(c, v);
  est->error = est->quad + est->dwr;
  double J = fabs(est->objective) > 0 ? fabs(est->objective) : 1.0;
  est->rel = fabs(est->error) / J;
  est->rel_bound = est->bound / J;
  return RO_OK;
}
