/* Second derivatives of a model by central differences of its analytic Jacobians
 * (model.h, ro_model_hess_diff; docs/collocation.md section 7.3): for models without a
 * second-order callback, and to check one.
 *
 * The gradient of L = wf^T f + wy^T y in v = (x, g) is J^T w, contracted over the
 * model's declared Jacobian patterns; column k of the Hessian is its central difference
 * in v_k, and the result is symmetrised into the dense lower triangle. */
#include "railopt/model.h"
#include "railopt/alloc.h"
#include "railopt/geometry.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* Typical magnitudes of the geometry samples (enum ro_gsample) as a model receives them
 * relative to the frame at s (model.h): k ~ 1/R, k' ~ 1/(R l0), Psi ~ k a, Y ~ the
 * wheelset offsets (their state scale), phi_t ~ H/(2 b0), ... (docs 7.3). */
static const double gscale[RO_GS_N] = {2e-3, 1e-5, 1e-7, 1e-2, 5e-2, 0.1, 1e-3, 1e-5};

struct ro_model_hdiff {
  const ro_model *m;
  ro_csc *pat;             /* dense lower triangle over nv */
  ro_int nv;
  double *v;               /* [nv] the perturbed point: x, then g */
  double *fx, *fg, *yx, *yg;
  double *gp, *gm;         /* [nv] gradients at v_k + h, v_k - h */
  double *D;               /* [nv * nv] difference quotients, column-major */
};

ro_csc *ro_model_hess_dense_pattern(ro_int nv)
{
  ro_csc *P = ro_csc_alloc(nv, nv, nv * (nv + 1) / 2, 0);
  if (!P) return NULL;
  ro_int e = 0;
  for (ro_int j = 0; j < nv; j++) {
    P->p[j] = e;
    for (ro_int i = j; i < nv; i++) P->i[e++] = i;
  }
  P->p[nv] = e;
  return P;
}

void ro_model_hdiff_free(ro_model_hdiff *w)
{
  if (!w) return;
  ro_csc_free(w->pat);
  ro_free(w->v);
  ro_free(w);
}

ro_status ro_model_hdiff_create(const ro_model *m, ro_model_hdiff **out, ro_error *err)
{
  *out = NULL;
  ro_model_hdiff *w = ro_calloc(1, sizeof *w);
  ro_int nx = m->nx, ng = m->ng, ny = m->ny, nv = nx + ng;
  if (w) {
    w->m = m, w->nv = nv;
    w->pat = ro_model_hess_dense_pattern(nv);
    w->v = ro_malloc(sizeof(double) * (size_t)(nv * (3 + nv) + (nx + ny) * nv + 1));
  }
  if (!w || !w->pat || !w->v) {
    ro_model_hdiff_free(w);
    return ro_error_set(err, RO_ERR_NOMEM, "%s: out of memory (Hessian differences)", m->name);
  }
  w->fx = w->v + nv;
  w->fg = w->fx + nx * nx;
  w->yx = w->fg + nx * ng;
  w->yg = w->yx + ny * nx;
  w->gp = w->yg + ny * ng;
  w->gm = w->gp + nv;
  w->D = w->gm + nv;
  *out = w;
  return RO_OK;
}

const ro_csc *ro_model_hdiff_pattern(const ro_model_hdiff *w) { return w->pat; }

/* out[c] += sum_r J[r + m c] w[r] over the entries of the m x n pattern P. */
static void contract(const ro_csc *P, const double *J, const double *w, double *out)
{
  for (ro_int c = 0; c < P->n; c++) {
    double s = 0.0;
    for (ro_int e = P->p[c]; e < P->p[c + 1]; e++) s += J[P->i[e] + P->m * c] * w[P->i[e]];
    out[c] += s;
  }
}

/* Gradient J^T (wf, wy) of L at the workspace's point into out[nv]. */
static int grad(ro_model_hdiff *w, double s, const double *wf, const double *wy, double *out)
{
  const ro_model *m = w->m;
  const double *x = w->v, *g = w->v + m->nx;
  int r = m->eval(m->data, s, x, g, NULL, NULL, wf ? w->fx : NULL, wf ? w->fg : NULL,
                  wy ? w->yx : NULL, wy ? w->yg : NULL);
  if (r) return r;
  memset(out, 0, sizeof(double) * (size_t)w->nv);
  if (wf) contract(m->pat_fx, w->fx, wf, out), contract(m->pat_fg, w->fg, wf, out + m->nx);
  if (wy) contract(m->pat_yx, w->yx, wy, out), contract(m->pat_yg, w->yg, wy, out + m->nx);
  return 0;
}

/* Step of v_k: cbrt(eps) max(|v_k|, scale_k), rounded so that v_k + h - v_k = h. */
static double step(const ro_model_hdiff *w, ro_int k, double vk)
{
  const ro_model *m = w->m;
  double sc = k < m->nx ? m->state_scale[k] : gscale[(k - m->nx) % RO_GS_N];
  volatile double t = vk + cbrt(DBL_EPSILON) * fmax(fabs(vk), sc);
  return t - vk;
}

int ro_model_hess_diff(void *work, double s, const double *x, const double *g,
                       const double *wf, const double *wy, double *H)
{
  ro_model_hdiff *w = work;
  const ro_int nv = w->nv, nx = w->m->nx;
  memcpy(w->v, x, sizeof(double) * (size_t)nx);
  memcpy(w->v + nx, g, sizeof(double) * (size_t)(nv - nx));
  for (ro_int k = 0; k < nv; k++) {
    double vk = w->v[k], h = step(w, k, vk);
    int r;
    w->v[k] = vk + h;
    if ((r = grad(w, s, wf, wy, w->gp))) return r;
    w->v[k] = vk - h;
    if ((r = grad(w, s, wf, wy, w->gm))) return r;
    w->v[k] = vk;
    for (ro_int i = 0; i < nv; i++) w->D[i + nv * k] = (w->gp[i] - w->gm[i]) / (2.0 * h);
  }
  ro_int e = 0; /* lower triangle, column by column, symmetrised */
  for (ro_int j = 0; j < nv; j++)
    for (ro_int i = j; i < nv; i++) H[e++] = 0.5 * (w->D[i + nv * j] + w->D[j + nv * i]);
  return 0;
}
