/* The rest state of an element-based vehicle (docs/vehicle-model.md section 7): rest
 * deflections, static preloads of the vertical springs by the lever rule, and the
 * calibration that makes x = 0 on straight track an equilibrium to the last bit. */
#include "veh_build.h"
#include "railopt/alloc.h"

#include <math.h>
#include <string.h>

/* Level in the load path: car body 0, frames 1, wheelsets 2. */
static int level(const veh_body *B) { return B->kind; }

/* Solve A l = r (3 x 3, symmetric positive semi-definite) with pivots below tol dropped:
 * a direction the supports cannot carry gets l = 0. */
static void solve3(double A[3][3], double r[3], double l[3], double tol)
{
  int piv[3] = {0, 1, 2}, used[3] = {0, 0, 0};
  double M[3][4];
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) M[i][j] = A[i][j];
    M[i][3] = r[i];
  }
  for (int k = 0; k < 3; k++) {
    int p = -1;
    for (int i = 0; i < 3; i++)
      if (!used[i] && (p < 0 || fabs(M[i][i]) > fabs(M[p][p]))) p = i;
    used[p] = 1, piv[k] = p;
    if (fabs(M[p][p]) <= tol) {
      for (int j = 0; j < 4; j++) M[p][j] = 0.0;
      continue;
    }
    for (int i = 0; i < 3; i++) {
      if (i == p || M[i][p] == 0.0) continue;
      double f = M[i][p] / M[p][p];
      for (int j = 0; j < 4; j++) M[i][j] -= f * M[p][j];
    }
  }
  for (int i = 0; i < 3; i++) l[i] = M[i][i] != 0.0 ? M[i][3] / M[i][i] : 0.0;
  (void)piv;
}

/* Loads on one body: total downward force and its moments about the centre of mass. */
typedef struct sload {
  double W, Mp, Mr;
} sload;

/* Distribute body b's load over its supporting elements: F_e = k_e (l0 + l1 dx + l2 y),
 * the least-energy split that balances force, pitch and roll (docs 7.2). */
static void distribute(veh_model *m, int b, sload *L, double *F)
{
  ro_vehicle_spec *s = &m->spec;
  const veh_body *B = &s->body[b];
  double A[3][3] = {{0}}, r[3] = {L->W, L->Mp, L->Mr}, l[3], big = 0.0;
  for (int e = 0; e < s->nelem; e++) {
    const veh_elem *E = &s->elem[e];
    F[e] = 0.0;
    int o = E->a == b ? E->b : E->b == b ? E->a : -1;
    if (o < 0 || E->type == VE_ROTATIONAL || !(E->k[2] > 0) || level(&s->body[o]) <= level(B)) continue;
    const double *p = E->a == b ? E->pa : E->pb;
    double v[3] = {1.0, p[0], p[1]};
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) A[i][j] += E->k[2] * v[i] * v[j];
    big = fmax(big, A[0][0]);
  }
  solve3(A, r, l, 1e-12 * (big > 0 ? big : 1.0));
  for (int e = 0; e < s->nelem; e++) {
    const veh_elem *E = &s->elem[e];
    int o = E->a == b ? E->b : E->b == b ? E->a : -1;
    if (o < 0 || E->type == VE_ROTATIONAL || !(E->k[2] > 0) || level(&s->body[o]) <= level(B)) continue;
    const double *p = E->a == b ? E->pa : E->pb;
    F[e] = E->k[2] * (l[0] + l[1] * p[0] + l[2] * p[1]);
  }
}

/* Preloads: top down, each body's weight and the loads from above split over the
 * springs below it; mirror twins get the same force. */
static void preloads(veh_model *m)
{
  ro_vehicle_spec *s = &m->spec;
  sload L[VEH_MAX_BODY];
  double F[VEH_MAX_ELEM];
  for (int b = 0; b < s->nbody; b++) L[b].W = s->body[b].m * RO_G, L[b].Mp = L[b].Mr = 0.0;
  for (int e = 0; e < s->nelem; e++) memset(s->elem[e].pre, 0, sizeof s->elem[e].pre);
  for (int lev = 0; lev < 2; lev++)
    for (int b = 0; b < s->nbody; b++) {
      if (level(&s->body[b]) != lev) continue;
      distribute(m, b, &L[b], F);
      for (int e = 0; e < s->nelem; e++)
        if (m->twin[e] >= 0) F[e] = F[m->twin[e]] = 0.5 * (F[e] + F[m->twin[e]]);
      for (int e = 0; e < s->nelem; e++) {
        veh_elem *E = &s->elem[e];
        if (F[e] == 0.0) continue;
        /* F[e] carries body b up: on b it is -z; on the lower body +z */
        int lower = E->a == b ? E->b : E->a;
        const double *p = E->a == b ? E->pa : E->pb;
        E->pre[2] = E->b == b ? -F[e] : F[e];
        double xl = s->body[b].x + p[0] - s->body[lower].x;
        L[lower].W += F[e], L[lower].Mp += F[e] * xl, L[lower].Mr += F[e] * p[1];
      }
    }
}

/* Bump stops: the table read as piecewise linear from (gap, 0), continued with its last
 * slope: corners at gap, td_0, ..., td_(n-2) with the slope increments (docs 4.3). */
static void bump_corners(veh_elem *E)
{
  double x0 = E->gap, f0 = 0.0, s0 = 0.0;
  E->nb = 0;
  for (int i = 0; i < E->ntab; i++) {
    double s = (E->tf[i] - f0) / (E->td[i] - x0);
    E->bx[E->nb] = x0, E->bk[E->nb++] = s - s0;
    x0 = E->td[i], f0 = E->tf[i], s0 = s;
  }
}

/* Evaluate at rest (x = 0, straight track) without the division by v; as veh_eval_raw,
 * or VEH_NOMEM. */
static int at_rest(veh_model *m, double *f)
{
  double *z = ro_calloc((size_t)(m->nx + m->ng + 1), sizeof(double));
  if (!z) return VEH_NOMEM;
  int rc = veh_eval_raw(m, z, z + m->nx, f, NULL, NULL, NULL, NULL, NULL);
  ro_free(z);
  return rc;
}

ro_status veh_statics(veh_model *m, ro_error *err)
{
  ro_vehicle_spec *s = &m->spec;
  double *f = ro_malloc(sizeof(double) * (size_t)(m->nx + 1));
  if (!f) return ro_error_set(err, RO_ERR_NOMEM, "vehicle: out of memory");
  for (int b = 0; b < s->nbody; b++) m->g[b] = RO_G;
  for (int e = 0; e < s->nelem; e++) {
    memset(s->elem[e].drest, 0, sizeof s->elem[e].drest);
    if (s->elem[e].type == VE_BUMPSTOP) bump_corners(&s->elem[e]);
  }
  preloads(m);
  m->capture = 1;
  int rc = at_rest(m, f);
  m->capture = 0;
  /* gravity per body: the negative of its elements' vertical sum at rest */
  for (int b = 0; rc == 0 && b < s->nbody; b++)
    if (m->lay[b].w[1] >= 0) m->g[b] = 0.0;
  if (rc == 0) rc = at_rest(m, f);
  for (int b = 0; rc == 0 && b < s->nbody; b++) {
    int r = m->lay[b].w[1];
    if (r < 0) continue;
    m->g[b] = -f[r];
    if (fabs(m->g[b] - RO_G) > 1e-9 * RO_G) {
      ro_free(f);
      return ro_error_set(err, RO_ERR_INPUT, "%s:%d: [body %s]: the vertical springs below it "
                          "do not carry its weight at rest (%.6g m/s^2 instead of g); give "
                          "it vertical stiffness kz > 0 to a body below", s->path,
                          s->body[b].line, s->body[b].name, m->g[b]);
    }
  }
  if (rc == 0) rc = at_rest(m, f);
  double worst = 0.0;
  for (int i = 0; rc == 0 && i < m->nx; i++) worst = fmax(worst, fabs(f[i]) / m->state_scale[i]);
  ro_free(f);
  if (rc == VEH_NOMEM) return ro_error_set(err, RO_ERR_NOMEM, "vehicle: out of memory");
  if (rc) return ro_error_set(err, RO_ERR_NUMERIC, "vehicle: the rest state cannot be evaluated (%d)", rc);
  if (worst > 1e-9)
    return ro_error_set(err, RO_ERR_INPUT, "%s: the vehicle is not in equilibrium at rest on "
                        "straight track (largest rate %.3g in units of its state scale): "
                        "check that it is mirror-symmetric", s->path, worst);
  return RO_OK;
}
