/* Groups of an element-based vehicle model, their local inputs, and the derivative
 * patterns (docs/vehicle-model.md sections 7 and 9). */
#include "veh_build.h"
#include "railopt/alloc.h"

#include <stdio.h>
#include <string.h>

void veh_find_twins(const ro_vehicle_spec *s, int *twin)
{
  for (int e = 0; e < s->nelem; e++)
    twin[e] = (e + 1 < s->nelem && s->elem[e + 1].mirror) ? e + 1 : -1;
}

/* Samples each group reads at the position of each of its bodies (docs 9.2). */
static int sample_mask(int kind, int physics, int slot)
{
  const int K = 1 << RO_GS_K, DK = 1 << RO_GS_DK, PSI = 1 << RO_GS_PSI, Y = 1 << RO_GS_Y;
  const int PHI = 1 << RO_GS_PHI, DPHI = 1 << RO_GS_DPHI, DDPHI = 1 << RO_GS_DDPHI;
  if (physics == VP_CONTRACT) {
    if (kind == VG_BODY) return K | DK | PHI | DPHI | DDPHI;
    return slot == 0 ? K | DK | PSI | Y | PHI | DPHI : K | PSI | Y | PHI;
  }
  if (kind == VG_BODY) return K | PHI | DPHI | DDPHI;
  return K | PSI | Y | PHI | DPHI;
}

/* Local index of global input i, added when new; -1 when full. */
static int local_input(veh_group *G, int i)
{
  for (int k = 0; k < G->n; k++)
    if (G->in[k] == i) return k;
  if (G->n + G->nimp >= RO_AD_MAXN) return -1;
  G->in[G->n] = i;
  return G->n++;
}

/* Local inputs in the order positions, samples, velocities (of both bodies): the
 * position-level quantities then depend on a leading block of inputs only, which the
 * tape's gradient ranges exploit (ad.h). */
static int group_inputs(veh_model *m, veh_group *G)
{
  memset(G->qi, -1, sizeof G->qi);
  memset(G->si, -1, sizeof G->si);
  for (int part = 0; part < 3; part++)
    for (int slot = 0; slot < 2; slot++) {
      int b = G->bod[slot];
      if (b < 0) continue;
      for (int d = part == 0 ? 0 : 4; part != 1 && d < (part == 0 ? 4 : 8); d++) {
        int i = d < 4 ? m->lay[b].q[d] : m->lay[b].w[d - 4];
        if (i >= 0 && (G->qi[slot][d] = local_input(G, i)) < 0) return 0;
      }
      int mask = part == 1 ? sample_mask(G->kind, m->spec.physics, slot) : 0;
      for (int q = 0; q < RO_GS_N; q++) {
        int i = m->nx + m->lay[b].pos * RO_GS_N + q;
        if ((mask >> q) & 1 && (G->si[slot][q] = local_input(G, i)) < 0) return 0;
      }
    }
  return 1;
}

static veh_group *new_group(veh_model *m, int kind, int b0, int b1)
{
  veh_group *G = &m->grp[m->ngroup++];
  memset(G, 0, sizeof *G);
  G->kind = kind, G->bod[0] = b0, G->bod[1] = b1;
  return G;
}

/* The wheelset's partner: the one body all its elements join (-1: none, -2: several). */
static int partner(const ro_vehicle_spec *s, int w)
{
  int p = -1;
  for (int e = 0; e < s->nelem; e++) {
    const veh_elem *E = &s->elem[e];
    if (E->a != w && E->b != w) continue;
    int o = E->a == w ? E->b : E->a;
    if (p >= 0 && o != p) return -2;
    p = o;
  }
  return p;
}

static int joins(const veh_elem *E, int a, int b)
{
  return (E->a == a && E->b == b) || (E->a == b && E->b == a);
}

static ro_status group_err(const veh_model *m, int b, ro_error *err, const char *what)
{
  const veh_body *B = &m->spec.body[b];
  return ro_error_set(err, RO_ERR_INPUT, "%s:%d: [body %s]: %s", m->spec.path, B->line,
                      B->name, what);
}

static ro_status wheelset_groups(veh_model *m, ro_error *err)
{
  const ro_vehicle_spec *s = &m->spec;
  for (int w = 0; w < s->nbody; w++) {
    if (s->body[w].kind != VB_WHEELSET) continue;
    int p = partner(s, w);
    if (p == -2)
      return group_err(m, w, err, "its elements join more than one other body "
                                  "(allowed: one frame or car body per wheelset)");
    veh_group *G = new_group(m, VG_WHEELSET, w, p);
    G->nimp = s->physics == VP_CONTRACT ? 0 : 2;
    for (int e = 0; p >= 0 && e < s->nelem; e++)
      if (joins(&s->elem[e], w, p)) G->elem[G->nelem++] = e;
  }
  return RO_OK;
}

static void link_groups(veh_model *m)
{
  const ro_vehicle_spec *s = &m->spec;
  for (int a = 0; a < s->nbody; a++)
    for (int b = a + 1; b < s->nbody; b++) {
      if (s->body[a].kind == VB_WHEELSET || s->body[b].kind == VB_WHEELSET) continue;
      veh_group *G = NULL;
      for (int e = 0; e < s->nelem; e++) {
        if (!joins(&s->elem[e], a, b)) continue;
        if (!G) G = new_group(m, VG_LINK, a, b);
        G->elem[G->nelem++] = e;
      }
    }
}

ro_status veh_groups_build(veh_model *m, ro_error *err)
{
  const ro_vehicle_spec *s = &m->spec;
  m->ngroup = 0;
  veh_find_twins(s, m->twin);
  ro_status st = wheelset_groups(m, err);
  if (st != RO_OK) return st;
  link_groups(m);
  /* body groups last: their gravity term closes each vertical row (veh_statics.c) */
  for (int b = 0; b < s->nbody; b++)
    if (s->body[b].kind != VB_WHEELSET) new_group(m, VG_BODY, b, -1);
  for (int k = 0; k < m->ngroup; k++)
    if (!group_inputs(m, &m->grp[k]))
      return group_err(m, m->grp[k].bod[0], err, "too many local inputs for one group "
                                                 "(states and samples of two bodies)");
  return RO_OK;
}

/* ---- patterns -------------------------------------------------------------------------- */

/* A generic probe point: every state and sample nonzero (as wagon2.c's). */
void veh_probe_point(const veh_model *m, unsigned seed, double *x, double *g)
{
  static const double gmag[RO_GS_N] = {2e-3, 1e-5, 1e-7, 0.1, 2.0, 0.08, 1e-3, 1e-5};
  unsigned long long st = 0x9E3779B97F4A7C15ull * (seed + 3);
  for (int i = 0; i < m->nx + m->ng; i++) {
    st ^= st << 13, st ^= st >> 7, st ^= st << 17;
    double r = 0.2 + 0.8 * (double)(st >> 11) / 9007199254740992.0;
    if ((st >> 3) & 1) r = -r;
    if (i < m->nx) x[i] = 0.5 * r * m->state_scale[i];
    else g[i - m->nx] = r * gmag[(i - m->nx) % RO_GS_N];
  }
}

static ro_status jacobian_patterns(veh_model *m, ro_error *err)
{
  int nx = m->nx, ny = m->ny, ng = m->ng;
  size_t sz[4] = {(size_t)nx * nx, (size_t)nx * ng, (size_t)ny * nx, (size_t)ny * ng};
  size_t tot = sz[0] + sz[1] + sz[2] + sz[3];
  double *J = ro_malloc(sizeof(double) * (tot + (size_t)(nx + ng + nx + ny)));
  unsigned char *mask = ro_calloc(tot + 1, 1);
  if (!J || !mask) { /* before any arithmetic on J: none on a null pointer */
    ro_free(J);
    ro_free(mask);
    return ro_error_set(err, RO_ERR_NOMEM, "vehicle: out of memory (patterns)");
  }
  ro_status st = RO_OK;
  double *x = J + tot, *g = x + nx, *f = g + ng, *y = f + nx;
  for (unsigned k = 0; k < 3 && st == RO_OK; k++) {
    veh_probe_point(m, k, x, g);
    int rc = veh_eval_raw(m, x, g, f, y, J, J + sz[0], J + sz[0] + sz[1], J + sz[0] + sz[1] + sz[2]);
    if (rc) st = ro_error_set(err, RO_ERR_INTERNAL, "vehicle: evaluation at a probe point failed (%d)", rc);
    for (size_t i = 0; st == RO_OK && i < tot; i++) mask[i] |= J[i] != 0.0;
  }
  int rows[4] = {nx, nx, ny, ny}, cols[4] = {nx, ng, nx, ng};
  size_t o = 0;
  for (int b = 0; b < 4 && st == RO_OK; o += sz[b], b++)
    if (!(m->pat[b] = ro_csc_from_mask(rows[b], cols[b], mask + o))) st = RO_ERR_NOMEM;
  ro_free(J);
  ro_free(mask);
  if (st == RO_ERR_NOMEM) ro_error_set(err, st, "vehicle: out of memory (patterns)");
  return st;
}

/* Position of (r, c), r >= c, in the lower-triangle pattern P; -1 if absent. */
static int find(const ro_csc *P, int r, int c)
{
  for (int k = P->p[c]; k < P->p[c + 1]; k++)
    if (P->i[k] == r) return k;
  return -1;
}

/* The Hessian pattern: every pair of local inputs of every group (docs 9.3). */
static ro_status hessian_pattern(veh_model *m, ro_error *err)
{
  int nv = m->nx + m->ng;
  unsigned char *mask = ro_calloc((size_t)nv * (size_t)nv, 1);
  if (!mask) return ro_error_set(err, RO_ERR_NOMEM, "vehicle: out of memory (Hessian pattern)");
  for (int k = 0; k < m->ngroup; k++) {
    const veh_group *G = &m->grp[k];
    for (int i = 0; i < G->n; i++)
      for (int j = 0; j <= i; j++) {
        int r = G->in[i] > G->in[j] ? G->in[i] : G->in[j];
        int c = G->in[i] > G->in[j] ? G->in[j] : G->in[i];
        mask[r + (size_t)nv * c] = 1;
      }
  }
  m->pat[4] = ro_csc_from_mask(nv, nv, mask);
  ro_free(mask);
  for (int k = 0; m->pat[4] && k < m->ngroup; k++) {
    veh_group *G = &m->grp[k];
    G->hmap = ro_malloc(sizeof(int) * (size_t)(G->n * (G->n + 1) / 2 + 1));
    if (!G->hmap) return ro_error_set(err, RO_ERR_NOMEM, "vehicle: out of memory (Hessian map)");
    for (int i = 0; i < G->n; i++)
      for (int j = 0; j <= i; j++) {
        int r = G->in[i] > G->in[j] ? G->in[i] : G->in[j];
        int c = G->in[i] > G->in[j] ? G->in[j] : G->in[i];
        G->hmap[i * (i + 1) / 2 + j] = find(m->pat[4], r, c);
      }
  }
  return m->pat[4] ? RO_OK : ro_error_set(err, RO_ERR_NOMEM, "vehicle: out of memory (Hessian pattern)");
}

ro_status veh_patterns(veh_model *m, ro_error *err)
{
  ro_status st = jacobian_patterns(m, err);
  return st == RO_OK ? hessian_pattern(m, err) : st;
}
