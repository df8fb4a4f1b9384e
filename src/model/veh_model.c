/* ro_vehicle_create: the model table of an element-based vehicle, its evaluation and
 * second-order callbacks (vehicle.h; docs/vehicle-model.md section 7). */
#include "veh_build.h"
#include "railopt/alloc.h"

#include <math.h>
#include <string.h>

/* Finiteness of n values (branch-free: x * 0 is NaN exactly for a non-finite x). */
static int finite_all(const double *a, size_t n)
{
  if (!a) return 1;
  double s = 0.0;
  for (size_t i = 0; i < n; i++) s += a[i] * 0.0;
  return !isnan(s);
}

/* J *= s over the entries of pattern P (rows ld): the others are zero. */
static void scale_pattern(const ro_csc *P, double *J, double s)
{
  if (!J) return;
  for (int c = 0; c < P->n; c++)
    for (int k = P->p[c]; k < P->p[c + 1]; k++) J[P->i[k] + (size_t)P->m * c] *= s;
}

static int veh_eval(void *data, double s, const double *x, const double *g, double *f,
                    double *y, double *fx, double *fg, double *yx, double *yg)
{
  veh_model *m = data;
  (void)s;
  /* the Jacobians' finiteness is checked as they are assembled */
  int rc = veh_eval_raw(m, x, g, f, y, fx, fg, yx, yg);
  if (rc) return rc;
  double iv = 1.0 / m->v;
  /* dX/ds = (dX/dt)/v: the state rows */
  for (int i = 0; f && i < m->nx; i++) f[i] *= iv;
  scale_pattern(m->pat[0], fx, iv);
  scale_pattern(m->pat[1], fg, iv);
  return finite_all(f, (size_t)m->nx) && finite_all(y, (size_t)m->ny) ? 0 : 1;
}

/* The derivative along the trajectory: f by a value pass unless given, then one
 * tangent pass (model.h; docs/vehicle-model.md 9). */
static int veh_dyds(void *data, double s, const double *x, const double *g, const double *dg,
                    const double *xd, double *f, double *y, double *yd)
{
  veh_model *m = data;
  (void)s;
  if (!xd) {
    int rc = veh_eval_raw(m, x, g, m->fd, NULL, NULL, NULL, NULL, NULL);
    if (rc) return rc;
    double iv = 1.0 / m->v;  /* as veh_eval, to the last bit */
    for (int i = 0; i < m->nx; i++) m->fd[i] *= iv;
    if (!finite_all(m->fd, (size_t)m->nx)) return 1;
    if (f) memcpy(f, m->fd, sizeof(double) * (size_t)m->nx);
    xd = m->fd;
  }
  int rc = veh_dyds_raw(m, x, g, xd, dg, NULL, y, yd);
  if (rc) return rc;
  return finite_all(y, (size_t)m->ny) && finite_all(yd, (size_t)m->ny) ? 0 : 1;
}

static int veh_hess(void *data, double s, const double *x, const double *g, const double *wf,
                    const double *wy, double *H)
{
  veh_model *m = data;
  (void)s;
  int rc = veh_hess_raw(m, x, g, wf, wy, H);
  if (rc) return rc;
  return finite_all(H, (size_t)m->pat[4]->p[m->pat[4]->n]) ? 0 : 1;
}

static void veh_destroy(void *data)
{
  veh_model *m = data;
  if (!m) return;
  for (int i = 0; i < m->nx && m->state_names; i++) ro_free(m->state_names[i]);
  for (int i = 0; i < m->ny && m->output_names; i++) ro_free(m->output_names[i]);
  ro_free(m->state_names), ro_free(m->output_names), ro_free(m->ou), ro_free(m->sn);
  ro_free(m->state_scale), ro_free(m->output_kind);
  for (int i = 0; i < 5; i++) ro_csc_free(m->pat[i]);
  for (int k = 0; k < m->ngroup; k++) ro_free(m->grp[k].hmap);
  ro_ad_tape_free(m->T), ro_ad_tape_free(m->Ts);
  ro_free(m->acc), ro_free(m->touched), ro_free(m->H), ro_free(m->fd);
  ro_free(m);
}

/* Tapes sized by a dry run at a generic point (the most nodes: no partial vanishes by
 * accident), with a margin; an overflow later is reported as an internal error. */
static ro_status tapes(veh_model *m, ro_error *err)
{
  int npk = (RO_AD_MAXN + 2) * (RO_AD_MAXN + 3) / 2;
  m->acc = ro_malloc(sizeof(ro_ad) * VEH_MAX_ROWS);
  m->touched = ro_calloc(VEH_MAX_ROWS, 1);
  m->H = ro_malloc(sizeof(double) * (size_t)(2 * npk));
  m->Ts = ro_ad_tape_alloc(4096);
  m->T = ro_ad_tape_alloc(1 << 16);
  m->fd = ro_malloc(sizeof(double) * (size_t)(m->nx + 1));
  if (!m->acc || !m->touched || !m->H || !m->Ts || !m->T || !m->fd)
    return ro_error_set(err, RO_ERR_NOMEM, "vehicle: out of memory (tapes)");
  if (m->nx + m->ny > VEH_MAX_ROWS)
    return ro_error_set(err, RO_ERR_INPUT, "%s: %d states and outputs (allowed at most %d)",
                        m->spec.path, m->nx + m->ny, VEH_MAX_ROWS);
  int need = veh_tape_need(m);
  if (need == VEH_NOMEM) return ro_error_set(err, RO_ERR_NOMEM, "vehicle: out of memory (tape)");
  if (need < 0) return ro_error_set(err, RO_ERR_INTERNAL, "vehicle: a group needs more than %d tape nodes", 1 << 16);
  ro_ad_tape_free(m->T);
  m->T = ro_ad_tape_alloc(need + need / 2 + 256);
  return m->T ? RO_OK : ro_error_set(err, RO_ERR_NOMEM, "vehicle: out of memory (tape)");
}

static void fill_table(ro_model *t, veh_model *m)
{
  t->name = m->spec.name;
  t->nx = m->nx, t->ny = m->ny, t->npos = m->npos, t->ng = m->ng;
  for (int j = 0; j < m->npos; j++) t->offsets[j] = m->off[j];
  t->speed = m->v;
  t->state_names = (const char *const *)m->state_names;
  t->output_names = (const char *const *)m->output_names;
  t->output_units = m->ou;
  t->output_kind = m->output_kind;
  t->state_scale = m->state_scale;
  t->pat_fx = m->pat[0], t->pat_fg = m->pat[1], t->pat_yx = m->pat[2], t->pat_yg = m->pat[3];
  t->pat_hess = m->pat[4];
  t->hess = veh_hess;
  t->eval = veh_eval;
  t->dyds = veh_dyds;
  t->destroy = veh_destroy;
  t->data = m;
}

static ro_status build(veh_model *m, ro_error *err)
{
  if (!veh_layout_states(m) || !veh_layout_outputs(m))
    return ro_error_set(err, RO_ERR_NOMEM, "vehicle: out of memory (layout)");
  ro_status st = veh_groups_build(m, err);
  if (st == RO_OK) st = tapes(m, err);
  if (st == RO_OK) st = veh_statics(m, err);
  if (st == RO_OK) st = veh_patterns(m, err);
  return st;
}

/* A profile contact read without its tables (ro_vehicle_spec_load_checks): an error. */
static ro_status tables_built(const ro_vehicle_spec *s, ro_error *err)
{
  for (int k = 0; k < s->ncontact; k++)
    if (s->contact[k].model == VC_PROFILE && s->contact[k].prof.rho[0].n == 0)
      return ro_error_set(err, RO_ERR_INPUT, "%s:%d: [contact %s] model: profile tables not "
                          "built (read by ro_vehicle_spec_load_checks)", s->path,
                          s->contact[k].line, s->contact[k].name);
  return RO_OK;
}

ro_status ro_vehicle_create(const ro_vehicle_spec *s, double v, ro_model **out, ro_error *err)
{
  *out = NULL;
  ro_status st = veh_spec_check(s, err);
  if (st == RO_OK) st = tables_built(s, err);
  if (st != RO_OK) return st;
  if (!(v > 0.0) || !isfinite(v))
    return ro_error_set(err, RO_ERR_INPUT, "%s: speed v = %g m/s (allowed (0, inf))", s->path, v);
  ro_model *t = ro_calloc(1, sizeof *t);
  veh_model *m = ro_calloc(1, sizeof *m);
  if (!t || !m) {
    ro_free(t), ro_free(m);
    return ro_error_set(err, RO_ERR_NOMEM, "vehicle: out of memory");
  }
  m->spec = *s;
  m->v = v;
  st = build(m, err);
  if (st != RO_OK) {
    veh_destroy(m), ro_free(t);
    return st;
  }
  fill_table(t, m);
  *out = t;
  return RO_OK;
}
