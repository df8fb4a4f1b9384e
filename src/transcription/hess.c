/* Hessian of the Lagrangian of a transcription, point by point (docs/collocation.md
 * section 7).
 *
 * At every evaluation point the Lagrangian contributes wf^T f + wy^T y, with weights wf
 * collected from the defect multipliers and wy from the path, slack and objective terms.
 * Its Hessian over the point's variables V = (x, u, p) comes either from the OCP's
 * second-order callback (values in the order of its pat_hess, placed by hp.ocp_pos) or
 * from differences: the columns are central (forward) differences of the gradient
 * J^T (wf, wy), then symmetrised, with error O(h^2), h = eps^(1/3) max(|v|, scale):
 * about 1e-10 relative.  Either way the point fills its entries of c->hp, which are
 * scattered in the order of pattern.c, the p x p ones summed into one shared block. */
#include "colloc_impl.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* Collect the Lagrangian weights of every point. */
static void collect_weights(ro_colloc *c, const double *v, double obj_factor,
                            const double *lam)
{
  const ro_ocp *o = c->ocp;
  const scheme_table *t = c->sch;
  memset(c->wf, 0, sizeof(double) * (size_t)(c->npt * o->nx));
  memset(c->wy, 0, sizeof(double) * (size_t)(c->npt * o->ny));
  for (ro_int k = 0; k < c->nint; k++) {
    const cinterval *I = &c->iv[k];
    for (int r = 0; r < t->ndef; r++)
      for (int j = 0; j < t->npts; j++) {
        if (t->beta[r][j] == 0.0 || I->pt[j] < 0) continue;
        double hb = I->h * t->beta[r][j], *w = c->wf + I->pt[j] * o->nx;
        const double *l = lam + I->row + r * o->nx;
        for (ro_int i = 0; i < o->nx; i++) w[i] += hb * l[i];
      }
  }
  for (ro_int r = 0; r < c->n_path_rows; r++)
    c->wy[c->path_pt[r] * o->ny + c->path_out[r]] += lam[c->row_path + r];
  ro_colloc_obj_weights(c, obj_factor, lam); /* objective rows and terms (obj_hess.c) */
  for (ro_int q = 0; q < c->npt; q++)
    for (ro_int k = 0; k < o->ny; k++)
      if (o->linear_p[k]) c->wy[q * o->ny + k] = 0.0;
  (void)v;
}

/* Gradient of wf^T f + wy^T y over V = (x, u, p) from the Jacobians in B; the p part
 * only when with_p. */
static void lag_grad(const ro_colloc *c, const cbuf *B, const double *wf, const double *wy,
                     int with_p, double *g)
{
  const ro_ocp *o = c->ocp;
  const ro_int nx = o->nx, nu = o->nu, ny = o->ny;
  for (ro_int col = 0; col < nx; col++) {
    double s = 0.0;
    for (ro_int r = 0; r < nx; r++) s += B->fx[r + nx * col] * wf[r];
    for (ro_int k = 0; k < ny; k++) if (wy[k] != 0.0) s += B->yx[k + ny * col] * wy[k];
    g[col] = s;
  }
  for (ro_int col = 0; col < nu; col++) {
    double s = 0.0;
    for (ro_int r = 0; r < nx; r++) s += B->fu[r + nx * col] * wf[r];
    for (ro_int k = 0; k < ny; k++) if (wy[k] != 0.0) s += B->yu[k + ny * col] * wy[k];
    g[nx + col] = s;
  }
  for (ro_int col = 0; with_p && col < o->np; col++) {
    double s = 0.0;
    for (ro_int r = 0; r < nx; r++) s += B->fp[r + nx * col] * wf[r];
    for (ro_int k = 0; k < ny; k++) if (wy[k] != 0.0) s += B->yp[k + ny * col] * wy[k];
    g[nx + nu + col] = s;
  }
}

/* Scratch layout inside c->hwork. */
typedef struct hscratch {
  double *xu, *p;     /* perturbed point */
  double *gp, *gm;    /* gradients at +h, -h */
  double *H;          /* nv x nv dense, column-major (differences) */
  double *L;          /* [hp.n] the point's entries */
  double *Hv;         /* [nnz pat_hess] the OCP's values */
  cbuf B;             /* Jacobians at the perturbed point */
} hscratch;

size_t ro_colloc_hess_scratch(const ro_ocp *o)
{
  size_t nv = (size_t)(o->nx + o->nu + o->np);
  return 3 * nv + nv * nv + nv * (nv + 1) / 2 + (o->pat_hess ? (size_t)o->pat_hess->p[nv] : 0);
}

static hscratch scratch(const ro_colloc *c)
{
  const ro_ocp *o = c->ocp;
  ro_int nv = o->nx + o->nu + o->np;
  hscratch s;
  double *w = c->hwork;
  s.xu = w, w += o->nx + o->nu;
  s.p = w, w += o->np;
  s.gp = w, w += nv;
  s.gm = w, w += nv;
  s.H = w, w += nv * nv;
  s.L = w, w += nv * (nv + 1) / 2;
  s.Hv = w, w += o->pat_hess ? o->pat_hess->p[nv] : 0;
  s.B.f = w, w += o->nx;
  s.B.y = w, w += o->ny;
  s.B.fx = w, w += o->nx * o->nx;
  s.B.fu = w, w += o->nx * o->nu;
  s.B.fp = w, w += o->nx * o->np;
  s.B.yx = w, w += o->ny * o->nx;
  s.B.yu = w, w += o->ny * o->nu;
  s.B.yp = w;
  return s;
}

/* Lagrangian gradient at the perturbed point (xu, p) of point q into g: the OCP's own
 * contraction when it has one, else from its Jacobians into S->B. */
static int grad_at(const ro_colloc *c, ro_int q, hscratch *S, const double *wf,
                   const double *wy, int with_p, double *g);

/* Jacobians at the point (xu, p) of point q into S->B; those in p only when with_p. */
static int jac_at(const ro_colloc *c, ro_int q, hscratch *S, int with_p)
{
  const ro_ocp *o = c->ocp;
  const cpoint *P = &c->pt[q];
  return o->eval(o->data, P->s, P->side, S->xu, o->nu ? S->xu + o->nx : NULL, S->p, S->B.f,
                 S->B.y, S->B.fx, o->nu ? S->B.fu : NULL, with_p ? S->B.fp : NULL, S->B.yx,
                 o->nu ? S->B.yu : NULL, with_p ? S->B.yp : NULL);
}

static int grad_at(const ro_colloc *c, ro_int q, hscratch *S, const double *wf,
                   const double *wy, int with_p, double *g)
{
  const ro_ocp *o = c->ocp;
  const cpoint *P = &c->pt[q];
  if (o->lag_grad)
    return o->lag_grad(o->data, P->s, P->side, S->xu, o->nu ? S->xu + o->nx : NULL, S->p, wf,
                       wy, g, o->nu ? g + o->nx : NULL, with_p ? g + o->nx + o->nu : NULL);
  if (jac_at(c, q, S, with_p)) return 1;
  lag_grad(c, &S->B, wf, wy, with_p, g);
  return 0;
}

static double fd_step(double x, double scale, int central)
{
  double h = (central ? cbrt(DBL_EPSILON) : sqrt(DBL_EPSILON)) * fmax(fabs(x), scale);
  volatile double t = x + h;
  return t - x;
}

/* Dense Hessian block of point q into S->H (nv x nv), unsymmetrised.  Parameters are
 * stepped by cbrt(eps) p_step (the design OCP's coefficients act on the vehicle through
 * offsets of tens of metres per unit, so their steps must be far below their size). */
static int point_hessian(const ro_colloc *c, const double *v, ro_int q, hscratch *S,
                         ro_int *nv_out)
{
  const ro_ocp *o = c->ocp;
  const cpoint *P = &c->pt[q];
  const ro_int nxu = o->nx + o->nu, nv = nxu + (P->pact ? o->np : 0);
  const double *wf = c->wf + q * o->nx, *wy = c->wy + q * o->ny;
  memcpy(S->xu, v + P->xv, sizeof(double) * (size_t)o->nx);
  if (o->nu) memcpy(S->xu + o->nx, v + P->uv, sizeof(double) * (size_t)o->nu);
  memcpy(S->p, v, sizeof(double) * (size_t)o->np);
  if (!c->hess_central && grad_at(c, q, S, wf, wy, P->pact, S->gm)) return 1; /* base */
  for (ro_int k = 0; k < nv; k++) {
    double *z = k < nxu ? &S->xu[k] : &S->p[k - nxu];
    int is_p = k >= nxu, with_p = P->pact;
    double sc = k < o->nx ? o->x_scale[k] : k < nxu ? o->u_scale[k - o->nx] : o->p_scale[k - nxu];
    double z0 = *z, h = is_p && o->p_step > 0 ? fd_step(0.0, o->p_step, c->hess_central)
                                              : fd_step(z0, sc, c->hess_central);
    ro_int nrow = nv;
    *z = z0 + h;
    if (grad_at(c, q, S, wf, wy, with_p, S->gp)) return 1;
    if (c->hess_central) {
      *z = z0 - h;
      if (grad_at(c, q, S, wf, wy, with_p, S->gm)) return 1;
    }
    *z = z0;
    double den = c->hess_central ? 2.0 * h : h;
    for (ro_int i = 0; i < nrow; i++) S->H[i + nv * k] = (S->gp[i] - S->gm[i]) / den;
  }
  *nv_out = nv;
  return 0;
}

/* d y_k / d V_i at point buffer B. */
static double out_grad(const ro_ocp *o, const cbuf *B, ro_int k, ro_int i)
{
  ro_int nxu = o->nx + o->nu;
  if (i < o->nx) return B->yx[k + o->ny * i];
  return i < nxu ? B->yu[k + o->ny * (i - o->nx)] : B->yp[k + o->ny * (i - nxu)];
}

/* Gauss-Newton part 2 w_t W y_V y_V^T of the mean-square terms at point q (a = 2 W
 * times the objective factor) into the point's entries L. */
static void add_gauss_newton(const ro_colloc *c, ro_int q, double a, double *L)
{
  const hpat *hp = &c->hp;
  const cbuf *B = &c->buf[q];
  for (int term = 0; term < c->nterm; term++) {
    ro_int k = c->tout[term];
    for (ro_int t = hp->gn_start[term]; t < hp->gn_start[term + 1]; t++)
      L[hp->gn_pos[t]] += a * c->tfac[term] * c->tl[term] * out_grad(c->ocp, B, k, hp->gn_row[t]) *
                          out_grad(c->ocp, B, k, hp->gn_col[t]);
  }
}

static int has_weight(const ro_colloc *c, ro_int q)
{
  const ro_ocp *o = c->ocp;
  for (ro_int i = 0; i < o->nx; i++) if (c->wf[q * o->nx + i] != 0.0) return 1;
  for (ro_int k = 0; k < o->ny; k++) if (c->wy[q * o->ny + k] != 0.0) return 1;
  return 0;
}

/* Point q's entries by differences of the Jacobian, symmetrised. */
static int diff_values(const ro_colloc *c, const double *v, ro_int q, hscratch *S)
{
  ro_int nv;
  if (point_hessian(c, v, q, S, &nv)) return 1;
  for (ro_int e = 0; e < c->hp.n; e++) {
    ro_int i = c->hp.row[e], j = c->hp.col[e];
    if (i < nv) S->L[e] = 0.5 * (S->H[i + nv * j] + S->H[j + nv * i]);
  }
  return 0;
}

/* Point q's entries from the OCP's second-order callback (only its (x, u) entries are
 * meaningful where p is inactive; the others are not scattered). */
static int ocp_values(const ro_colloc *c, const double *v, ro_int q, hscratch *S)
{
  const ro_ocp *o = c->ocp;
  const cpoint *P = &c->pt[q];
  int r = o->hess(o->data, P->s, P->side, v + P->xv, o->nu ? v + P->uv : NULL, v,
                  c->wf + q * o->nx, c->wy + q * o->ny, P->pact, S->Hv);
  if (r) return r;
  for (ro_int k = 0; k < o->pat_hess->p[c->hp.nv]; k++) S->L[c->hp.ocp_pos[k]] += S->Hv[k];
  return 0;
}

static int point_values(const ro_colloc *c, const double *v, ro_int q, double obj_factor,
                        hscratch *S)
{
  const cpoint *P = &c->pt[q];
  (void)obj_factor; /* in the terms' factors c->tfac (obj_hess.c) */
  memset(S->L, 0, sizeof(double) * (size_t)c->hp.n);
  if (has_weight(c, q)) {
    int r = c->hess_ocp ? ocp_values(c, v, q, S) : diff_values(c, v, q, S);
    if (r) return r;
  }
  if (c->hp.ngn && P->w > 0) add_gauss_newton(c, q, 2.0 * P->w, S->L);
  return 0;
}

/* Point q's entries into the triplet values at *n, its p x p entries into pp. */
static void scatter(const ro_colloc *c, ro_int q, const double *L, double *val, ro_int *n,
                    double *pp)
{
  const hpat *hp = &c->hp;
  ro_int nxp = hp->n_xu + hp->n_xp;
  int pact = c->pt[q].pact;
  for (ro_int e = 0; e < (pact ? nxp : hp->n_xu); e++) val[(*n)++] = L[e];
  for (ro_int e = nxp; pact && e < hp->n; e++) pp[e - nxp] += L[e];
}

int ro_colloc_hesss_cb(void *d, ro_int *irow, ro_int *jcol)
{
  ro_colloc *c = d;
  memcpy(irow, c->hrow, sizeof(ro_int) * (size_t)c->nnz_hess);
  memcpy(jcol, c->hcol, sizeof(ro_int) * (size_t)c->nnz_hess);
  return 0;
}

int ro_colloc_hess_cb(void *d, const double *v, int new_x, double obj_factor,
                      const double *lam, int new_lambda, double *val)
{
  ro_colloc *c = d;
  (void)new_x, (void)new_lambda;
  if (ro_colloc_eval_points(c, v, 1)) return 1;
  collect_weights(c, v, obj_factor, lam);
  hscratch S = scratch(c);
  double *pp = val + c->hess_pp;
  memset(pp, 0, sizeof(double) * (size_t)(c->nnz_hess - c->hess_pp));
  ro_int n = 0;
  for (ro_int q = 0; q < c->npt; q++) {
    int r = point_values(c, v, q, obj_factor, &S);
    if (r) {
      c->eval_error = r;
      return 1;
    }
    scatter(c, q, S.L, val, &n, pp);
  }
  ro_colloc_obj_hess(c, v, obj_factor, val); /* the objective's own block (obj_hess.c) */
  ro_colloc_comp_hess(c, v, lam, val); /* the composite rows' (composite.c) */
  if (ro_colloc_term_hess(c, v, obj_factor, val)) return 1; /* terminal.c */
  return n == c->hess_pp ? 0 : -1;
}
