/* The sorted problem files of a folder and their round-robin split into shards
 * (problem.h; docs/cluster.md, "Shards"). */
#include "railopt/problem.h"
#include "railopt/alloc.h"

#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

static int is_problem_file(const char *name)
{
  size_t n = strlen(name);
  return name[0] != '.' && n > 4 && strcmp(name + n - 4, ".ini") == 0;
}

static int cmp_str(const void *a, const void *b)
{
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Append a copy of name to l (capacity *cap). */
static ro_status push(ro_case_list *l, ro_int *cap, const char *name, ro_error *err)
{
  if (l->n == *cap) {
    ro_int nc = *cap ? 2 * *cap : 32;
    char **f = ro_realloc(l->file, sizeof(char *) * (size_t)nc);
    if (!f) return ro_error_set(err, RO_ERR_NOMEM, "case list: out of memory");
    l->file = f, *cap = nc;
  }
  if (!(l->file[l->n] = ro_strdup(name))) return ro_error_set(err, RO_ERR_NOMEM, "case list: out of memory");
  l->n++;
  return RO_OK;
}

ro_status ro_case_list_read(const char *dir, ro_case_list *out, ro_error *err)
{
  out->n = 0;
  out->file = NULL;
  DIR *d = opendir(dir);
  if (!d) return ro_error_set(err, RO_ERR_IO, "%s: cannot read the folder: %s", dir, strerror(errno));
  ro_int cap = 0;
  ro_status st = RO_OK;
  for (struct dirent *e = readdir(d); e && st == RO_OK; e = readdir(d))
    if (is_problem_file(e->d_name)) st = push(out, &cap, e->d_name, err);
  closedir(d);
  if (st == RO_OK && out->n == 0)
    st = ro_error_set(err, RO_ERR_INPUT, "%s: no problem files (allowed: a folder with *.ini files)", dir);
  if (st != RO_OK) {
    ro_case_list_clear(out);
    return st;
  }
  qsort(out->file, (size_t)out->n, sizeof(char *), cmp_str);
  return RO_OK;
}

void ro_case_list_clear(ro_case_list *l)
{
  if (!l) return;
  for (ro_int i = 0; i < l->n; i++) ro_free(l->file[i]);
  ro_free(l->file);
  l->n = 0;
  l->file = NULL;
}

int ro_shard_contains(int k, int n, ro_int index)
{
  return n >= 1 && k >= 1 && k <= n && index >= 0 && index % n == k - 1;
}

ro_status ro_shard_parse(const char *text, int *k, int *n, ro_error *err)
{
  char *end;
  long a = strtol(text, &end, 10), b = 0;
  int ok = end != text && *end == '/';
  if (ok) {
    const char *t = end + 1;
    b = strtol(t, &end, 10);
    ok = end != t && *end == '\0';
  }
  if (!ok || b < 1 || b > 100000 || a < 1 || a > b)
    return ro_error_set(err, RO_ERR_INPUT, "shard '%s': bad value (allowed K/N with 1 <= K <= N <= 100000)", text);
  *k = (int)a, *n = (int)b;
  return RO_OK;
}
