/* The files of sweep folders (report.h; docs/cluster.md): shard.json written and read,
 * and the records of one or more folders (the shards of one split) collected into one
 * set. */
#include "railopt/report.h"
#include "railopt/alloc.h"
#include "util/util_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Version of shard.json. */
#define SHARD_VERSION 1

/* The id of a problem file: its name without ".ini". */
static void file_id(const char *file, char *id, size_t len)
{
  size_t n = strlen(file);
  snprintf(id, len, "%.*s", (int)(n > 4 ? n - 4 : n), file);
}

ro_status ro_shard_write(const char *dir, const char *problems, const ro_case_list *all,
                         int k, int n, ro_error *err)
{
  cJSON *o = cJSON_CreateObject();
  cJSON *cases = o ? cJSON_AddArrayToObject(o, "cases") : NULL;
  cJSON *sel = o ? cJSON_AddArrayToObject(o, "selected") : NULL;
  for (ro_int i = 0; cases && sel && i < all->n; i++) {
    char id[128];
    file_id(all->file[i], id, sizeof id);
    cJSON_AddItemToArray(cases, cJSON_CreateString(id));
    if (ro_shard_contains(k, n, i)) cJSON_AddItemToArray(sel, cJSON_CreateString(id));
  }
  if (!cases || !sel) {
    cJSON_Delete(o);
    return ro_error_set(err, RO_ERR_NOMEM, "shard.json: out of memory");
  }
  cJSON_AddStringToObject(o, "railopt", "sweep shard");
  cJSON_AddNumberToObject(o, "version", SHARD_VERSION);
  cJSON_AddStringToObject(o, "problems", problems);
  cJSON_AddNumberToObject(o, "shard", k);
  cJSON_AddNumberToObject(o, "of", n);
  char path[RO_PATH_LEN + 32];
  snprintf(path, sizeof path, "%s/shard.json", dir);
  ro_status st = ro_json_write_(path, o, err);
  cJSON_Delete(o);
  return st;
}

/* shard.json of one folder. */
typedef struct shard {
  cJSON *json;
  const cJSON *cases, *selected;
  int k, n;
} shard;

static ro_status shard_read(const char *dir, shard *s, ro_error *err)
{
  char path[RO_PATH_LEN + 32];
  snprintf(path, sizeof path, "%s/shard.json", dir);
  ro_status st = ro_json_read_(path, &s->json, err);
  if (st == RO_ERR_NOMEM) return st;
  if (st != RO_OK)
    return ro_error_set(err, RO_ERR_INPUT, "%s: not a sweep folder (no readable shard.json: 'railopt sweep -o' writes one)", dir);
  const cJSON *k = cJSON_GetObjectItemCaseSensitive(s->json, "shard");
  const cJSON *n = cJSON_GetObjectItemCaseSensitive(s->json, "of");
  s->cases = cJSON_GetObjectItemCaseSensitive(s->json, "cases");
  s->selected = cJSON_GetObjectItemCaseSensitive(s->json, "selected");
  if (!cJSON_IsNumber(k) || !cJSON_IsNumber(n) || !cJSON_IsArray(s->cases) || !cJSON_IsArray(s->selected))
    return ro_error_set(err, RO_ERR_INPUT, "%s: not a sweep shard description (keys shard, of, cases, selected)", path);
  s->k = k->valueint, s->n = n->valueint;
  return RO_OK;
}

static int cmp_str(const void *a, const void *b)
{
  return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* The ids a report covers, sorted: the whole case list (complete) or the union of the
 * folders' selections.  ids[] point into the shards' JSON. */
static ro_status expected_ids(const shard *sh, int nsh, int complete, const char ***ids,
                              ro_int *nid, ro_error *err)
{
  ro_int cap = 0;
  for (int d = 0; d < nsh; d++) cap += cJSON_GetArraySize(complete ? sh[0].cases : sh[d].selected);
  *ids = ro_calloc((size_t)cap + 1, sizeof(char *));
  if (!*ids) return ro_error_set(err, RO_ERR_NOMEM, "merge: out of memory");
  *nid = 0;
  for (int d = 0; d < (complete ? 1 : nsh); d++) {
    const cJSON *arr = complete ? sh[0].cases : sh[d].selected, *it;
    cJSON_ArrayForEach(it, arr)
      if (cJSON_IsString(it)) (*ids)[(*nid)++] = it->valuestring;
  }
  qsort(*ids, (size_t)*nid, sizeof(char *), cmp_str);
  for (ro_int i = 1; i < *nid; i++)
    if (strcmp((*ids)[i], (*ids)[i - 1]) == 0)
      return ro_error_set(err, RO_ERR_INPUT, "merge: case %s is selected by two of the folders", (*ids)[i]);
  return RO_OK;
}

/* The folders must describe one split of one case list. */
static ro_status check_split(const char *const *dirs, const shard *sh, int nsh, ro_error *err)
{
  for (int d = 1; d < nsh; d++)
    if (sh[d].n != sh[0].n || !cJSON_Compare(sh[d].cases, sh[0].cases, 1))
      return ro_error_set(err, RO_ERR_INPUT, "merge: %s and %s are not shards of one split of one case list"
                          " (shard.json: of = %d and %d, or different cases)", dirs[0], dirs[d], sh[0].n, sh[d].n);
  return RO_OK;
}

/* Number of shards 1..n of the split that none of the folders holds. */
static ro_int shards_missing(const shard *sh, int nsh)
{
  ro_int missing = 0;
  for (int k = 1; k <= sh[0].n; k++) {
    int found = 0;
    for (int d = 0; d < nsh && !found; d++) found = sh[d].k == k || sh[d].n == 1;
    missing += !found;
  }
  return missing;
}

/* The record of case id from the one folder that has it ("missing" if none). */
static ro_status find_record(const char *const *dirs, int ndirs, const char *id,
                             ro_sweep_case *c, ro_error *err)
{
  char path[RO_PATH_LEN + 200];
  int found = -1;
  for (int d = 0; d < ndirs; d++) {
    snprintf(path, sizeof path, "%s/cases/%s/record.json", dirs[d], id);
    if (access(path, F_OK) != 0) continue;
    if (found >= 0)
      return ro_error_set(err, RO_ERR_INPUT, "merge: case %s has a record in %s and in %s", id, dirs[found], dirs[d]);
    ro_status st = ro_sweep_case_read(path, c, err);
    if (st != RO_OK) return st;
    found = d;
  }
  if (found >= 0) return RO_OK;
  ro_sweep_case_init(c);
  snprintf(c->id, sizeof c->id, "%s", id);
  snprintf(c->file, sizeof c->file, "%s.ini", id);
  snprintf(c->status, sizeof c->status, "missing");
  snprintf(c->message, sizeof c->message, "no record in any of the folders");
  return RO_OK;
}

static ro_status collect(const char *const *dirs, int ndirs, int complete, shard *sh,
                         ro_sweep_set *set, ro_error *err)
{
  for (int d = 0; d < ndirs; d++) {
    ro_status st = shard_read(dirs[d], &sh[d], err);
    if (st != RO_OK) return st;
  }
  ro_status st = check_split(dirs, sh, ndirs, err);
  const char **ids = NULL;
  ro_int nid = 0;
  if (st == RO_OK) st = expected_ids(sh, ndirs, complete, &ids, &nid, err);
  if (st == RO_OK && !(set->c = ro_calloc((size_t)nid + 1, sizeof(ro_sweep_case))))
    st = ro_error_set(err, RO_ERR_NOMEM, "merge: out of memory");
  for (ro_int i = 0; st == RO_OK && i < nid; i++) {
    st = find_record(dirs, ndirs, ids[i], &set->c[i], err);
    set->n += st == RO_OK;
  }
  if (st == RO_OK && complete) set->nshards_missing = shards_missing(sh, ndirs);
  ro_free(ids);
  return st;
}

ro_status ro_sweep_collect(const char *const *dirs, int ndirs, int complete,
                           ro_sweep_set *set, ro_error *err)
{
  memset(set, 0, sizeof *set);
  if (ndirs < 1) return ro_error_set(err, RO_ERR_INPUT, "merge: no folders given");
  shard *sh = ro_calloc((size_t)ndirs, sizeof(shard));
  if (!sh) return ro_error_set(err, RO_ERR_NOMEM, "merge: out of memory");
  ro_status st = collect(dirs, ndirs, complete, sh, set, err);
  for (int d = 0; d < ndirs; d++) cJSON_Delete(sh[d].json);
  ro_free(sh);
  if (st != RO_OK) ro_sweep_set_clear(set);
  return st;
}

void ro_sweep_set_clear(ro_sweep_set *set)
{
  if (!set) return;
  ro_free(set->c);
  memset(set, 0, sizeof *set);
}
