/* JSON files: read a whole file and parse it, or write a tree atomically
 * (util_impl.h). */
#include "util/util_impl.h"
#include "railopt/alloc.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

/* The whole file as a NUL-terminated string in *out (ro_free). */
static ro_status slurp(const char *path, char **out, ro_error *err)
{
  *out = NULL;
  FILE *fp = fopen(path, "rb");
  if (!fp) return ro_error_set(err, RO_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
  size_t cap = 4096, n = 0;
  char *buf = ro_malloc(cap);
  while (buf) {
    n += fread(buf + n, 1, cap - 1 - n, fp);
    if (n < cap - 1) break;
    char *nb = ro_realloc(buf, cap * 2);
    if (!nb) ro_free(buf);
    buf = nb, cap *= 2;
  }
  int bad = ferror(fp);
  fclose(fp);
  if (!buf) return ro_error_set(err, RO_ERR_NOMEM, "%s: out of memory", path);
  if (bad) {
    ro_free(buf);
    return ro_error_set(err, RO_ERR_IO, "%s: read error", path);
  }
  buf[n] = '\0';
  *out = buf;
  return RO_OK;
}

ro_status ro_json_read_(const char *path, cJSON **out, ro_error *err)
{
  char *txt;
  *out = NULL;
  ro_status st = slurp(path, &txt, err);
  if (st != RO_OK) return st;
  *out = cJSON_Parse(txt);
  ro_free(txt);
  if (!*out) return ro_error_set(err, RO_ERR_INPUT, "%s: not valid JSON", path);
  return RO_OK;
}

ro_status ro_json_write_(const char *path, const cJSON *o, ro_error *err)
{
  char *txt = cJSON_Print(o);
  if (!txt) return ro_error_set(err, RO_ERR_NOMEM, "%s: out of memory", path);
  ro_afile *f;
  ro_status st = ro_afile_open(path, &f, err);
  if (st == RO_OK) {
    fprintf(f->fp, "%s\n", txt);
    st = ro_afile_commit(f, err);
  }
  cJSON_free(txt);
  return st;
}
