/* Private pieces of the sweep (sweep.h): worker processes, the steps of a case, the
 * seed's printed reference values, shard metadata and JSON files. */
#ifndef RAILOPT_SWEEP_IMPL_H
#define RAILOPT_SWEEP_IMPL_H

#include <cjson/cJSON.h>
#include <stddef.h>
#include <sys/types.h>

#include "railopt/fileio.h"
#include "railopt/problem.h"
#include "railopt/sweep.h"

/* Copy src into dst[n], truncated if needed, always NUL-terminated. */
static inline void ro_strlcpy_(char *dst, size_t n, const char *src)
{
  size_t k = 0;
  for (; k + 1 < n && src[k]; k++) dst[k] = src[k];
  if (n) dst[k] = '\0';
}

/* ---- JSON files (src/report/json_file.c) ---- */

/* Parse the JSON file at path into *out (cJSON_Delete).  RO_ERR_IO if unreadable,
 * RO_ERR_INPUT if it is not JSON. */
ro_status ro_json_read_(const char *path, cJSON **out, ro_error *err);

/* Write a JSON tree to path atomically (pretty-printed, final newline). */
ro_status ro_json_write_(const char *path, const cJSON *o, ro_error *err);

/* ---- worker processes (worker.c) ---- */

/* One worker process: the railopt binary running one step of a case. */
typedef struct ro_worker_ {
  pid_t pid;        /* 0 when idle */
  ro_afile *out;    /* its standard output when that is a result file (committed when the
                       worker exits normally, removed when it is killed); else NULL */
} ro_worker_;

/* Start exe with argv (NULL-terminated; argv[0] is exe): standard input /dev/null,
 * standard output to out_path (atomically when out_atomic, else truncated; NULL:
 * /dev/null), standard error to err_path (truncated).  posix_spawn: fork + exec. */
ro_status ro_worker_start_(ro_worker_ *w, const char *exe, char *const *argv,
                           const char *out_path, int out_atomic, const char *err_path,
                           ro_error *err);

/* Poll a running worker without blocking: 1 when it has exited (then *code is its
 * exit status 0..255, or -N when killed by signal N, and w is idle again), else 0. */
int ro_worker_poll_(ro_worker_ *w, int *code);

/* ---- the seed's printed reference values (sweep_ref.c) ---- */

/* Fill c's printed coefficients (dir/table3.csv: `case,coefficient,value` rows) and
 * printed QF1 values (dir/qf1.csv: `case,quantity,value`, quantity qf1_optimum,
 * qf1_parabola, qf1_standard, ratio_optimum_parabola, ratio_optimum_standard) for
 * c->case_number; absent files give nothing.  Any bad line is RO_ERR_INPUT
 * `file:line: what is wrong (allowed ...)`; with case_number 0 the files are only checked. */
ro_status ro_sweep_ref_read_(const char *dir, ro_sweep_case *c, ro_error *err);

/* ---- one case (sweep_case.c) ---- */

/* Steps (worker runs) of a case, in order. */
enum { RO_STEP_SOLVE = 0, RO_STEP_PARABOLA, RO_STEP_STANDARD, RO_STEP_SEED, RO_NSTEP };

/* Exit code of a step that did not run. */
#define RO_STEP_NOT_RUN (-1000)
/* Exit code of a step stopped at its time limit. */
#define RO_STEP_TIMEOUT (-2000)

/* The problem's fields of a record (Table 1, the printed type and reference values). */
void ro_sweep_case_from_problem_(const ro_problem *p, const char *file, ro_sweep_case *c);

/* Complete record c from the outputs of its workers in dir (summary.json,
 * parabola.json, standard.json, seed.json, solve.log) and their exit codes
 * code[RO_NSTEP] (RO_STEP_NOT_RUN for steps that did not run, RO_STEP_TIMEOUT for steps
 * stopped at their time limit). */
void ro_sweep_case_compose_(const char *dir, const int *code, int std_from_initial,
                            ro_sweep_case *c);

/* ---- shard metadata, shard.json (merge.c) ---- */

/* Write dir/shard.json: the whole case list, the shard k of n and the cases it selects. */
ro_status ro_shard_write_(const char *dir, const char *problems, const ro_case_list *all,
                          int k, int n, ro_error *err);

/* Count the outcomes of a set into *info (wall_s 0). */
void ro_sweep_info_count_(const ro_sweep_set *set, ro_sweep_info *info);

#endif
