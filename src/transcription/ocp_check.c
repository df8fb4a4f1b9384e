/* Derivative check of an OCP at one point (ocp.h, ro_ocp_check_point): the point seen
 * as a small NLP in the offsets d = V - V0 of V = (x, u, p), with constraints (f, y)
 * and multipliers (wf, wy), handed to the NLP checker (nlp.h).  Its Hessian of the
 * Lagrangian is then exactly the OCP's hess, and its Jacobian the OCP's. */
#include "railopt/ocp.h"
#include "railopt/alloc.h"

#include <string.h>

typedef struct pnlp {
  const ro_ocp *o;
  double s;
  int side;
  ro_int nv;
  const ro_csc *blk[6];   /* fx, fu, fp, yx, yu, yp patterns */
  ro_int roff[6], coff[6];
  double *J[6];           /* their dense values */
  double *V0, *V, *f, *y, *typ;
} pnlp;

/* V = V0 + d, evaluated with (jac) or without Jacobians. */
static int at(pnlp *P, const double *d, int jac)
{
  const ro_ocp *o = P->o;
  for (ro_int k = 0; k < P->nv; k++) P->V[k] = P->V0[k] + d[k];
  const double *x = P->V, *u = o->nu ? P->V + o->nx : NULL, *p = P->V + o->nx + o->nu;
  double **J = P->J;
  return o->eval(o->data, P->s, P->side, x, u, p, P->f, P->y, jac ? J[0] : NULL,
                 jac && o->nu ? J[1] : NULL, jac ? J[2] : NULL, jac ? J[3] : NULL,
                 jac && o->nu ? J[4] : NULL, jac ? J[5] : NULL);
}

static int f_cb(void *d, const double *x, int new_x, double *f)
{
  (void)d, (void)x, (void)new_x;
  *f = 0.0;
  return 0;
}

static int grad_cb(void *d, const double *x, int new_x, double *g)
{
  pnlp *P = d;
  (void)x, (void)new_x;
  memset(g, 0, sizeof(double) * (size_t)P->nv);
  return 0;
}

static int g_cb(void *d, const double *x, int new_x, double *g)
{
  pnlp *P = d;
  (void)new_x;
  if (at(P, x, 0)) return 1;
  memcpy(g, P->f, sizeof(double) * (size_t)P->o->nx);
  memcpy(g + P->o->nx, P->y, sizeof(double) * (size_t)P->o->ny);
  return 0;
}

/* Triplets of the six Jacobian blocks, or their values when val != NULL. */
static void jac_walk(const pnlp *P, ro_int *irow, ro_int *jcol, double *val)
{
  ro_int n = 0;
  for (int b = 0; b < 6; b++) {
    const ro_csc *A = P->blk[b];
    for (ro_int c = 0; c < A->n; c++)
      for (ro_int e = A->p[c]; e < A->p[c + 1]; e++, n++) {
        if (val) val[n] = P->J[b][A->i[e] + A->m * c];
        else irow[n] = P->roff[b] + A->i[e], jcol[n] = P->coff[b] + c;
      }
  }
}

static int jacs_cb(void *d, ro_int *irow, ro_int *jcol)
{
  jac_walk(d, irow, jcol, NULL);
  return 0;
}

static int jac_cb(void *d, const double *x, int new_x, double *val)
{
  pnlp *P = d;
  (void)new_x;
  if (at(P, x, 1)) return 1;
  jac_walk(P, NULL, NULL, val);
  return 0;
}

static int hesss_cb(void *d, ro_int *irow, ro_int *jcol)
{
  const ro_csc *H = ((pnlp *)d)->o->pat_hess;
  for (ro_int c = 0; c < H->n; c++)
    for (ro_int e = H->p[c]; e < H->p[c + 1]; e++) irow[e] = H->i[e], jcol[e] = c;
  return 0;
}

static int hess_cb(void *d, const double *x, int new_x, double obj_factor,
                   const double *lam, int new_lambda, double *val)
{
  pnlp *P = d;
  const ro_ocp *o = P->o;
  (void)new_x, (void)obj_factor, (void)new_lambda;
  for (ro_int k = 0; k < P->nv; k++) P->V[k] = P->V0[k] + x[k];
  return o->hess(o->data, P->s, P->side, P->V, o->nu ? P->V + o->nx : NULL,
                 P->V + o->nx + o->nu, lam, lam + o->nx, 1, val);
}

/* Steps of the checker: 1 / (typical magnitude) as the NLP's variable scaling.  For p
 * that is p_scale, not the smaller p_step of the transcription's Hessian differences:
 * the extrapolated differences are accurate to O(h^4), and steps of cbrt(eps) p_step
 * lose digits to the cancellation in the design OCP's relative samples (docs 7.6). */
static int scaling_cb(void *d, double *obj, double *xs, double *gs)
{
  pnlp *P = d;
  *obj = 1.0;
  for (ro_int k = 0; k < P->nv; k++) xs[k] = 1.0 / P->typ[k];
  for (ro_int k = 0; k < P->o->nx + P->o->ny; k++) gs[k] = 1.0;
  return 0;
}

static void set_blocks(pnlp *P, double *w)
{
  const ro_ocp *o = P->o;
  const ro_csc *b[6] = {o->pat_fx, o->pat_fu, o->pat_fp, o->pat_yx, o->pat_yu, o->pat_yp};
  ro_int ro[6] = {0, 0, 0, o->nx, o->nx, o->nx}, co[6] = {0, o->nx, o->nx + o->nu};
  co[3] = co[0], co[4] = co[1], co[5] = co[2];
  for (int k = 0; k < 6; k++) {
    P->blk[k] = b[k], P->roff[k] = ro[k], P->coff[k] = co[k];
    P->J[k] = w, w += b[k]->m * b[k]->n;
  }
  P->V0 = w, P->V = w + P->nv, P->typ = w + 2 * P->nv;
  P->f = w + 3 * P->nv, P->y = P->f + o->nx;
}

static void typical(pnlp *P)
{
  const ro_ocp *o = P->o;
  for (ro_int k = 0; k < o->nx; k++) P->typ[k] = o->x_scale[k];
  for (ro_int k = 0; k < o->nu; k++) P->typ[o->nx + k] = o->u_scale[k];
  for (ro_int k = 0; k < o->np; k++) P->typ[o->nx + o->nu + k] = o->p_scale[k];
}

static ro_nlp point_nlp(pnlp *P)
{
  ro_nlp n;
  memset(&n, 0, sizeof n);
  n.n = P->nv, n.m = P->o->nx + P->o->ny;
  for (int b = 0; b < 6; b++) n.nnz_jac += P->blk[b]->p[P->blk[b]->n];
  n.eval_f = f_cb, n.eval_grad_f = grad_cb, n.eval_g = g_cb;
  n.jac_structure = jacs_cb, n.eval_jac = jac_cb, n.scaling = scaling_cb;
  if (P->o->hess && P->o->pat_hess) {
    n.nnz_hess = P->o->pat_hess->p[P->nv];
    n.hess_structure = hesss_cb, n.eval_hess = hess_cb;
  }
  n.data = P;
  return n;
}

ro_status ro_ocp_check_point(const ro_ocp *o, double s, int side, const double *V,
                             const double *wf, const double *wy, double atol,
                             double hess_row_rel, ro_deriv_check *chk, ro_error *err)
{
  pnlp P = {.o = o, .s = s, .side = side, .nv = o->nx + o->nu + o->np};
  size_t n = (size_t)((o->nx + o->ny) * (P.nv + 2) + 4 * P.nv + 1);
  double *w = ro_calloc(n, sizeof(double));
  if (!w) return ro_error_set(err, RO_ERR_NOMEM, "OCP check: out of memory");
  set_blocks(&P, w);
  typical(&P);
  memcpy(P.V0, V, sizeof(double) * (size_t)P.nv);
  ro_nlp nlp = point_nlp(&P);
  double *lam = P.y + o->ny, *d0 = lam + o->nx + o->ny; /* d0 = 0: at V */
  memcpy(lam, wf, sizeof(double) * (size_t)o->nx);
  memcpy(lam + o->nx, wy, sizeof(double) * (size_t)o->ny);
  ro_status st = ro_nlp_check_derivatives_tol(&nlp, d0, lam, atol, hess_row_rel, chk, err);
  ro_free(w);
  return st;
}
