/* Vehicle files (docs/vehicle-file.md): [vehicle], [contact NAME], [body NAME],
 * [element NAME], [point NAME] sections read into a specification with strict
 * validation: unknown keys, missing keys, bad values and out-of-range numbers each give
 * one `file:line: key: ...` message. */
#include "veh_build.h"
#include "railopt/alloc.h"
#include "railopt/contact.h"
#include "railopt/ini.h"
#include "util/util_impl.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct rd {
  ro_ini *ini;
  ro_vehicle_spec *s;
  ro_error *err;
  int tables;               /* 0: profile contacts validated, their tables not built */
} rd;

static const char *const sec_kind[] = {"vehicle", "contact", "body", "element", "point"};
static const char *const keys_vehicle[] = {"name", "description", "physics", "transport",
                                           "car_body", NULL};
static const char *const keys_contact[] = {"model", "b0", "lambda", "gamma_f_deg", "delta_f",
                                           "w_f", "f11", "f22", "f23", "f33", "mu", "wheel",
                                           "rail", "inclination", "gauge", "gauge_depth",
                                           "flange_back", "r0", "smoothing", "step", NULL};
/* The keys of one contact model only (docs/vehicle-file.md). */
static const char *const keys_cone[] = {"lambda", "w_f", NULL};
static const char *const keys_profile[] = {"wheel", "rail", "inclination", "gauge",
                                           "gauge_depth", "flange_back", "r0", "smoothing",
                                           "step", NULL};
static const char *const keys_body[] = {"kind", "mass", "Ixx", "Iyy", "Izz", "x", "height",
                                        "dofs", "r0", "contact", NULL};
static const char *const keys_elem[] = {"type", "bodies", "at", "at_a", "at_b", "mirror",
                                        "kx", "ky", "kz", "cx", "cy", "cz", "axes", "axis",
                                        "k", "c", "gap", "force", "smoothing", NULL};
static const char *const keys_point[] = {"body", "at", NULL};

/* Kind of a section header ("body car" -> 2, name "car"); -1 if unknown. */
static int section_kind(const char *sec, const char **name)
{
  for (int k = 0; k < 5; k++) {
    size_t n = strlen(sec_kind[k]);
    if (strncmp(sec, sec_kind[k], n) != 0) continue;
    if (k == 0 && sec[n] == '\0') return *name = "", 0;
    if (k > 0 && sec[n] == ' ' && sec[n + 1] != '\0') return *name = sec + n + 1, k;
  }
  return -1;
}

static ro_status schema(rd *r)
{
  static const char *const *keys[5] = {keys_vehicle, keys_contact, keys_body, keys_elem, keys_point};
  ro_ini *ini = r->ini;
  ro_int cap = 0, n = 0;
  for (ro_int i = 0; i < ini->nsec; i++) cap += 24;
  ro_ini_key *sc = ro_malloc(sizeof *sc * (size_t)(cap + 1));
  if (!sc) return ro_error_set(r->err, RO_ERR_NOMEM, "vehicle: out of memory");
  for (ro_int i = 0; i < ini->nsec; i++) {
    const char *name;
    int k = section_kind(ini->sec_name[i], &name);
    if (k < 0) continue;
    for (int j = 0; keys[k][j]; j++) sc[n].section = ini->sec_name[i], sc[n++].key = keys[k][j];
  }
  ro_status st = ro_ini_check_keys(ini, sc, n, r->err);
  ro_free(sc);
  return st;
}

static int copy_name(char *dst, const char *src)
{
  size_t n = strlen(src);
  if (n == 0 || n >= VEH_NAME) return 0;
  for (size_t i = 0; i < n; i++)
    if (!(isalnum((unsigned char)src[i]) || src[i] == '_' || src[i] == '-')) return 0;
  memcpy(dst, src, n + 1);
  return 1;
}

static ro_status name_error(rd *r, const char *sec)
{
  return ro_error_set(r->err, RO_ERR_INPUT, "%s:%d: [%s]: bad name (allowed: 1-%d letters, "
                      "digits, '_' or '-')", r->ini->path, ro_ini_section_line(r->ini, sec),
                      sec, VEH_NAME - 1);
}

/* A number from [sec] key with a range; absent: dflt unless required. */
static ro_status num(rd *r, const char *sec, const char *key, int req, double dflt, ro_range rg,
                     double *v)
{
  return ro_ini_get_double(r->ini, sec, key, req, dflt, rg, v, r->err);
}

/* Up to n numbers separated by commas or blanks; exactly n required. */
static ro_status vec(rd *r, const ro_ini_entry *e, int n, double *out)
{
  char buf[512];
  snprintf(buf, sizeof buf, "%s", e->value);
  int k = 0;
  for (char *t = strtok(buf, ", \t"); t; t = strtok(NULL, ", \t")) {
    if (k == n || ro_parse_double(t, &out[k]) || !isfinite(out[k]))
      return ro_ini_error(r->ini, e, r->err, "'%s': expected %d numbers separated by commas", e->value, n);
    k++;
  }
  if (k != n) return ro_ini_error(r->ini, e, r->err, "'%s': expected %d numbers separated by commas", e->value, n);
  return RO_OK;
}

/* Index of a named body / contact; -1 if none. */
static int body_index(const ro_vehicle_spec *s, const char *n)
{
  for (int b = 0; b < s->nbody; b++)
    if (strcmp(s->body[b].name, n) == 0) return b;
  return -1;
}
static int contact_index(const ro_vehicle_spec *s, const char *n)
{
  for (int k = 0; k < s->ncontact; k++)
    if (strcmp(s->contact[k].name, n) == 0) return k;
  return -1;
}

/* ---- sections ---------------------------------------------------------------------- */

static ro_status read_vehicle(rd *r)
{
  static const char *const phys[] = {"consistent", "contract", NULL};
  ro_vehicle_spec *s = r->s;
  const char *name = NULL;
  ro_status st = ro_ini_get_string(r->ini, "vehicle", "name", 0, NULL, &name, r->err);
  if (st == RO_OK) snprintf(s->name, sizeof s->name, "%s", name ? name : "vehicle");
  static const char *const tr[] = {"full", "first-order", NULL};
  int p = VP_CONSISTENT, t = VT_FULL;
  if (st == RO_OK) st = ro_ini_get_choice(r->ini, "vehicle", "physics", 0, p, phys, &p, r->err);
  if (st == RO_OK) st = ro_ini_get_choice(r->ini, "vehicle", "transport", 0, t, tr, &t, r->err);
  s->physics = p, s->transport = t;
  return st;
}

/* A key of the other contact model given: an error. */
static ro_status foreign_keys(rd *r, const char *sec, const char *const *keys, const char *mdl)
{
  for (int i = 0; keys[i]; i++) {
    const ro_ini_entry *e = ro_ini_find(r->ini, sec, keys[i]);
    if (e) return ro_ini_error(r->ini, e, r->err, "not a key of model = %s (allowed only with "
                               "model = %s)", mdl, strcmp(mdl, "cone") == 0 ? "profile" : "cone");
  }
  return RO_OK;
}

/* model = profile: the contact setup from the keys (SI units, converted to the contact
 * search's mm) and its smoothed tables (docs/contact.md section 8). */
static ro_status read_profile(rd *r, const char *sec, veh_contact *C)
{
  ro_contact_setup cs;
  ro_contact_setup_default(&cs);
  double ti = tan(cs.incline), g = 1.435, gd = 0.014, fb = 1.36, r0 = 0.46, w = 5e-4, h = 5e-5;
  ro_status st = ro_contact_profile_key(r->ini, sec, "wheel", "s1002", cs.wheel, r->err);
  if (st == RO_OK) st = ro_contact_profile_key(r->ini, sec, "rail", "uic60", cs.rail, r->err);
  if (st == RO_OK) st = num(r, sec, "inclination", 0, ti, ro_range_closed(0, 0.1), &ti);
  if (st == RO_OK) st = num(r, sec, "gauge", 0, g, ro_range_closed(1.0, 2.0), &g);
  if (st == RO_OK) st = num(r, sec, "gauge_depth", 0, gd, ro_range_closed(0, 0.03), &gd);
  if (st == RO_OK) st = num(r, sec, "flange_back", 0, fb, ro_range_closed(0.9, 1.9), &fb);
  if (st == RO_OK) st = num(r, sec, "r0", 0, r0, ro_range_closed(0.1, 1.0), &r0);
  if (st == RO_OK) st = num(r, sec, "smoothing", 0, w, ro_range_closed(0, 0.005), &w);
  if (st == RO_OK) st = num(r, sec, "step", 0, h, ro_range_closed(2e-5, 2e-4), &h);
  cs.incline = atan(ti), cs.gauge = 1e3 * g, cs.gauge_depth = 1e3 * gd;
  cs.flange_back = 1e3 * fb, cs.r0 = 1e3 * r0;
  if (st == RO_OK && r->tables &&
      (st = ro_contact_smooth_build(&cs, 1e3 * h, 1e3 * w, &C->prof, r->err)) != RO_OK) {
    char msg[RO_ERROR_LEN];
    snprintf(msg, sizeof msg, "%s", r->err ? r->err->msg : "");
    if (st != RO_ERR_NOMEM) st = RO_ERR_INPUT;  /* profiles that do not make a table */
    ro_error_set(r->err, st, "%s:%d: [%s] model: profile contact tables: %s", r->ini->path,
                 C->line, sec, msg);
  }
  ro_contact_setup_clear(&cs);
  return st;
}

/* model = cone: the cone + flange keys (MODEL.md 4). */
static ro_status read_cone(rd *r, const char *sec, veh_contact *C)
{
  ro_status st = num(r, sec, "lambda", 1, 0, ro_range_closed(0.01, 0.5), &C->lambda);
  if (st == RO_OK) st = num(r, sec, "w_f", 0, 0.0005, ro_range_left_open(0, 0.01), &C->w_f);
  return st;
}

static ro_status read_contact(rd *r, const char *sec, const char *name)
{
  static const char *const models[] = {"cone", "profile", NULL};
  ro_vehicle_spec *s = r->s;
  if (s->ncontact == VEH_MAX_CONTACT)
    return ro_error_set(r->err, RO_ERR_INPUT, "%s: more than %d [contact] sections", r->ini->path, VEH_MAX_CONTACT);
  veh_contact *C = &s->contact[s->ncontact++];
  if (!copy_name(C->name, name)) return name_error(r, sec);
  C->line = ro_ini_section_line(r->ini, sec);
  int mdl = VC_CONE;
  ro_status st = ro_ini_get_choice(r->ini, sec, "model", 0, VC_CONE, models, &mdl, r->err);
  C->model = mdl;
  if (st == RO_OK) st = foreign_keys(r, sec, mdl == VC_CONE ? keys_profile : keys_cone, models[mdl]);
  double gf = 70;
  if (st == RO_OK) st = num(r, sec, "b0", 0, 0.75, ro_range_closed(0.5, 1.0), &C->b0);
  if (st == RO_OK) st = num(r, sec, "gamma_f_deg", 0, 70, ro_range_closed(10, 89), &gf);
  C->gamma_f = gf * RO_PI / 180.0;
  if (st == RO_OK) st = mdl == VC_CONE ? read_cone(r, sec, C) : read_profile(r, sec, C);
  if (st == RO_OK) st = num(r, sec, "delta_f", 1, 0, ro_range_left_open(0, 0.1), &C->delta_f);
  if (st == RO_OK) st = num(r, sec, "f11", 1, 0, ro_range_closed(1e5, 1e9), &C->f11);
  if (st == RO_OK) st = num(r, sec, "f22", 1, 0, ro_range_closed(1e5, 1e9), &C->f22);
  if (st == RO_OK) st = num(r, sec, "f23", 1, 0, ro_range_closed(0, 1e7), &C->f23);
  if (st == RO_OK) st = num(r, sec, "f33", 1, 0, ro_range_closed(0, 1e5), &C->f33);
  if (st == RO_OK) st = num(r, sec, "mu", 1, 0, ro_range_left_open(0, 1), &C->mu);
  return st;
}

/* dofs = words among y z roll yaw. */
static ro_status read_dofs(rd *r, const char *sec, int dflt, int *dofs)
{
  static const char *const w[4] = {"y", "z", "roll", "yaw"};
  const ro_ini_entry *e = ro_ini_find(r->ini, sec, "dofs");
  *dofs = dflt;
  if (!e) return RO_OK;
  char buf[256];
  snprintf(buf, sizeof buf, "%s", e->value);
  *dofs = 0;
  for (char *t = strtok(buf, ", \t"); t; t = strtok(NULL, ", \t")) {
    int k = 0;
    while (k < 4 && strcmp(t, w[k]) != 0) k++;
    if (k == 4) return ro_ini_error(r->ini, e, r->err, "'%s' is not a DOF (allowed: y z roll yaw)", t);
    *dofs |= 1 << k;
  }
  return RO_OK;
}

static ro_status read_body(rd *r, const char *sec, const char *name)
{
  static const char *const kinds[] = {"carbody", "frame", "wheelset", NULL};
  ro_vehicle_spec *s = r->s;
  if (s->nbody == VEH_MAX_BODY)
    return ro_error_set(r->err, RO_ERR_INPUT, "%s: more than %d [body] sections", r->ini->path, VEH_MAX_BODY);
  veh_body *B = &s->body[s->nbody++];
  if (!copy_name(B->name, name)) return name_error(r, sec);
  B->line = ro_ini_section_line(r->ini, sec);
  B->contact = -1;
  int kind = 0;
  ro_status st = ro_ini_get_choice(r->ini, sec, "kind", 1, 0, kinds, &kind, r->err);
  B->kind = kind;
  /* physical ranges (docs/vehicle-file.md): 10 kg to 500 t; a wheelset's spin inertia
   * [1, 1e4] kg m^2 (0 dropped its gyroscopic moments silently) */
  ro_range mass = ro_range_closed(10, 5e5), inertia = ro_range_closed(0.1, 1e8);
  if (st == RO_OK) st = num(r, sec, "mass", 1, 0, mass, &B->m);
  if (st == RO_OK) st = num(r, sec, "Ixx", 1, 0, inertia, &B->I[0]);
  if (st == RO_OK)
    st = num(r, sec, "Iyy", 1, 0, kind == VB_WHEELSET ? ro_range_closed(1, 1e4) : inertia, &B->I[1]);
  if (st == RO_OK) st = num(r, sec, "Izz", 1, 0, inertia, &B->I[2]);
  if (st == RO_OK) st = num(r, sec, "x", 1, 0, ro_range_closed(-100, 100), &B->x);
  int ws = kind == VB_WHEELSET;
  ro_range hr = ws ? ro_range_closed(0.2, 0.7) : ro_range_left_open(0, 10);
  if (st == RO_OK) st = num(r, sec, ws ? "r0" : "height", 1, 0, hr, &B->h);
  const ro_ini_entry *e = ro_ini_find(r->ini, sec, ws ? "height" : "r0");
  if (st == RO_OK && e) st = ro_ini_error(r->ini, e, r->err, "not a key of a %s (use %s)", kinds[kind], ws ? "r0" : "height");
  e = ro_ini_find(r->ini, sec, "contact");
  if (st == RO_OK && ws && !e)
    st = ro_error_set(r->err, RO_ERR_INPUT, "%s:%d: [%s] contact: missing (required for a wheelset)", r->ini->path, B->line, sec);
  if (st == RO_OK && e && !ws) st = ro_ini_error(r->ini, e, r->err, "only a wheelset has a contact");
  if (st == RO_OK && e && (B->contact = contact_index(s, e->value)) < 0)
    st = ro_ini_error(r->ini, e, r->err, "'%s' names no [contact %s] section", e->value, e->value);
  if (st == RO_OK) st = read_dofs(r, sec, ws ? DOF_Y | DOF_YAW : DOF_Y | DOF_Z | DOF_ROLL | DOF_YAW, &B->dofs);
  return st;
}

/* Attachment points: `at` (vehicle coordinates: x, y, height above rail; both ends meet
 * there at rest) or `at_a` and `at_b` (each body's coordinates from its centre of mass,
 * x forward, y lateral, z up). */
static ro_status read_points(rd *r, const char *sec, veh_elem *E)
{
  const ro_vehicle_spec *s = r->s;
  const ro_ini_entry *at = ro_ini_find(r->ini, sec, "at"), *pa = ro_ini_find(r->ini, sec, "at_a"),
                     *pb = ro_ini_find(r->ini, sec, "at_b");
  double v[3];
  ro_status st = RO_OK;
  if (at && (pa || pb)) return ro_ini_error(r->ini, at, r->err, "give either at or at_a and at_b");
  if (at) {
    st = vec(r, at, 3, v);
    const veh_body *A = &s->body[E->a], *B = &s->body[E->b];
    E->pa[0] = v[0] - A->x, E->pa[1] = v[1], E->pa[2] = A->h - v[2];
    E->pb[0] = v[0] - B->x, E->pb[1] = v[1], E->pb[2] = B->h - v[2];
    return st;
  }
  if (!pa || !pb) {
    if (E->type == VE_ROTATIONAL) return RO_OK;
    return ro_error_set(r->err, RO_ERR_INPUT, "%s:%d: [%s] at: missing (required: at, or at_a and at_b)",
                        r->ini->path, E->line, sec);
  }
  st = vec(r, pa, 3, E->pa);
  if (st == RO_OK) st = vec(r, pb, 3, E->pb);
  E->pa[2] = -E->pa[2], E->pb[2] = -E->pb[2];
  return st;
}

static ro_status read_bodies(rd *r, const char *sec, veh_elem *E)
{
  const ro_ini_entry *e = ro_ini_find(r->ini, sec, "bodies");
  if (!e) return ro_error_set(r->err, RO_ERR_INPUT, "%s:%d: [%s] bodies: missing (required: two body names)",
                              r->ini->path, E->line, sec);
  char a[64], b[64], extra[8];
  if (sscanf(e->value, "%63s %63s %7s", a, b, extra) != 2)
    return ro_ini_error(r->ini, e, r->err, "'%s': expected two body names", e->value);
  E->a = body_index(r->s, a), E->b = body_index(r->s, b);
  if (E->a < 0 || E->b < 0)
    return ro_ini_error(r->ini, e, r->err, "'%s' names no [body %s] section", E->a < 0 ? a : b, E->a < 0 ? a : b);
  if (E->a == E->b) return ro_ini_error(r->ini, e, r->err, "an element joins two different bodies");
  return RO_OK;
}

static ro_status read_table(rd *r, const char *sec, veh_elem *E)
{
  const ro_ini_entry *e = ro_ini_find(r->ini, sec, "force");
  if (!e) return ro_error_set(r->err, RO_ERR_INPUT, "%s:%d: [%s] force: missing (required: "
                              "'deflection force' pairs, m and N)", r->ini->path, E->line, sec);
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", e->value);
  E->ntab = 0;
  for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
    char x[2];
    if (E->ntab == VEH_MAX_TAB || sscanf(t, "%lf %lf %1s", &E->td[E->ntab], &E->tf[E->ntab], x) != 2)
      return ro_ini_error(r->ini, e, r->err, "'%s': expected up to %d pairs 'deflection force' separated by commas",
                          t, VEH_MAX_TAB);
    E->ntab++;
  }
  return RO_OK;
}

static ro_status read_laws(rd *r, const char *sec, veh_elem *E)
{
  static const char *const kk[3] = {"kx", "ky", "kz"}, *const ck[3] = {"cx", "cy", "cz"};
  static const char *const axes[] = {"mean", "a", "b", NULL}, *const axs[] = {"roll", "yaw", NULL};
  ro_status st = RO_OK;
  if (E->type == VE_ROTATIONAL) {
    int ax = 0;
    st = ro_ini_get_choice(r->ini, sec, "axis", 1, 0, axs, &ax, r->err);
    E->axis = ax == 0 ? 0 : 2;
    if (st == RO_OK) st = num(r, sec, "k", 0, 0, ro_range_closed(0, 1e10), &E->kr);
    if (st == RO_OK) st = num(r, sec, "c", 0, 0, ro_range_closed(0, 1e10), &E->cr);
  }
  for (int i = 0; i < 3 && st == RO_OK && E->type != VE_ROTATIONAL; i++) {
    st = num(r, sec, kk[i], 0, 0, ro_range_closed(0, 1e10), &E->k[i]);
    if (st == RO_OK) st = num(r, sec, ck[i], 0, 0, ro_range_closed(0, 1e10), &E->c[i]);
  }
  int a = AX_MEAN;
  if (st == RO_OK) st = ro_ini_get_choice(r->ini, sec, "axes", 0, a, axes, &a, r->err);
  E->axes = a;
  if (st == RO_OK && E->type == VE_BUMPSTOP) {
    st = num(r, sec, "gap", 1, 0, ro_range_left_open(0, 0.5), &E->gap);
    if (st == RO_OK) st = num(r, sec, "smoothing", 0, 0.0005, ro_range_left_open(0, 0.01), &E->wsm);
    if (st == RO_OK) st = read_table(r, sec, E);
  }
  return st;
}

/* The mirror twin (y -> -y) of the element just read, after it; the element at +y is
 * named NAME.p, its twin NAME.m. */
static ro_status mirror(rd *r, const char *sec, veh_elem *E)
{
  ro_vehicle_spec *s = r->s;
  if (E->pa[1] == 0.0 && E->pb[1] == 0.0)
    return ro_error_set(r->err, RO_ERR_INPUT, "%s:%d: [%s] mirror: the element lies on the centre line (y = 0)",
                        r->ini->path, E->line, sec);
  if (s->nelem == VEH_MAX_ELEM)
    return ro_error_set(r->err, RO_ERR_INPUT, "%s: more than %d elements", r->ini->path, VEH_MAX_ELEM);
  if (E->pa[1] < 0) E->pa[1] = -E->pa[1], E->pb[1] = -E->pb[1];
  veh_elem *M = &s->elem[s->nelem++];
  *M = *E;
  M->pa[1] = -E->pa[1], M->pb[1] = -E->pb[1];
  M->mirror = 1;
  char base[VEH_NAME];
  snprintf(base, sizeof base, "%s", E->name);
  if (strlen(base) + 2 >= VEH_NAME) return name_error(r, sec);
  snprintf(E->name, VEH_NAME, "%s.p", base);
  snprintf(M->name, VEH_NAME, "%s.m", base);
  return RO_OK;
}

static ro_status read_element(rd *r, const char *sec, const char *name)
{
  static const char *const types[] = {"spring", "rotational", "bumpstop", NULL};
  ro_vehicle_spec *s = r->s;
  if (s->nelem == VEH_MAX_ELEM)
    return ro_error_set(r->err, RO_ERR_INPUT, "%s: more than %d elements", r->ini->path, VEH_MAX_ELEM);
  veh_elem *E = &s->elem[s->nelem++];
  if (!copy_name(E->name, name)) return name_error(r, sec);
  E->line = ro_ini_section_line(r->ini, sec);
  int t = 0, mir = 0;
  static const char *const yn[] = {"no", "yes", NULL};
  ro_status st = ro_ini_get_choice(r->ini, sec, "type", 1, 0, types, &t, r->err);
  E->type = t;
  if (st == RO_OK) st = read_bodies(r, sec, E);
  if (st == RO_OK) st = read_points(r, sec, E);
  if (st == RO_OK) st = read_laws(r, sec, E);
  if (st == RO_OK) st = ro_ini_get_choice(r->ini, sec, "mirror", 0, 0, yn, &mir, r->err);
  if (st == RO_OK && mir) st = mirror(r, sec, E);
  return st;
}

static ro_status read_point(rd *r, const char *sec, const char *name)
{
  ro_vehicle_spec *s = r->s;
  if (s->npoint == VEH_MAX_POINT)
    return ro_error_set(r->err, RO_ERR_INPUT, "%s: more than %d [point] sections", r->ini->path, VEH_MAX_POINT);
  veh_point *P = &s->point[s->npoint++];
  if (!copy_name(P->name, name)) return name_error(r, sec);
  P->line = ro_ini_section_line(r->ini, sec);
  const ro_ini_entry *b = ro_ini_find(r->ini, sec, "body"), *at = ro_ini_find(r->ini, sec, "at");
  if (!b || !at)
    return ro_error_set(r->err, RO_ERR_INPUT, "%s:%d: [%s] %s: missing (required)", r->ini->path, P->line,
                        sec, b ? "at" : "body");
  if ((P->body = body_index(s, b->value)) < 0)
    return ro_ini_error(r->ini, b, r->err, "'%s' names no [body] section", b->value);
  double v[3];
  ro_status st = vec(r, at, 3, v);
  const veh_body *B = &s->body[P->body];
  P->p[0] = v[0] - B->x, P->p[1] = v[1], P->p[2] = B->h - v[2];
  return st;
}

/* Sections of one kind, in file order. */
static ro_status read_kind(rd *r, int kind)
{
  ro_status st = RO_OK;
  for (ro_int i = 0; i < r->ini->nsec && st == RO_OK; i++) {
    const char *sec = r->ini->sec_name[i], *name;
    if (section_kind(sec, &name) != kind) continue;
    if (kind == 1) st = read_contact(r, sec, name);
    if (kind == 2) st = read_body(r, sec, name);
    if (kind == 3) st = read_element(r, sec, name);
    if (kind == 4) st = read_point(r, sec, name);
  }
  return st;
}

static ro_status car_body(rd *r)
{
  ro_vehicle_spec *s = r->s;
  const ro_ini_entry *e = ro_ini_find(r->ini, "vehicle", "car_body");
  s->car = -1;
  for (int b = 0; b < s->nbody && !e; b++)
    if (s->body[b].kind == VB_CARBODY) s->car = b;
  if (e && ((s->car = body_index(s, e->value)) < 0 || s->body[s->car].kind != VB_CARBODY))
    return ro_ini_error(r->ini, e, r->err, "'%s' names no [body] of kind carbody", e->value);
  return RO_OK;
}

static ro_status parse(rd *r)
{
  if (!ro_ini_has_section(r->ini, "vehicle"))
    return ro_error_set(r->err, RO_ERR_INPUT, "%s:1: [vehicle]: missing (a vehicle file starts with [vehicle])",
                        r->ini->path);
  ro_status st = schema(r);
  if (st == RO_OK) st = read_vehicle(r);
  for (int k = 1; k <= 4 && st == RO_OK; k++) st = read_kind(r, k);
  if (st == RO_OK) st = car_body(r);
  if (st == RO_OK) st = veh_spec_check(r->s, r->err);
  return st;
}

/* Read a vehicle file, with or without the profile contact tables. */
static ro_status load(const char *path, int tables, ro_vehicle_spec **out, ro_error *err)
{
  *out = NULL;
  ro_vehicle_spec *s = ro_calloc(1, sizeof *s);
  if (!s) return ro_error_set(err, RO_ERR_NOMEM, "vehicle: out of memory");
  snprintf(s->path, sizeof s->path, "%s", path);
  rd r = {NULL, s, err, tables};
  ro_status st = ro_ini_load(path, &r.ini, err);
  if (st == RO_OK) st = parse(&r);
  ro_ini_free(r.ini);
  if (st != RO_OK) {
    ro_free(s);
    return st;
  }
  *out = s;
  return RO_OK;
}

ro_status ro_vehicle_spec_load(const char *path, ro_vehicle_spec **out, ro_error *err)
{
  return load(path, 1, out, err);
}

ro_status ro_vehicle_spec_load_checks(const char *path, ro_vehicle_spec **out, ro_error *err)
{
  return load(path, 0, out, err);
}

void ro_vehicle_spec_free(ro_vehicle_spec *s) { ro_free(s); }

const char *ro_vehicle_spec_name(const ro_vehicle_spec *s) { return s ? s->name : NULL; }

ro_status ro_vehicle_load(const char *path, double v, ro_model **out, ro_error *err)
{
  ro_vehicle_spec *s = NULL;
  *out = NULL;
  ro_status st = ro_vehicle_spec_load(path, &s, err);
  if (st == RO_OK) st = ro_vehicle_create(s, v, out, err);
  ro_vehicle_spec_free(s);
  return st;
}

int ro_vehicle_file_is_elements(const char *path)
{
  FILE *fp = NULL;
  if (ro_fopen_regular_(path, &fp, NULL) != RO_OK) return -1;
  char line[1024];
  int veh = 0, body = 0;
  while (!(veh && body) && fgets(line, sizeof line, fp)) {
    const char *p = line;
    while (isspace((unsigned char)*p)) p++;
    veh |= strncmp(p, "[vehicle]", 9) == 0;
    body |= strncmp(p, "[body ", 6) == 0;
  }
  fclose(fp);
  return veh && body;
}
