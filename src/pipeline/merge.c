/* Merging the shards of one split into one folder (sweep.h; docs/cluster.md): the
 * records collected (ro_sweep_collect, report.h) and written again with one shard.json
 * and the report. */
#include "railopt/sweep.h"
#include "railopt/alloc.h"
#include "railopt/report.h"
#include "pipeline/sweep_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* out/cases/<id>/record.json for every record that exists. */
static ro_status copy_records(const char *out, const ro_sweep_set *set, ro_error *err)
{
  char dir[RO_PATH_LEN + 100], path[RO_PATH_LEN + 200];
  for (ro_int i = 0; i < set->n; i++) {
    const ro_sweep_case *c = &set->c[i];
    if (strcmp(c->status, "missing") == 0) continue;
    snprintf(dir, sizeof dir, "%s/cases/%s", out, c->id);
    snprintf(path, sizeof path, "%s/record.json", dir);
    ro_status st = ro_mkdir_p(dir, err);
    if (st == RO_OK) st = ro_sweep_case_write(path, c, err);
    if (st != RO_OK) return st;
  }
  return RO_OK;
}

/* The merged folder's shard.json: every case of the split, as shard 1 of 1. */
static ro_status merged_shard(const char *out, const ro_sweep_set *set, ro_error *err)
{
  ro_case_list all = {0, NULL};
  all.file = ro_calloc((size_t)set->n + 1, sizeof(char *));
  if (!all.file) return ro_error_set(err, RO_ERR_NOMEM, "merge: out of memory");
  ro_status st = RO_OK;
  for (ro_int i = 0; i < set->n && st == RO_OK; i++, all.n++) {
    char f[80];
    snprintf(f, sizeof f, "%s.ini", set->c[i].id);
    if (!(all.file[i] = ro_strdup(f))) st = ro_error_set(err, RO_ERR_NOMEM, "merge: out of memory");
  }
  if (st == RO_OK) st = ro_shard_write(out, "(merged)", &all, 1, 1, err);
  ro_case_list_clear(&all);
  return st;
}

void ro_sweep_info_count_(const ro_sweep_set *set, ro_sweep_info *info)
{
  memset(info, 0, sizeof *info);
  info->total = set->n;
  for (ro_int i = 0; i < set->n; i++) {
    const char *s = set->c[i].status;
    if (set->c[i].ok) info->ok++;
    else if (!strcmp(s, "not_run") || !strcmp(s, "missing")) info->not_run++;
    else info->failed++;
  }
}

ro_status ro_sweep_merge(const char *const *dirs, int ndirs, const char *out_dir,
                         ro_sweep_info *info, ro_error *err)
{
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  ro_sweep_set set;
  ro_status st = ro_sweep_collect(dirs, ndirs, 1, &set, err);
  if (st == RO_OK) st = ro_mkdir_p(out_dir, err);
  if (st == RO_OK) st = copy_records(out_dir, &set, err);
  if (st == RO_OK) st = merged_shard(out_dir, &set, err);
  if (st == RO_OK) st = ro_sweep_report_write(out_dir, &set, err);
  if (st == RO_OK && info) {
    ro_sweep_info_count_(&set, info);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    info->wall_s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  }
  ro_sweep_set_clear(&set);
  return st;
}
