/* Equilibrium of a model under constant geometry samples: Newton's method with the
 * model's analytic Jacobian, linear systems by KLU on the declared pattern
 * (docs/model.md section 12). */
#include "railopt/model.h"
#include "railopt/alloc.h"

#include <klu.h>
#include <math.h>
#include <string.h>

/* Work space of one solve. */
typedef struct newton_ws {
  ro_int n;
  ro_csc *J;           /* pattern of df/dx plus the diagonal, with values */
  double *fx, *f, *ft, *xt, *dx;
} newton_ws;

static void ws_free(newton_ws *w)
{
  ro_csc_free(w->J), ro_free(w->fx);
  ro_free(w->f), ro_free(w->ft), ro_free(w->xt), ro_free(w->dx);
}

/* Pattern of df/dx with every diagonal entry added (ro_csc_add_diag: KLU needs a
 * structurally nonsingular matrix; a missing diagonal is an explicit zero). */
static ro_status ws_alloc(const ro_model *m, newton_ws *w)
{
  ro_int n = m->nx;
  memset(w, 0, sizeof *w);
  w->n = n;
  w->J = ro_csc_add_diag(m->pat_fx, 1);
  w->fx = ro_calloc((size_t)n * n, sizeof *w->fx);
  w->f = ro_calloc((size_t)n, sizeof *w->f);
  w->ft = ro_calloc((size_t)n, sizeof *w->ft);
  w->xt = ro_calloc((size_t)n, sizeof *w->xt);
  w->dx = ro_calloc((size_t)n, sizeof *w->dx);
  if (!w->J || !w->fx || !w->f || !w->ft || !w->xt || !w->dx) return RO_ERR_NOMEM;
  return RO_OK;
}

static double scaled_norm(const ro_model *m, const double *v)
{
  double r = 0.0;
  for (ro_int i = 0; i < m->nx; i++) r = fmax(r, fabs(v[i]) / m->state_scale[i]);
  return r;
}

/* Residual norm: f = dX/ds scaled by the states' magnitudes. */
static int residual(const ro_model *m, double s, const double *x, const double *g,
                    double *f, double *J, double *nrm)
{
  int rc = m->eval(m->data, s, x, g, f, NULL, J, NULL, NULL, NULL);
  *nrm = rc == 0 ? scaled_norm(m, f) : HUGE_VAL;
  return rc;
}

/* Backtracking along dx until the residual decreases; returns the accepted norm. */
static double line_search(const ro_model *m, double s, const double *g, newton_ws *w,
                          double *x, double nrm)
{
  for (double t = 1.0; t > 1e-4; t *= 0.5) {
    double nt;
    for (ro_int i = 0; i < w->n; i++) w->xt[i] = x[i] + t * w->dx[i];
    if (residual(m, s, w->xt, g, w->ft, NULL, &nt) == 0 && nt < nrm) {
      memcpy(x, w->xt, sizeof(double) * (size_t)w->n);
      return nt;
    }
  }
  return -1.0;
}

static ro_status newton(const ro_model *m, double s, const double *g, double *x, double tol,
                        int maxit, newton_ws *w, klu_common *cm, ro_error *err)
{
  ro_csc *J = w->J;
  klu_symbolic *sym = klu_analyze(w->n, J->p, J->i, cm);
  klu_numeric *num = NULL;
  ro_status st = sym ? RO_ERR_NUMERIC : RO_ERR_NOMEM;
  double nrm;
  residual(m, s, x, g, w->f, w->fx, &nrm);
  for (int it = 0; sym && it < maxit && isfinite(nrm); it++) {
    for (ro_int c = 0; c < w->n; c++)
      for (ro_int k = J->p[c]; k < J->p[c + 1]; k++) J->x[k] = w->fx[J->i[k] + w->n * c];
    if (num) klu_free_numeric(&num, cm);
    num = klu_factor(J->p, J->i, J->x, sym, cm);
    if (!num) break;
    for (ro_int i = 0; i < w->n; i++) w->dx[i] = -w->f[i];
    klu_solve(sym, num, w->n, 1, w->dx, cm);
    double step = scaled_norm(m, w->dx);
    nrm = line_search(m, s, g, w, x, nrm);
    if (nrm < 0) break;
    if (step < tol) {
      st = RO_OK;
      break;
    }
    residual(m, s, x, g, w->f, w->fx, &nrm);
  }
  if (num) klu_free_numeric(&num, cm);
  if (sym) klu_free_symbolic(&sym, cm);
  if (st != RO_OK)
    ro_error_set(err, st, "%s: no equilibrium found by Newton's method (tolerance %g)",
                 m->name, tol);
  return st;
}

ro_status ro_model_equilibrium(const ro_model *m, double s, const double *g, double *x,
                               double tol, int maxit, ro_error *err)
{
  newton_ws w;
  klu_common cm;
  ro_status st = ws_alloc(m, &w);
  if (st != RO_OK) {
    ws_free(&w);
    return ro_error_set(err, st, "%s: out of memory", m->name);
  }
  klu_defaults(&cm);
  st = newton(m, s, g, x, tol, maxit, &w, &cm, err);
  ws_free(&w);
  return st;
}
