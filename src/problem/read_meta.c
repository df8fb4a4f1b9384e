/* [problem] and [output] of a problem file (docs/problem-file.md). */
#include "problem_impl.h"

#include <ctype.h>
#include <stdio.h>
#include <string.h>

/* A problem name is used in paths: letters, digits, '.', '_', '-', not starting with '.'. */
static int name_ok(const char *s)
{
  if (!*s || *s == '.') return 0;
  for (; *s; s++)
    if (!(isalnum((unsigned char)*s) || *s == '.' || *s == '_' || *s == '-')) return 0;
  return 1;
}

/* Default name: the file name without its folder and a trailing ".ini". */
static void name_from_path(const char *path, char *name, size_t len)
{
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  size_t n = strlen(base);
  if (n > 4 && strcmp(base + n - 4, ".ini") == 0) n -= 4;
  if (n >= len) n = len - 1;
  memcpy(name, base, n);
  name[n] = '\0';
}

static ro_status read_name(ro_pb_reader *rd)
{
  ro_problem *p = rd->p;
  const ro_ini_entry *e = ro_ini_find(rd->ini, "problem", "name");
  if (!e) {
    name_from_path(p->path, p->name, sizeof p->name);
    if (!name_ok(p->name)) snprintf(p->name, sizeof p->name, "problem");
    return RO_OK;
  }
  if (!name_ok(e->value))
    return ro_ini_error(rd->ini, e, rd->err,
                        "'%s' is not a valid name (allowed: letters, digits, '.', '_', '-', "
                        "not starting with '.')", e->value);
  return ro_pb_copy(rd, e, p->name, sizeof p->name);
}

ro_status ro_pb_read_meta(ro_pb_reader *rd)
{
  ro_problem *p = rd->p;
  const ro_ini *ini = rd->ini;
  ro_status st = read_name(rd);
  if (st == RO_OK)
    st = ro_ini_get_int(ini, "problem", "case", 0, 0, 0, 9999, &p->case_number, rd->err);
  if (st == RO_OK && ro_ini_find(ini, "problem", "l0_printed"))
    st = ro_ini_get_double(ini, "problem", "l0_printed", 1, 0.0, ro_range_gt(0.0),
                           &p->l0_printed, rd->err);
  if (st == RO_OK)
    st = ro_ini_get_int(ini, "problem", "type_printed", 0, 0, 1, 5, &p->type_printed, rd->err);
  const ro_ini_entry *e = ro_ini_find(ini, "problem", "description");
  if (st == RO_OK && e) st = ro_pb_copy(rd, e, p->description, sizeof p->description);
  return st;
}

ro_status ro_pb_read_output(ro_pb_reader *rd)
{
  ro_problem *p = rd->p;
  const ro_ini_entry *e = ro_ini_find(rd->ini, "output", "dir");
  if (!e) {
    snprintf(p->output_dir, sizeof p->output_dir, "out/%s", p->name);
    return RO_OK;
  }
  if (e->value[0] == '\0')
    return ro_ini_error(rd->ini, e, rd->err, "empty folder name (allowed: a folder path)");
  return ro_pb_join(rd, e, p->output_dir, sizeof p->output_dir);
}
