/* The comfort wrapper model (model.h, ro_model_comfort; docs/comfort.md section 9): any
 * model plus the filter states of EN 12299's processing (2nd-order Butterworth low-passes
 * of a_p and roll_rate_b), a first-order differentiator of a_b (the jerk of QF2) and,
 * optionally, the quadrature states of the p-norms of the soft P_CT.  The added
 * equations are linear in the inner outputs, so Jacobians and the exact Hessian come
 * from the inner model's (the Hessian with shifted output weights). */
#include "railopt/model.h"
#include "railopt/alloc.h"

#include <math.h>
#include <string.h>

#define RO_SQRT2 1.41421356237309504880

/* The added states (after the inner model's), docs/comfort.md section 9. */
enum { ZA, ZJ, ZR, ZRD, ZQ, IA, IJ, IR, NA_MAX };
/* The added outputs (after the inner model's). */
enum { OA, OJ, OR, OB, NO };
/* The inner outputs used: a_p, roll_rate_b, a_b. */
enum { UA, UR, UB, NU };

static const char *const aux_x[NA_MAX] = {"a_pf", "jerk_pf", "roll_f", "roll_f_dot",
                                          "a_b_lag", "pnorm_a", "pnorm_j", "pnorm_r"};
static const char *const aux_yn[NO] = {"a_pf", "jerk_pf", "roll_f", "jerk_b"};
static const char *const aux_u[NO] = {"m/s^2", "m/s^3", "rad/s", "m/s^3"};
static const char *const use[NU] = {"a_p", "roll_rate_b", "a_b"};

typedef struct cwrap {
  ro_model *in;                    /* owned */
  ro_comfort_settings set;
  ro_int na, nx, ny, ng;           /* added states; the wrapper's sizes */
  ro_int u[NU];                    /* inner output index of a_p, roll_rate_b, a_b */
  double wa, wr, iv;               /* 2 pi fc of both filters; 1 / v */
  const char **xn, **yn, **yu;
  double *xs;
  unsigned char *kind;
  ro_csc *fx, *fg, *yx, *yg, *hess;
  ro_int *hmap;                    /* [inner pat_hess entries] entry in the wrapper's */
  ro_int hdiag[3];                 /* entries (IA..IR's integrands) on the diagonal */
  double *f, *y, *yd, *fxi, *fgi, *yxi, *ygi, *wy, *H; /* scratch */
} cwrap;

static void cwrap_free(void *data)
{
  cwrap *w = data;
  if (!w) return;
  ro_model_free(w->in);
  ro_free(w->xn), ro_free(w->yn), ro_free(w->yu), ro_free(w->xs), ro_free(w->kind);
  ro_csc_free(w->fx), ro_csc_free(w->fg), ro_csc_free(w->yx), ro_csc_free(w->yg);
  ro_csc_free(w->hess), ro_free(w->hmap), ro_free(w->f);
  ro_free(w);
}

ro_comfort_settings ro_comfort_settings_default(void)
{
  ro_comfort_settings s = {0.3, 1.0, 0.05, 0, {0.1, 0.1, 1.0}};
  return s;
}

/* The reference of quadrature k (0 a_pf, 1 jerk_pf, 2 roll_f) in the output's SI unit. */
static double pref(const cwrap *w, int k)
{
  return k == 2 ? w->set.ref[2] * RO_PI / 180.0 : w->set.ref[k];
}

/* Coefficients of the added equations (docs/comfort.md section 9), dX/ds = v^-1 dX/dt:
 * c[ZJ] multiplies a_p in jerk_pf', c[ZRD] roll_rate_b in roll_f_dot', c[ZQ] a_b in
 * a_b_lag'. */
static void aux_f(const cwrap *w, const double *z, const double *u, double *f)
{
  double iv = w->iv, ta = 1.0 / w->set.tau;
  f[ZA] = iv * z[ZJ];
  f[ZJ] = iv * (w->wa * w->wa * (u[UA] - z[ZA]) - RO_SQRT2 * w->wa * z[ZJ]);
  f[ZR] = iv * z[ZRD];
  f[ZRD] = iv * (w->wr * w->wr * (u[UR] - z[ZR]) - RO_SQRT2 * w->wr * z[ZRD]);
  f[ZQ] = iv * ta * (u[UB] - z[ZQ]);
  for (int k = 0; k < w->na - ZQ - 1; k++) f[IA + k] = pow(z[k == 2 ? ZR : k] / pref(w, k), w->set.p);
}

/* d f[r] / d u of the added row r (0 where the row uses no inner output). */
static double aux_fu(const cwrap *w, int r, int *which)
{
  *which = r == ZJ ? UA : r == ZRD ? UR : r == ZQ ? UB : -1;
  return r == ZJ ? w->iv * w->wa * w->wa : r == ZRD ? w->iv * w->wr * w->wr
                                                    : r == ZQ ? w->iv / w->set.tau : 0.0;
}

/* d f[r] / d z[c] of the added rows (dense na x na, column-major). */
static void aux_fz(const cwrap *w, const double *z, double *J)
{
  ro_int na = w->na;
  memset(J, 0, sizeof(double) * (size_t)(na * na));
  double iv = w->iv, p = w->set.p;
  J[ZA + na * ZJ] = iv;
  J[ZJ + na * ZA] = -iv * w->wa * w->wa, J[ZJ + na * ZJ] = -iv * RO_SQRT2 * w->wa;
  J[ZR + na * ZRD] = iv;
  J[ZRD + na * ZR] = -iv * w->wr * w->wr, J[ZRD + na * ZRD] = -iv * RO_SQRT2 * w->wr;
  J[ZQ + na * ZQ] = -iv / w->set.tau;
  for (int k = 0; k < na - ZQ - 1; k++) {
    int c = k == 2 ? ZR : k;
    J[IA + k + na * c] = p / pref(w, k) * pow(z[c] / pref(w, k), p - 1);
  }
}

/* The added outputs: a_pf, jerk_pf, roll_f, jerk_b = (a_b - a_b_lag) / tau. */
static void aux_y(const cwrap *w, const double *z, const double *u, double *y)
{
  y[OA] = z[ZA], y[OJ] = z[ZJ], y[OR] = z[ZR], y[OB] = (u[UB] - z[ZQ]) / w->set.tau;
}

/* Inner outputs used, gathered from the inner y. */
static void uses(const cwrap *w, const double *yi, double *u)
{
  for (int k = 0; k < NU; k++) u[k] = yi[w->u[k]];
}

/* Jacobian blocks of the wrapper from the inner's (any may be NULL). */
static void jac_x(const cwrap *w, const double *z, double *fx, double *yx)
{
  ro_int nxi = w->in->nx, nyi = w->in->ny, nx = w->nx, ny = w->ny, na = w->na;
  double Jz[NA_MAX * NA_MAX];
  if (fx) {
    memset(fx, 0, sizeof(double) * (size_t)(nx * nx));
    for (ro_int c = 0; c < nxi; c++) memcpy(fx + nx * c, w->fxi + nxi * c, sizeof(double) * (size_t)nxi);
    for (int r = 0; r < na; r++) {
      int k;
      double a = aux_fu(w, r, &k);
      for (ro_int c = 0; k >= 0 && c < nxi; c++) fx[nxi + r + nx * c] = a * w->yxi[w->u[k] + nyi * c];
    }
    aux_fz(w, z, Jz);
    for (int c = 0; c < na; c++)
      for (int r = 0; r < na; r++) fx[nxi + r + nx * (nxi + c)] = Jz[r + na * c];
  }
  if (yx) {
    memset(yx, 0, sizeof(double) * (size_t)(ny * nx));
    for (ro_int c = 0; c < nxi; c++) {
      memcpy(yx + ny * c, w->yxi + nyi * c, sizeof(double) * (size_t)nyi);
      yx[nyi + OB + ny * c] = w->yxi[w->u[UB] + nyi * c] / w->set.tau;
    }
    yx[nyi + OA + ny * (nxi + ZA)] = 1, yx[nyi + OJ + ny * (nxi + ZJ)] = 1;
    yx[nyi + OR + ny * (nxi + ZR)] = 1, yx[nyi + OB + ny * (nxi + ZQ)] = -1 / w->set.tau;
  }
}

static void jac_g(const cwrap *w, double *fg, double *yg)
{
  ro_int nxi = w->in->nx, nyi = w->in->ny, nx = w->nx, ny = w->ny, ng = w->ng;
  if (fg) {
    memset(fg, 0, sizeof(double) * (size_t)(nx * ng));
    for (ro_int c = 0; c < ng; c++) {
      memcpy(fg + nx * c, w->fgi + nxi * c, sizeof(double) * (size_t)nxi);
      for (int r = 0; r < w->na; r++) {
        int k;
        double a = aux_fu(w, r, &k);
        if (k >= 0) fg[nxi + r + nx * c] = a * w->ygi[w->u[k] + nyi * c];
      }
    }
  }
  if (yg) {
    memset(yg, 0, sizeof(double) * (size_t)(ny * ng));
    for (ro_int c = 0; c < ng; c++) {
      memcpy(yg + ny * c, w->ygi + nyi * c, sizeof(double) * (size_t)nyi);
      yg[nyi + OB + ny * c] = w->ygi[w->u[UB] + nyi * c] / w->set.tau;
    }
  }
}

static int cwrap_eval(void *data, double s, const double *x, const double *g, double *f,
                      double *y, double *fx, double *fg, double *yx, double *yg)
{
  cwrap *w = data;
  const ro_model *m = w->in;
  int jx = fx || yx, jg = fg || yg;
  int rc = m->eval(m->data, s, x, g, f ? w->f : NULL, w->y, jx ? w->fxi : NULL,
                   jg ? w->fgi : NULL, jx ? w->yxi : NULL, jg ? w->ygi : NULL);
  if (rc) return rc;
  const double *z = x + m->nx;
  double u[NU];
  uses(w, w->y, u);
  if (f) memcpy(f, w->f, sizeof(double) * (size_t)m->nx), aux_f(w, z, u, f + m->nx);
  if (y) memcpy(y, w->y, sizeof(double) * (size_t)m->ny), aux_y(w, z, u, y + m->ny);
  jac_x(w, z, fx, yx);
  jac_g(w, fg, yg);
  return 0;
}

/* The Hessian: the inner one with the weights of a_p, roll_rate_b, a_b shifted by the
 * added rows' linear coefficients, plus the p-norm integrands' second derivatives. */
static int cwrap_hess(void *data, double s, const double *x, const double *g, const double *wf,
                      const double *wy, double *H)
{
  cwrap *w = data;
  const ro_model *m = w->in;
  ro_int nyi = m->ny, nxi = m->nx;
  for (ro_int k = 0; k < nyi; k++) w->wy[k] = wy ? wy[k] : 0.0;
  for (int r = 0; wf && r < w->na; r++) {
    int k;
    double a = aux_fu(w, r, &k);
    if (k >= 0) w->wy[w->u[k]] += a * wf[nxi + r];
  }
  if (wy) w->wy[w->u[UB]] += wy[nyi + OB] / w->set.tau;
  int rc = m->hess(m->data, s, x, g, wf, w->wy, w->H);
  if (rc) return rc;
  memset(H, 0, sizeof(double) * (size_t)w->hess->p[w->nx + w->ng]);
  for (ro_int e = 0; e < m->pat_hess->p[nxi + m->ng]; e++) H[w->hmap[e]] += w->H[e];
  double p = w->set.p;
  for (int k = 0; wf && k < w->na - ZQ - 1; k++) {
    double r = pref(w, k), z = x[nxi + (k == 2 ? ZR : k)];
    H[w->hdiag[k]] += wf[nxi + IA + k] * p * (p - 1) / (r * r) * pow(z / r, p - 2);
  }
  return 0;
}

/* Outputs' s-derivative: the inner dyds, then the added rows from the states' tangent. */
static int cwrap_dyds(void *data, double s, const double *x, const double *g, const double *dg,
                      const double *xd, double *f, double *y, double *yd)
{
  cwrap *w = data;
  const ro_model *m = w->in;
  int rc = m->dyds(m->data, s, x, g, dg, xd, w->f, w->y, w->yd);
  if (rc) return rc;
  const double *z = x + m->nx;
  double u[NU], fa[NA_MAX];
  uses(w, w->y, u);
  aux_f(w, z, u, fa);
  const double *za = xd ? xd + m->nx : fa;
  if (f && !xd) memcpy(f, w->f, sizeof(double) * (size_t)m->nx), memcpy(f + m->nx, fa, sizeof(double) * (size_t)w->na);
  if (y) memcpy(y, w->y, sizeof(double) * (size_t)m->ny), aux_y(w, z, u, y + m->ny);
  memcpy(yd, w->yd, sizeof(double) * (size_t)m->ny);
  yd[m->ny + OA] = za[ZA], yd[m->ny + OJ] = za[ZJ], yd[m->ny + OR] = za[ZR];
  yd[m->ny + OB] = (w->yd[w->u[UB]] - za[ZQ]) / w->set.tau;
  return 0;
}

/* Mask of a dense rows x cols block from the wrapper's own Jacobian at a random-free
 * structural description: inner pattern P (rows offset 0, columns as given), plus the
 * rows of the used outputs copied into the added rows that use them. */
static void mask_inner(const ro_csc *P, unsigned char *mask, ro_int rows)
{
  for (ro_int c = 0; c < P->n; c++)
    for (ro_int e = P->p[c]; e < P->p[c + 1]; e++) mask[P->i[e] + rows * c] = 1;
}

/* Row u of pattern P copied as row r of the mask (columns 0..P->n). */
static void mask_row(const ro_csc *P, ro_int u, unsigned char *mask, ro_int rows, ro_int r)
{
  for (ro_int c = 0; c < P->n; c++)
    for (ro_int e = P->p[c]; e < P->p[c + 1]; e++)
      if (P->i[e] == u) mask[r + rows * c] = 1;
}

/* The four Jacobian patterns (which: 0 fx, 1 fg, 2 yx, 3 yg). */
static ro_csc *jac_pattern(const cwrap *w, int which)
{
  const ro_model *m = w->in;
  ro_int rows = which < 2 ? w->nx : w->ny, cols = which % 2 ? w->ng : w->nx, nxi = m->nx;
  unsigned char *mask = ro_calloc((size_t)rows * (size_t)cols + 1, 1);
  if (!mask) return NULL;
  const ro_csc *P[4] = {m->pat_fx, m->pat_fg, m->pat_yx, m->pat_yg};
  const ro_csc *Y = which % 2 ? m->pat_yg : m->pat_yx;
  mask_inner(P[which], mask, rows);
  if (which < 2) {
    for (int r = 0; r < w->na; r++) {
      int k;
      aux_fu(w, r, &k);
      if (k >= 0) mask_row(Y, w->u[k], mask, rows, nxi + r);
    }
    double z[NA_MAX], J[NA_MAX * NA_MAX];
    for (int k = 0; k < NA_MAX; k++) z[k] = 1.0;
    aux_fz(w, z, J);
    for (int c = 0; which == 0 && c < w->na; c++)
      for (int r = 0; r < w->na; r++)
        if (J[r + w->na * c] != 0) mask[nxi + r + rows * (nxi + c)] = 1;
  } else {
    mask_row(Y, w->u[UB], mask, rows, m->ny + OB);
    if (which == 2) {
      mask[m->ny + OA + rows * (nxi + ZA)] = 1, mask[m->ny + OJ + rows * (nxi + ZJ)] = 1;
      mask[m->ny + OR + rows * (nxi + ZR)] = 1, mask[m->ny + OB + rows * (nxi + ZQ)] = 1;
    }
  }
  ro_csc *A = ro_csc_from_mask(rows, cols, mask);
  ro_free(mask);
  return A;
}

/* Wrapper variable of inner variable v (states, then samples; the added states sit
 * between them). */
static ro_int wvar(const cwrap *w, ro_int v)
{
  return v < w->in->nx ? v : v + w->na;
}

/* Entry (R, C) of the wrapper's Hessian pattern. */
static ro_int hentry(const ro_csc *P, ro_int R, ro_int C)
{
  ro_int q = P->p[C];
  while (P->i[q] != R) q++;
  return q;
}

/* The Hessian pattern: the inner's, moved, and the p-norm integrands' diagonal. */
static int hess_pattern(cwrap *w)
{
  const ro_csc *P = w->in->pat_hess;
  ro_int nv = w->nx + w->ng, nxi = w->in->nx;
  unsigned char *mask = ro_calloc((size_t)nv * (size_t)nv + 1, 1);
  if (!mask) return -1;
  for (ro_int c = 0; c < P->n; c++)
    for (ro_int e = P->p[c]; e < P->p[c + 1]; e++) mask[wvar(w, P->i[e]) + nv * wvar(w, c)] = 1;
  for (int k = 0; k < w->na - ZQ - 1; k++) mask[(nxi + (k == 2 ? ZR : k)) * (nv + 1)] = 1;
  w->hess = ro_csc_from_mask(nv, nv, mask);
  ro_free(mask);
  w->hmap = ro_malloc(sizeof(ro_int) * (size_t)(P->p[P->n] + 1));
  if (!w->hess || !w->hmap) return -1;
  for (ro_int c = 0; c < P->n; c++)
    for (ro_int e = P->p[c]; e < P->p[c + 1]; e++)
      w->hmap[e] = hentry(w->hess, wvar(w, P->i[e]), wvar(w, c));
  for (int k = 0; k < w->na - ZQ - 1; k++) {
    ro_int v = nxi + (k == 2 ? ZR : k);
    w->hdiag[k] = hentry(w->hess, v, v);
  }
  return 0;
}

/* Names, units, scales and kinds: the inner's, then the added ones. */
static int names(cwrap *w)
{
  const ro_model *m = w->in;
  w->xn = ro_malloc(sizeof(char *) * (size_t)w->nx);
  w->yn = ro_malloc(sizeof(char *) * (size_t)w->ny);
  w->yu = ro_malloc(sizeof(char *) * (size_t)w->ny);
  w->xs = ro_malloc(sizeof(double) * (size_t)w->nx);
  w->kind = ro_calloc((size_t)w->ny, 1);
  if (!w->xn || !w->yn || !w->yu || !w->xs || !w->kind) return -1;
  static const double scale[NA_MAX] = {0.1, 0.1, 0.02, 0.05, 0.1, 1, 1, 1};
  for (ro_int k = 0; k < w->nx; k++) {
    w->xn[k] = k < m->nx ? m->state_names[k] : aux_x[k - m->nx];
    w->xs[k] = k < m->nx ? m->state_scale[k] : scale[k - m->nx];
  }
  for (ro_int k = 0; k < w->ny; k++) {
    w->yn[k] = k < m->ny ? m->output_names[k] : aux_yn[k - m->ny];
    w->yu[k] = k < m->ny ? m->output_units[k] : aux_u[k - m->ny];
    if (k < m->ny && m->output_kind) w->kind[k] = m->output_kind[k];
  }
  return 0;
}

/* Scratch for the inner model's values and Jacobians. */
static int scratch(cwrap *w)
{
  const ro_model *m = w->in;
  ro_int nx = m->nx, ny = m->ny, ng = m->ng, nh = m->pat_hess ? m->pat_hess->p[nx + ng] : 0;
  size_t n = (size_t)(nx + 3 * ny + nx * nx + nx * ng + ny * nx + ny * ng + nh);
  if (!(w->f = ro_malloc(sizeof(double) * (n + 1)))) return -1;
  w->y = w->f + nx, w->yd = w->y + ny, w->wy = w->yd + ny, w->fxi = w->wy + ny;
  w->fgi = w->fxi + nx * nx, w->yxi = w->fgi + nx * ng, w->ygi = w->yxi + ny * nx;
  w->H = w->ygi + ny * ng;
  return 0;
}

/* Check the settings and find the inner outputs used. */
static ro_status check(cwrap *w, ro_error *err)
{
  const ro_comfort_settings *s = &w->set;
  for (int k = 0; k < NU; k++)
    if ((w->u[k] = ro_model_output_index(w->in, use[k])) < 0)
      return ro_error_set(err, RO_ERR_INPUT, "comfort: model %s has no output %s (needed: a_p, "
                          "roll_rate_b, a_b)", w->in->name, use[k]);
  if (!(s->fc_acc > 0 && s->fc_roll > 0 && s->tau > 0 && isfinite(s->tau)))
    return ro_error_set(err, RO_ERR_INPUT, "comfort: cut-offs and tau must be > 0");
  if (s->p != 0 && (s->p < 2 || s->p > 32 || s->p % 2))
    return ro_error_set(err, RO_ERR_INPUT, "comfort: p-norm exponent %d (allowed: 0, or even "
                        "2..32)", s->p);
  for (int k = 0; s->p && k < 3; k++)
    if (!(s->ref[k] > 0)) return ro_error_set(err, RO_ERR_INPUT, "comfort: references must be > 0");
  if (!(w->in->speed > 0)) return ro_error_set(err, RO_ERR_INPUT, "comfort: speed must be > 0");
  return RO_OK;
}

/* Sizes, scratch, names and patterns (the inner model already in w). */
static ro_status build(ro_model *M, cwrap *w, ro_error *err)
{
  const ro_model *m = w->in;
  ro_status st = check(w, err);
  if (st != RO_OK) return st;
  w->na = w->set.p ? NA_MAX : ZQ + 1;
  w->nx = m->nx + w->na, w->ny = m->ny + NO, w->ng = m->ng;
  w->wa = 2 * RO_PI * w->set.fc_acc, w->wr = 2 * RO_PI * w->set.fc_roll, w->iv = 1.0 / m->speed;
  if (scratch(w) || names(w)) return ro_error_set(err, RO_ERR_NOMEM, "comfort: out of memory");
  w->fx = jac_pattern(w, 0), w->fg = jac_pattern(w, 1);
  w->yx = jac_pattern(w, 2), w->yg = jac_pattern(w, 3);
  if (!w->fx || !w->fg || !w->yx || !w->yg)
    return ro_error_set(err, RO_ERR_NOMEM, "comfort: out of memory");
  int hess = m->hess && m->pat_hess;
  if (hess && hess_pattern(w)) return ro_error_set(err, RO_ERR_NOMEM, "comfort: out of memory");
  M->nx = w->nx, M->ny = w->ny, M->npos = m->npos, M->ng = m->ng, M->speed = m->speed;
  memcpy(M->offsets, m->offsets, sizeof M->offsets);
  M->state_names = w->xn, M->output_names = w->yn, M->output_units = w->yu;
  M->state_scale = w->xs, M->output_kind = w->kind;
  M->pat_fx = w->fx, M->pat_fg = w->fg, M->pat_yx = w->yx, M->pat_yg = w->yg;
  M->hess = hess ? cwrap_hess : NULL, M->pat_hess = hess ? w->hess : NULL;
  M->dyds = m->dyds ? cwrap_dyds : NULL;
  return RO_OK;
}

ro_status ro_model_comfort(ro_model *inner, const ro_comfort_settings *set, ro_model **out,
                           ro_error *err)
{
  *out = NULL;
  ro_model *M = ro_calloc(1, sizeof *M);
  cwrap *w = ro_calloc(1, sizeof *w);
  if (!M || !w) {
    ro_model_free(inner), ro_free(M), ro_free(w);
    return ro_error_set(err, RO_ERR_NOMEM, "comfort: out of memory");
  }
  w->in = inner;
  w->set = set ? *set : ro_comfort_settings_default();
  M->name = inner->name, M->data = w, M->destroy = cwrap_free, M->eval = cwrap_eval;
  ro_status st = build(M, w, err);
  if (st != RO_OK) {
    ro_model_free(M);
    return st;
  }
  *out = M;
  return RO_OK;
}
