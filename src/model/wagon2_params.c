/* wagon2 parameters: defaults (MODEL.md 10), INI loading and validation. */
#include "railopt/wagon2.h"
#include "railopt/ini.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

ro_wagon2_params ro_wagon2_params_default(void)
{
  ro_wagon2_params p;
  p.m_b = 16000.0, p.I_bx = 2.0e4, p.I_bz = 1.5e5, p.H_b = 1.5;
  p.m_w = 1400.0, p.I_wz = 800.0, p.I_wy = 100.0;
  p.r0 = 0.46, p.b0 = 0.75, p.a = 4.5;
  p.kx = 1.0e6, p.ky = 0.5e6, p.kz = 1.0e6;
  p.cx = 2.0e4, p.cy = 2.0e4, p.cz = 2.0e4;
  p.d = 1.0, p.H_p = 0.65;
  p.f11 = 9.0e6, p.f22 = 8.0e6, p.f23 = 1.5e4, p.f33 = 20.0;
  p.mu = 0.3, p.lambda = 0.18;
  p.gamma_f = 70.0 * RO_PI / 180.0;
  p.delta_f = 0.007, p.w_f = 0.0005;
  return p;
}

/* One parameter: INI key, field offset, the range ro_wagon2_params_check allows (where
 * the model is defined; the tests use zero springs and spin inertia) and the narrower
 * physical range a parameter file is held to (docs/model.md, "Parameters"; angles:
 * degrees in the file). */
typedef struct param_desc {
  const char *key;
  size_t off;
  double lo, hi;
  int lo_open, hi_open;
  double file_lo, file_hi; /* closed, except file_lo = 0 for mu, delta_f, w_f: open */
  double file_scale;  /* value in the struct = file value * file_scale */
} param_desc;

#define PD(k, lo, hi, lopen, hopen, flo, fhi) \
  {#k, offsetof(ro_wagon2_params, k), lo, hi, lopen, hopen, flo, fhi, 1.0}
#define INF HUGE_VAL

static const param_desc params[] = {
    PD(m_b, 0, INF, 1, 0, 1e3, 2e5),   PD(I_bx, 0, INF, 1, 0, 1e2, 1e7),
    PD(I_bz, 0, INF, 1, 0, 1e3, 1e8),  PD(H_b, 0, 10, 1, 0, 0.3, 5),
    PD(m_w, 0, INF, 1, 0, 200, 5e3),   PD(I_wz, 0, INF, 1, 0, 10, 1e4),
    PD(I_wy, 0, INF, 0, 0, 1, 1e4),    PD(r0, 0, 2, 1, 0, 0.2, 0.7),
    PD(b0, 0, 2, 1, 0, 0.5, 1.0),      PD(a, 0, 50, 1, 0, 0.5, 20),
    PD(kx, 0, INF, 0, 0, 1e3, 1e9),    PD(ky, 0, INF, 0, 0, 1e3, 1e9),
    PD(kz, 0, INF, 0, 0, 1e3, 1e9),    PD(cx, 0, INF, 0, 0, 0, 1e7),
    PD(cy, 0, INF, 0, 0, 0, 1e7),      PD(cz, 0, INF, 0, 0, 0, 1e7),
    PD(d, 0, 5, 1, 0, 0.3, 2),         PD(H_p, 0, 10, 0, 0, 0, 5),
    PD(f11, 0, INF, 1, 0, 1e5, 1e9),   PD(f22, 0, INF, 1, 0, 1e5, 1e9),
    PD(f23, 0, INF, 0, 0, 0, 1e7),     PD(f33, 0, INF, 0, 0, 0, 1e5),
    PD(mu, 0, 2, 1, 0, 0, 1),          PD(lambda, 0, 1, 1, 1, 0.01, 0.5),
    {"gamma_f_deg", offsetof(ro_wagon2_params, gamma_f), 0, 89, 1, 0, 10, 89, RO_PI / 180.0},
    PD(delta_f, 0, 0.1, 1, 0, 0, 0.05), PD(w_f, 0, 0.01, 1, 0, 0, 0.01),
};
#define NPARAM ((int)(sizeof params / sizeof params[0]))

static double *field(ro_wagon2_params *p, const param_desc *d)
{
  return (double *)((char *)p + d->off);
}

static ro_range range_of(const param_desc *d)
{
  ro_range r = {d->lo, d->hi, d->lo_open, d->hi_open};
  return r;
}

/* The physical range of a parameter file (a zero lower end is open: mu, delta_f, w_f
 * must be positive; the dampers, f23, f33 and H_p may be 0). */
static ro_range file_range_of(const param_desc *d)
{
  ro_range r = {d->file_lo, d->file_hi, d->file_lo == 0 && d->lo_open, 0};
  return r;
}

/* Relations between fields that single ranges cannot express. */
static ro_status check_relations(const ro_wagon2_params *p, ro_error *err)
{
  if (!(tan(p->gamma_f) > p->lambda))
    return ro_error_set(err, RO_ERR_INPUT,
                        "wagon2: gamma_f_deg: tan(gamma_f) = %g must exceed lambda = %g",
                        tan(p->gamma_f), p->lambda);
  if (!(p->H_p < p->H_b))
    return ro_error_set(err, RO_ERR_INPUT,
                        "wagon2: H_p = %g m must lie below H_b = %g m (allowed [0, H_b))",
                        p->H_p, p->H_b);
  return RO_OK;
}

ro_status ro_wagon2_params_check(const ro_wagon2_params *p, ro_error *err)
{
  for (int i = 0; i < NPARAM; i++) {
    const param_desc *d = &params[i];
    double v = *field((ro_wagon2_params *)p, d) / d->file_scale;
    int ok = isfinite(v) && (d->lo_open ? v > d->lo : v >= d->lo) &&
             (d->hi_open ? v < d->hi : v <= d->hi);
    if (!ok) {
      char buf[96];
      ro_range_format(range_of(d), buf, sizeof buf);
      return ro_error_set(err, RO_ERR_INPUT, "wagon2: %s = %g is out of range (allowed %s)",
                          d->key, v, buf);
    }
  }
  return check_relations(p, err);
}

const char *ro_wagon2_param_key(int i)
{
  return i >= 0 && i < NPARAM ? params[i].key : NULL;
}

static const param_desc *desc_of(const char *key)
{
  for (int i = 0; i < NPARAM; i++)
    if (strcmp(params[i].key, key) == 0) return &params[i];
  return NULL;
}

int ro_wagon2_param_get(const ro_wagon2_params *p, const char *key, double *v)
{
  const param_desc *d = desc_of(key);
  if (d) *v = *field((ro_wagon2_params *)p, d) / d->file_scale;
  return d != NULL;
}

int ro_wagon2_param_set(ro_wagon2_params *p, const char *key, double v)
{
  const param_desc *d = desc_of(key);
  if (d) *field(p, d) = v * d->file_scale;
  return d != NULL;
}

ro_status ro_wagon2_params_load(const char *path, ro_wagon2_params *p, ro_error *err)
{
  ro_ini *ini = NULL;
  ro_status st = ro_ini_load(path, &ini, err);
  if (st != RO_OK) return st;
  ro_ini_key schema[NPARAM];
  for (int i = 0; i < NPARAM; i++) schema[i].section = "wagon2", schema[i].key = params[i].key;
  st = ro_ini_check_keys(ini, schema, NPARAM, err);
  if (st == RO_OK && !ro_ini_has_section(ini, "wagon2")) /* not silently the defaults */
    st = ro_error_set(err, RO_ERR_INPUT, "%s: no [wagon2] section (allowed: a [wagon2] section "
                      "with the parameters of docs/model.md; absent keys take the defaults)",
                      path);
  for (int i = 0; i < NPARAM && st == RO_OK; i++) {
    const param_desc *d = &params[i];
    double *f = field(p, d), v;
    st = ro_ini_get_double(ini, "wagon2", d->key, 0, *f / d->file_scale, file_range_of(d), &v,
                           err);
    if (st == RO_OK) *f = v * d->file_scale;
  }
  if (st == RO_OK) {
    st = check_relations(p, err);
    if (st != RO_OK) {
      char msg[RO_ERROR_LEN];
      snprintf(msg, sizeof msg, "%s", err ? err->msg : "");
      st = ro_error_set(err, st, "%s:%d: %s", path, ro_ini_section_line(ini, "wagon2"), msg);
    }
  }
  ro_ini_free(ini);
  return st;
}
