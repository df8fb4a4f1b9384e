/* The objective of a transcription over one output y, or the weighted sum
 * sum_t w_t J_t(y_t) of several terms, each of its own kind (docs/collocation.md
 * sections 5, 5.6):
 * names of the kinds, its value and gradient, and the value recomputed from the outputs.
 *
 *   mean_abs, interpolant: (1/L) sum_k h_k int_0^1 |p_k(t)| dt, p_k interpolating the
 *                          variables eta_q = y(x_q) at the interval's scheme points;
 *   mean_abs, slacks:      sum_q W_q sigma_q with sigma_q >= +-y_q;
 *   max_abs:               tau_t >= +-y_q, one tau per term;
 *   mean_square, integral: sum_q W_q y_q^2, sum_q W_q y_q;
 * plus the terminal cost phi(x(s1), p) when the OCP has one (terminal.c, section 5.5). */
#include "colloc_impl.h"
#include "polyabs.h"
#include "railopt/alloc.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const names[RO_OBJ_COUNT] = {"mean_abs", "mean_square", "max_abs",
                                                "integral"};
static const char *const abs_names[RO_ABS_COUNT] = {"interpolant", "slacks", "auto"};

const char *ro_objective_name(ro_objective_kind k)
{
  return (k >= 0 && k < RO_OBJ_COUNT) ? names[k] : NULL;
}

int ro_objective_from_name(const char *name)
{
  for (int k = 0; k < RO_OBJ_COUNT; k++)
    if (strcmp(name, names[k]) == 0) return k;
  return -1;
}

int ro_objective_uses(const ro_objective_spec *o, ro_objective_kind k)
{
  if (o->nterm == 0) return o->kind == k;
  for (int t = 0; t < o->nterm; t++)
    if (o->term[t].kind == k) return 1;
  return 0;
}

ro_objective_kind ro_objective_first_kind(const ro_objective_spec *o)
{
  return o->nterm > 0 ? o->term[0].kind : o->kind;
}

const char *ro_objective_describe(const ro_objective_spec *o, char *buf, size_t len)
{
  if (!len) return buf;
  if (o->pct) { /* the NLP's upper bound of the standard's P_CT (docs/comfort.md 10) */
    snprintf(buf, len, "P_CT %s %% (EN 12299, NLP's upper bound)", o->pct == 1 ? "standing" : "seated");
    return buf;
  }
  if (o->nterm == 0) {
    snprintf(buf, len, "%s of %s", ro_objective_name(o->kind), o->output);
    return buf;
  }
  size_t n = (size_t)snprintf(buf, len, "%s of %d terms", o->worst ? "worst case" : "sum", o->nterm);
  for (int t = 0; t < o->nterm && n < len; t++)
    n += (size_t)snprintf(buf + n, len - n, "%s%g*%s(%s)", t ? " + " : " ", o->term[t].weight,
                          ro_objective_name(o->term[t].kind), o->term[t].output);
  return buf;
}

const char *ro_abs_quad_name(ro_abs_quad q)
{
  return (q >= 0 && q < RO_ABS_COUNT) ? abs_names[q] : NULL;
}

int ro_abs_quad_from_name(const char *name)
{
  for (int k = 0; k < RO_ABS_COUNT; k++)
    if (strcmp(name, abs_names[k]) == 0) return k;
  return -1;
}

void ro_colloc_set_abs_band(ro_colloc *c, double rel)
{
  for (int t = 0; t < c->nterm; t++) c->tband[t] = rel > 0 ? rel * c->ocp->y_scale[c->tout[t]] : 0.0;
}

ro_abs_quad ro_abs_quad_resolve(ro_abs_quad q, ro_scheme s)
{
  if (q != RO_ABS_AUTO) return q;
  return s == RO_SCHEME_TRAPEZOIDAL ? RO_ABS_SLACKS : RO_ABS_INTERPOLANT;
}

double ro_colloc_obj_row_sign(const ro_colloc *c, int t, int r)
{
  return (ro_colloc_term_interp(c, t) || r == 0) ? -1.0 : 1.0;
}

int ro_colloc_obj_row_term(const ro_colloc *c, ro_int i, int *r)
{
  int rr = (int)((i - c->row_slack) % c->prow), t = 0;
  while (rr >= c->trow[t] + c->trows[t]) t++;
  *r = rr - c->trow[t];
  return t;
}

void ro_colloc_interval_y(const ro_colloc *c, const cinterval *I, int t, const double *v,
                          double *y)
{
  for (int j = 0; j < c->sch->npts; j++) {
    const cpoint *P = &c->pt[I->pt[j]];
    y[j] = v ? v[P->sv + c->tsv[t]] : c->buf[I->pt[j]].y[c->tout[t]];
  }
}

/* The rest interval [s0, s_rest] when the state there is known (x(s0) fixed, f = 0, no
 * controls) and y does not depend on p: its outputs are constants, and so is its part of
 * the objective.  It is left out of the sum: y is often identically 0 there (the vehicle
 * on the straight), where |p| has a kink in every direction. */
static int rest_constant(const ro_colloc *c)
{
  const ro_ocp *o = c->ocp;
  const cinterval *I = &c->iv[0];
  if (!c->interp || !(o->s_rest > o->s0) || o->nu > 0 || c->nint < 2 || I->s + I->h != o->s_rest)
    return 0;
  for (ro_int i = 0; i < o->nx; i++)
    if (o->x0_lo[i] != o->x0_hi[i]) return 0;
  for (int j = 0; j < c->sch->npts; j++)
    if (c->pt[I->pt[j]].pact) return 0;
  return 1;
}

ro_status ro_colloc_obj_setup(ro_colloc *c, ro_error *err)
{
  const ro_ocp *o = c->ocp;
  c->rest_iv = -1;
  memset(c->tconst, 0, sizeof c->tconst);
  if (!rest_constant(c)) return RO_OK;
  const cinterval *I = &c->iv[0];
  double y[RO_SCHEME_MAXPTS], *p = ro_calloc((size_t)o->np + 1, sizeof(double));
  if (!p) return ro_error_set(err, RO_ERR_NOMEM, "collocation: out of memory");
  int bad = 0;
  for (int j = 0; j < c->sch->npts && !bad; j++) { /* y does not depend on p here */
    cbuf *B = &c->buf[I->pt[j]];
    bad = o->eval(o->data, c->pt[I->pt[j]].s, c->pt[I->pt[j]].side, o->x0_lo, NULL, p, B->f,
                  B->y, NULL, NULL, NULL, NULL, NULL, NULL);
  }
  ro_free(p);
  if (bad) return RO_OK; /* not evaluable: it stays in the sum */
  c->rest_iv = 0;
  for (int t = 0; t < c->nterm; t++) {
    if (!ro_colloc_term_interp(c, t)) continue;
    ro_colloc_interval_y(c, I, t, NULL, y);
    c->tconst[t] = c->tl[t] * I->h * ro_poly_abs_integral(c->lagM, c->sch->npts, y, NULL, NULL);
  }
  return RO_OK;
}

/* A mean_abs term by the interpolant: w_t (1/L) sum_k h_k int |p_k| (section 5.2), from
 * eta (v) with the Huber band of the NLP (section 5.3), or exactly from the outputs (v
 * NULL); gradient added to g[eta] when g is not NULL. */
static double interp_term(const ro_colloc *c, int t, const double *v, double *g)
{
  const int n = c->sch->npts;
  double f = c->tconst[t], y[RO_SCHEME_MAXPTS], gr[RO_SCHEME_MAXPTS];
  for (ro_int k = c->rest_iv + 1; k < c->nint; k++) {
    const cinterval *I = &c->iv[k];
    double w = c->tl[t] * I->h;
    ro_colloc_interval_y(c, I, t, v, y);
    f += w * ro_poly_huber_integral(c->lagM, n, y, v ? c->tband[t] : 0.0, g ? gr : NULL, NULL);
    for (int j = 0; g && j < n; j++) g[c->pt[I->pt[j]].sv + c->tsv[t]] += w * gr[j];
  }
  return f;
}

/* w_t J_t of term t from the outputs in the point buffers (no slacks). */
static double term_from_outputs(const ro_colloc *c, int t)
{
  if (ro_colloc_term_interp(c, t)) return interp_term(c, t, NULL, NULL);
  double f = 0.0;
  for (ro_int m = 0; m < c->nq; m++) {
    ro_int q = c->qpt[m];
    double y = c->buf[q].y[c->tout[t]], w = c->tl[t] * c->pt[q].w;
    switch (c->tkind[t]) {
    case RO_OBJ_MEAN_ABS: f += w * fabs(y); break;
    case RO_OBJ_MEAN_SQUARE: f += w * y * y; break;
    case RO_OBJ_MAX_ABS: f = ro_colloc_off_window(c, t, q) ? f : fmax(f, c->tw[t] * fabs(y)); break;
    default: f += w * y; break;
    }
  }
  return f;
}

int ro_colloc_obj_active(const ro_colloc *c)
{
  int a = 0;
  for (int t = 1; t < c->nterm; t++)
    if (term_from_outputs(c, t) > term_from_outputs(c, a)) a = t;
  return a;
}

/* The worst of the composite rows at tau_t = max |y_t| over the term's window (5.8). */
static double comp_from_outputs(const ro_colloc *c)
{
  double tau[RO_OCP_MAX_OBJ_TERMS], f = -HUGE_VAL;
  for (int t = 0; t < c->nterm; t++) {
    tau[t] = c->ocp->obj_tau_lo[t] > 0 ? c->ocp->obj_tau_lo[t] : 0.0;
    for (ro_int m = 0; m < c->nq; m++)
      if (!ro_colloc_off_window(c, t, c->qpt[m])) tau[t] = fmax(tau[t], fabs(c->buf[c->qpt[m]].y[c->tout[t]]));
  }
  for (int r = 0; r < c->ncomp; r++) f = fmax(f, ro_colloc_comp_value(c, tau, r));
  return f;
}

double ro_colloc_obj_from_outputs(const ro_colloc *c)
{
  if (c->obj < 0) return 0.0;
  if (c->worst && c->ncomp) return comp_from_outputs(c); /* section 5.8 */
  if (c->worst) return term_from_outputs(c, ro_colloc_obj_active(c)); /* section 5.7 */
  double f = 0.0;
  for (int t = 0; t < c->nterm; t++) f += term_from_outputs(c, t);
  return f;
}

/* 1 if some term needs the outputs themselves (mean_square, integral). */
static int needs_outputs(const ro_colloc *c)
{
  for (int t = 0; t < c->nterm; t++)
    if (c->tkind[t] == RO_OBJ_MEAN_SQUARE || c->tkind[t] == RO_OBJ_INTEGRAL) return 1;
  return 0;
}

double ro_colloc_oterm_at(const ro_colloc *c, const double *v, int t)
{
  double f = 0.0;
  if (ro_colloc_term_interp(c, t)) return interp_term(c, t, v, NULL);
  if (c->ttau[t] >= 0) return c->tw[t] * v[c->ttau[t]];
  if (c->tsv[t] < 0) return term_from_outputs(c, t);
  for (ro_int m = 0; m < c->nq; m++)
    f += c->tl[t] * c->pt[c->qpt[m]].w * v[c->pt[c->qpt[m]].sv + c->tsv[t]];
  return f;
}

/* The running part of the objective: sum_t w_t J_t (taus, slacks and eta from v, the
 * other kinds from the outputs), or the worst case's bound zeta. */
static int running_value(ro_colloc *c, const double *v, double *f)
{
  *f = 0.0;
  if (c->worst) {
    *f = v[c->zeta];
    return 0;
  }
  if (needs_outputs(c) && ro_colloc_eval_points(c, v, 0)) return 1;
  for (int t = 0; t < c->nterm; t++) *f += ro_colloc_oterm_at(c, v, t);
  return 0;
}

/* Add a * (gradient of output k at point q) to g. */
static void add_output_grad(const ro_colloc *c, ro_int q, ro_int k, double a, double *g)
{
  const ro_ocp *o = c->ocp;
  const cpoint *P = &c->pt[q];
  const cbuf *B = &c->buf[q];
  for (ro_int e = c->yx_rows.ptr[k]; e < c->yx_rows.ptr[k + 1]; e++) {
    ro_int cc = c->yx_rows.col[e];
    g[P->xv + cc] += a * B->yx[k + o->ny * cc];
  }
  for (ro_int e = c->yu_rows.ptr[k]; o->nu && e < c->yu_rows.ptr[k + 1]; e++) {
    ro_int cc = c->yu_rows.col[e];
    g[P->uv + cc] += a * B->yu[k + o->ny * cc];
  }
  for (ro_int e = c->yp_rows.ptr[k]; P->pact && e < c->yp_rows.ptr[k + 1]; e++) {
    ro_int cc = c->yp_rows.col[e];
    g[cc] += a * B->yp[k + o->ny * cc];
  }
}

void ro_colloc_oterm_grad(const ro_colloc *c, const double *v, int t, double *g)
{
  if (ro_colloc_term_interp(c, t)) {
    interp_term(c, t, v, g);
    return;
  }
  if (c->ttau[t] >= 0) g[c->ttau[t]] += c->tw[t];
  for (ro_int m = 0; c->ttau[t] < 0 && m < c->nq; m++) {
    ro_int q = c->qpt[m];
    double w = c->tl[t] * c->pt[q].w, y = c->buf[q].y[c->tout[t]];
    if (c->tsv[t] >= 0) g[c->pt[q].sv + c->tsv[t]] += w;
    else add_output_grad(c, q, c->tout[t], w * (c->tkind[t] == RO_OBJ_MEAN_SQUARE ? 2.0 * y : 1.0), g);
  }
}

/* Its gradient into g[nvar] (zeroed first). */
static int running_grad(ro_colloc *c, const double *v, double *g)
{
  memset(g, 0, sizeof(double) * (size_t)c->nvar);
  if (c->worst) {
    g[c->zeta] = 1.0;
    return 0;
  }
  if (needs_outputs(c) && ro_colloc_eval_points(c, v, 1)) return 1;
  for (int t = 0; t < c->nterm; t++) ro_colloc_oterm_grad(c, v, t, g);
  return 0;
}

int ro_colloc_obj_value(ro_colloc *c, const double *v, double *f)
{
  double phi;
  if (running_value(c, v, f) || ro_colloc_term_value(c, v, &phi)) return 1;
  *f += phi;
  return 0;
}

int ro_colloc_obj_grad(ro_colloc *c, const double *v, double *g)
{
  return running_grad(c, v, g) || ro_colloc_term_grad(c, v, g);
}

double ro_colloc_obj_total(ro_colloc *c, const double *v)
{
  double phi;
  if (ro_colloc_term_value(c, v, &phi)) return NAN;
  return ro_colloc_obj_from_outputs(c) + phi;
}
