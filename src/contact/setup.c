/* A wheelset on its track: defaults (S1002 on UIC60 1:40) and contact files (INI,
 * docs/contact.md section 6). */
#include "contact/contact_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "railopt/ini.h"

void ro_contact_setup_default(ro_contact_setup *s)
{
  memset(s, 0, sizeof *s);
  for (int k = 0; k < 2; k++) {
    ro_profile_s1002(&s->wheel[k]);
    ro_profile_uic60(&s->rail[k]);
  }
  s->incline = atan(1.0 / 40.0);
  s->gauge = 1435.0, s->gauge_depth = 14.0;
  s->flange_back = 1360.0, s->s_back = -70.0, s->r0 = 460.0;
  s->load = 100000.0, s->E = 210000.0, s->nu = 0.28, s->umax = 10.0;
}

void ro_contact_setup_clear(ro_contact_setup *s)
{
  if (!s) return;
  for (int k = 0; k < 2; k++) {
    ro_profile_clear(&s->wheel[k]);
    ro_profile_clear(&s->rail[k]);
  }
}

ro_status ro_contact_profile_key(const ro_ini *ini, const char *sec, const char *key,
                                 const char *builtin, ro_profile p[2], ro_error *err)
{
  const char *v;
  ro_status st = ro_ini_get_string(ini, sec, key, 0, builtin, &v, err);
  if (st != RO_OK || strcmp(v, builtin) == 0) return st;
  if (strcmp(v, "s1002") == 0 || strcmp(v, "uic60") == 0)
    return ro_ini_error(ini, ro_ini_find(ini, sec, key), err,
                        "'%s' is not a %s profile (allowed %s or a CSV file)", v, key, builtin);
  char path[4096];
  const char *slash = strrchr(ini->path, '/');
  if (v[0] == '/' || !slash) snprintf(path, sizeof path, "%s", v);
  else snprintf(path, sizeof path, "%.*s/%s", (int)(slash - ini->path), ini->path, v);
  /* the same table on both sides, each side owning its knots */
  if ((st = ro_profile_load_csv(path, &p[0], err)) == RO_OK)
    st = ro_profile_load_csv(path, &p[1], err);
  if (st == RO_ERR_IO) {
    char msg[RO_ERROR_LEN];
    snprintf(msg, sizeof msg, "%s", err ? err->msg : "");
    const ro_ini_entry *e = ro_ini_find(ini, sec, key);
    ro_error_set(err, RO_ERR_IO, "%s:%d: %s: %s (allowed %s or a CSV file)", ini->path,
                 e ? e->line : 0, key, msg, builtin);
  }
  return st;
}

/* The numeric keys of [contact]. */
static ro_status numbers(const ro_ini *ini, ro_contact_setup *s, ro_error *err)
{
  static const char *const key[] = {"inclination", "gauge", "gauge_depth", "flange_back",
                                    "s_back", "r0", "load", "E", "nu", "umax"};
  const ro_range range[] = {ro_range_closed(0, 0.1), ro_range_closed(1000, 2000),
                            ro_range_closed(0, 30), ro_range_closed(900, 1900),
                            ro_range_closed(-100, 0), ro_range_closed(100, 1000),
                            ro_range_left_open(0, 1e6), ro_range_left_open(0, 1e7),
                            ro_range_closed(0, 0.5), ro_range_left_open(0, 30)};
  double tan_inc = tan(s->incline);
  double *val[] = {&tan_inc, &s->gauge, &s->gauge_depth, &s->flange_back, &s->s_back,
                   &s->r0, &s->load, &s->E, &s->nu, &s->umax};
  for (int i = 0; i < 10; i++) {
    ro_status st = ro_ini_get_double(ini, "contact", key[i], 0, *val[i], range[i], val[i], err);
    if (st != RO_OK) return st;
  }
  s->incline = atan(tan_inc);
  return RO_OK;
}

ro_status ro_contact_setup_load(const char *path, ro_contact_setup *s, ro_error *err)
{
  static const ro_ini_key schema[] = {
      {"contact", "wheel"}, {"contact", "rail"}, {"contact", "inclination"},
      {"contact", "gauge"}, {"contact", "gauge_depth"}, {"contact", "flange_back"},
      {"contact", "s_back"}, {"contact", "r0"}, {"contact", "load"}, {"contact", "E"},
      {"contact", "nu"}, {"contact", "umax"}};
  ro_contact_setup_default(s);
  ro_ini *ini = NULL;
  ro_status st = ro_ini_load(path, &ini, err);
  if (st != RO_OK) return st;
  st = ro_ini_check_keys(ini, schema, 12, err);
  if (st == RO_OK) st = ro_contact_profile_key(ini, "contact", "wheel", "s1002", s->wheel, err);
  if (st == RO_OK) st = ro_contact_profile_key(ini, "contact", "rail", "uic60", s->rail, err);
  if (st == RO_OK) st = numbers(ini, s, err);
  ro_ini_free(ini);
  if (st != RO_OK) ro_contact_setup_clear(s);
  return st;
}
