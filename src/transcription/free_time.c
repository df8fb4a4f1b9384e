/* A free final time by time scaling (ocp.h, ro_ocp_free_time_create; docs/collocation.md
 * section 1.1).  With T = tf - t0 and t = t0 + tau T the problem in tau in [0, 1] has
 * the parameters p' = (p, tf) and
 *   f' = T f,  y'_k = y_k (k < ny),  y'_ny = T y_c          (c: the running cost),
 *   df'/d(x, u, p) = T df/d(x, u, p),   df'/dtf = f,
 *   dy'_ny/d(x, u, p) = T dy_c/d(x, u, p),   dy'_ny/dtf = y_c.
 * The Lagrangian wf^T f' + wy^T y' = T (wf^T f + w_c y_c) + sum_{k<ny} wy_k y_k, so its
 * Hessian over (x, u, p) is inner's with the weights (T wf, wy + T w_c e_c), the row
 * of tf holds the gradient of wf^T f + w_c y_c over (x, u, p), and (tf, tf) is zero
 * (f and y autonomous).  Patterns: dense; the Hessian a dense lower triangle. */
#include "railopt/ocp.h"
#include "railopt/alloc.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct ftime {
  ro_ocp *in;
  ro_int cost, nyo;            /* running-cost output (-1: none), outputs of the result */
  double t0;
  const char **p_names, **y_names;
  char cost_name[48];
  double *f, *y, *fx, *fu, *fp, *yx, *yu, *yp; /* inner's values at a point */
  double *wf, *wy, *Hin;       /* inner's weights and Hessian values */
  ro_int *hmap;                /* [nnz inner pat_hess] dense position of each entry */
} ftime;

static void ft_free(void *d)
{
  ftime *F = d;
  if (!F) return;
  ro_ocp_free(F->in);
  ro_free(F->p_names), ro_free(F->y_names), ro_free(F->f), ro_free(F->hmap);
  ro_free(F);
}

/* Position of (r, c), r >= c, in the dense lower triangle of order n, by columns. */
static ro_int lower_pos(ro_int n, ro_int r, ro_int c)
{
  return c * n - c * (c - 1) / 2 + (r - c);
}

/* Inner's values (always) and the Jacobians wanted, at the scaled time. */
static int inner_eval(ftime *F, double tau, int side, const double *x, const double *u,
                      const double *p, int jx, int ju, int jp)
{
  const ro_ocp *o = F->in;
  double T = p[o->np] - F->t0;
  int wu = ju && o->nu > 0, wp = jp && o->np > 0;
  return o->eval(o->data, F->t0 + tau * T, side, x, u, p, F->f, F->y, jx ? F->fx : NULL,
                 wu ? F->fu : NULL, wp ? F->fp : NULL, jx ? F->yx : NULL, wu ? F->yu : NULL,
                 wp ? F->yp : NULL);
}

/* dst[nyo x ncol] from src[ny x ncol]: the rows, then T times row `cost`. */
static void out_rows(const ftime *F, double *dst, const double *src, ro_int ncol, double T)
{
  const ro_int ny = F->in->ny, nyo = F->nyo;
  for (ro_int c = 0; c < ncol; c++) {
    memcpy(dst + nyo * c, src + ny * c, sizeof(double) * (size_t)ny);
    if (F->cost >= 0) dst[ny + nyo * c] = T * src[F->cost + ny * c];
  }
}

static void scaled(double *dst, const double *src, ro_int n, double T)
{
  for (ro_int k = 0; k < n; k++) dst[k] = T * src[k];
}

static void assemble_jac(const ftime *F, double T, double *fx, double *fu, double *fp,
                         double *yx, double *yu, double *yp)
{
  const ro_ocp *o = F->in;
  const ro_int nx = o->nx, nu = o->nu, np = o->np, ny = o->ny, nyo = F->nyo;
  if (fx) scaled(fx, F->fx, nx * nx, T);
  if (fu && nu) scaled(fu, F->fu, nx * nu, T);
  if (yx) out_rows(F, yx, F->yx, nx, T);
  if (yu && nu) out_rows(F, yu, F->yu, nu, T);
  if (fp) {
    scaled(fp, F->fp, nx * np, T);
    memcpy(fp + nx * np, F->f, sizeof(double) * (size_t)nx);
  }
  if (yp) {
    if (np) out_rows(F, yp, F->yp, np, T);
    memset(yp + nyo * np, 0, sizeof(double) * (size_t)ny);
    if (F->cost >= 0) yp[ny + nyo * np] = F->y[F->cost];
  }
}

static int ft_eval(void *d, double tau, int side, const double *x, const double *u,
                   const double *p, double *f, double *y, double *fx, double *fu, double *fp,
                   double *yx, double *yu, double *yp)
{
  ftime *F = d;
  const ro_ocp *o = F->in;
  double T = p[o->np] - F->t0;
  int r = inner_eval(F, tau, side, x, u, p, fx || yx, fu || yu, fp || yp);
  if (r) return r;
  if (f) scaled(f, F->f, o->nx, T);
  if (y) {
    memcpy(y, F->y, sizeof(double) * (size_t)o->ny);
    if (F->cost >= 0) y[o->ny] = T * F->y[F->cost];
  }
  assemble_jac(F, T, fx, fu, fp, yx, yu, yp);
  return 0;
}

/* Column c of V = (x, u, p) of the gradient of wf^T f + w_c y_c (Jacobians in F). */
static double tf_row(const ftime *F, const double *wf, double wc, ro_int c)
{
  const ro_ocp *o = F->in;
  const ro_int nx = o->nx, nu = o->nu, ny = o->ny;
  const double *Jf = F->fx, *Jy = F->yx;
  ro_int k = c;
  if (c >= nx + nu) Jf = F->fp, Jy = F->yp, k = c - nx - nu;
  else if (c >= nx) Jf = F->fu, Jy = F->yu, k = c - nx;
  double g = F->cost >= 0 ? wc * Jy[F->cost + ny * k] : 0.0;
  for (ro_int r = 0; r < nx; r++) g += wf[r] * Jf[r + nx * k];
  return g;
}

static int ft_hess(void *d, double tau, int side, const double *x, const double *u,
                   const double *p, const double *wf, const double *wy, int with_p, double *H)
{
  ftime *F = d;
  const ro_ocp *o = F->in;
  const ro_int nv = o->nx + o->nu + o->np, nvo = nv + 1;
  double T = p[o->np] - F->t0, wc = F->cost >= 0 ? wy[o->ny] : 0.0;
  scaled(F->wf, wf, o->nx, T);
  memcpy(F->wy, wy, sizeof(double) * (size_t)o->ny);
  if (F->cost >= 0) F->wy[F->cost] += T * wc;
  int r = o->hess(o->data, F->t0 + tau * T, side, x, u, p, F->wf, F->wy, with_p, F->Hin);
  if (r) return r;
  memset(H, 0, sizeof(double) * (size_t)(nvo * (nvo + 1) / 2));
  for (ro_int e = 0; e < o->pat_hess->p[nv]; e++) H[F->hmap[e]] = F->Hin[e];
  if (!with_p) return 0; /* the row of tf is a parameter row: not read */
  r = inner_eval(F, tau, side, x, u, p, 1, 1, 1);
  if (r) return r;
  for (ro_int c = 0; c < nv; c++) H[lower_pos(nvo, nv, c)] = tf_row(F, wf, wc, c);
  return 0;
}

static ro_status ft_limits(const ro_ocp *in, ro_int cost, double tf_lo, double tf_hi,
                           double tf_scale, ro_error *err)
{
  if (!in || !in->eval) return ro_error_set(err, RO_ERR_INPUT, "free time: no problem");
  if (in->nbreak > 0 || in->s_rest > in->s0 || in->terminal)
    return ro_error_set(err, RO_ERR_INPUT, "free time: %s has %s (allowed: none; give the "
                        "free-time OCP its terminal cost)", in->name ? in->name : "the problem",
                        in->terminal ? "a terminal cost" : "breakpoints or a rest piece");
  if (cost < -1 || cost >= in->ny)
    return ro_error_set(err, RO_ERR_INPUT, "free time: running-cost output %d (allowed -1 .. %d)",
                        cost, in->ny - 1);
  if (!(tf_lo > in->s0 && tf_hi > tf_lo && tf_scale > 0 && isfinite(tf_lo)))
    return ro_error_set(err, RO_ERR_INPUT, "free time: tf bounds [%g, %g], scale %g (allowed: "
                        "t0 = %g < tf_lo < tf_hi, scale > 0)", tf_lo, tf_hi, tf_scale, in->s0);
  return RO_OK;
}

/* Scratch, names and the Hessian map. */
static ro_status ft_alloc(ftime *F)
{
  const ro_ocp *o = F->in;
  const ro_int nx = o->nx, nu = o->nu, np = o->np, ny = o->ny, nv = nx + nu + np;
  size_t n = (size_t)(2 * (nx + ny) + (nx + ny) * nv + nv * (nv + 1) / 2 + 1);
  F->f = ro_calloc(n, sizeof(double));
  F->p_names = ro_calloc((size_t)np + 1, sizeof(char *));
  F->y_names = ro_calloc((size_t)ny + 1, sizeof(char *));
  F->hmap = ro_calloc((size_t)(nv * (nv + 1) / 2) + 1, sizeof(ro_int));
  if (!F->f || !F->p_names || !F->y_names || !F->hmap) return RO_ERR_NOMEM;
  double *w = F->f + nx;
  F->y = w, w += ny;
  F->fx = w, w += nx * nx;
  F->fu = w, w += nx * nu;
  F->fp = w, w += nx * np;
  F->yx = w, w += ny * nx;
  F->yu = w, w += ny * nu;
  F->yp = w, w += ny * np;
  F->wf = w, w += nx;
  F->wy = w, w += ny;
  F->Hin = w;
  for (ro_int k = 0; k < np; k++) F->p_names[k] = o->p_names ? o->p_names[k] : "p";
  F->p_names[np] = "tf";
  for (ro_int k = 0; k < ny; k++) F->y_names[k] = o->y_names ? o->y_names[k] : "y";
  if (F->cost >= 0) {
    snprintf(F->cost_name, sizeof F->cost_name, "dt*%s", F->y_names[F->cost]);
    F->y_names[ny] = F->cost_name;
  }
  return RO_OK;
}

static void copy(double *dst, const double *src, ro_int n)
{
  if (n > 0) memcpy(dst, src, sizeof(double) * (size_t)n);
}

/* Bounds, scales, endpoint rows and names of the result from inner. */
static void ft_fill(ro_ocp *r, const ftime *F, double tf_lo, double tf_hi, double tf_scale)
{
  const ro_ocp *o = F->in;
  const ro_int nx = o->nx, nu = o->nu, np = o->np, ny = o->ny;
  r->name = o->name;
  r->s0 = 0.0, r->s1 = 1.0;
  r->x_names = o->x_names, r->u_names = o->u_names;
  r->p_names = F->p_names, r->y_names = F->y_names;
  copy(r->x_lo, o->x_lo, nx), copy(r->x_hi, o->x_hi, nx);
  copy(r->u_lo, o->u_lo, nu), copy(r->u_hi, o->u_hi, nu);
  copy(r->p_lo, o->p_lo, np), copy(r->p_hi, o->p_hi, np);
  r->p_lo[np] = tf_lo, r->p_hi[np] = tf_hi;
  copy(r->y_lo, o->y_lo, ny), copy(r->y_hi, o->y_hi, ny);
  copy(r->x0_lo, o->x0_lo, nx), copy(r->x0_hi, o->x0_hi, nx);
  copy(r->x1_lo, o->x1_lo, nx), copy(r->x1_hi, o->x1_hi, nx);
  copy(r->E0, o->E0, o->nlinend * nx), copy(r->E1, o->E1, o->nlinend * nx);
  copy(r->e_lo, o->e_lo, o->nlinend), copy(r->e_hi, o->e_hi, o->nlinend);
  copy(r->x_scale, o->x_scale, nx), copy(r->u_scale, o->u_scale, nu);
  copy(r->p_scale, o->p_scale, np), copy(r->y_scale, o->y_scale, ny);
  r->p_scale[np] = tf_scale;
  if (F->cost >= 0) r->y_scale[ny] = tf_scale * o->y_scale[F->cost];
  if (ny > 0) memcpy(r->linear_p, o->linear_p, (size_t)ny);
  r->p_step = o->p_step;
  r->hess_by_differences = o->hess_by_differences;
}

/* The dense lower Hessian pattern and the map of inner's entries into it. */
static ro_status ft_hess_setup(ro_ocp *r, ftime *F)
{
  const ro_ocp *o = F->in;
  const ro_int nv = o->nx + o->nu + o->np, nvo = nv + 1;
  if (!o->hess || !o->pat_hess) return RO_OK;
  unsigned char *mask = ro_malloc((size_t)(nvo * nvo));
  if (!mask) return RO_ERR_NOMEM;
  for (ro_int c = 0; c < nvo; c++)
    for (ro_int i = 0; i < nvo; i++) mask[i + nvo * c] = i >= c;
  r->pat_hess = ro_csc_from_mask(nvo, nvo, mask);
  ro_free(mask);
  if (!r->pat_hess) return RO_ERR_NOMEM;
  for (ro_int c = 0; c < nv; c++)
    for (ro_int e = o->pat_hess->p[c]; e < o->pat_hess->p[c + 1]; e++)
      F->hmap[e] = lower_pos(nvo, o->pat_hess->i[e], c);
  r->hess = ft_hess;
  return RO_OK;
}

ro_status ro_ocp_free_time_create(ro_ocp *inner, ro_int cost, double tf_lo, double tf_hi,
                                  double tf_scale, ro_ocp **out, ro_error *err)
{
  *out = NULL;
  ro_status st = ft_limits(inner, cost, tf_lo, tf_hi, tf_scale, err);
  if (st != RO_OK) {
    ro_ocp_free(inner);
    return st;
  }
  ftime *F = ro_calloc(1, sizeof *F);
  ro_ocp *r = NULL;
  if (F) F->in = inner, F->cost = cost, F->nyo = inner->ny + (cost >= 0), F->t0 = inner->s0;
  else ro_ocp_free(inner);
  st = F ? ft_alloc(F) : RO_ERR_NOMEM;
  if (st == RO_OK) r = ro_ocp_alloc(inner->nx, inner->nu, inner->np + 1, F->nyo, inner->nlinend);
  if (st == RO_OK && !r) st = RO_ERR_NOMEM;
  if (st == RO_OK) {
    r->data = F, r->destroy = ft_free, r->eval = ft_eval;
    ft_fill(r, F, tf_lo, tf_hi, tf_scale);
    st = ft_hess_setup(r, F);
  }
  if (st != RO_OK) {
    if (r) ro_ocp_free(r); /* frees F and inner through destroy */
    else ft_free(F);
    return ro_error_set(err, RO_ERR_NOMEM, "free time: out of memory");
  }
  *out = r;
  return RO_OK;
}
