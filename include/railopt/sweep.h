/**
 * @file sweep.h
 * @brief A folder of problem files solved in parallel worker processes, sharded for
 *        cluster job arrays, merged, classified and reported beside the seed's tables
 *        (docs/study.md, docs/cluster.md, docs/cli.md "railopt sweep").
 *
 * ro_sweep_run() solves every `*.ini` of a folder (or a deterministic share of them,
 * `--shard K/N`) in worker processes: for each case it runs the railopt binary itself
 * (posix_spawn, i.e. fork + exec: never threads around Ipopt) as `solve`, then
 * `simulate --curve parabola` (and `--curve standard` when the starting curve is not the
 * standard curve, and `--coefficients` with the seed's printed optimum when the folder
 * gives one).  The outcome of every case is one record, `OUT/cases/<case>/record.json`,
 * written atomically; a failing case is recorded with its status and the others go on.
 *
 * The report (report.md, table1.csv, table2.csv, table3.csv, qf1.csv, sweep.json) is
 * computed from the records alone, by the same code for a sweep and for ro_sweep_merge()
 * of the shards' folders, so a merged report is identical to an unsharded one.
 *
 * The case list of a folder and its shards are problem.h's (ro_case_list_read,
 * ro_shard_contains).  This header holds the sweep's records and sets of records and
 * its runs (ro_sweep_run, ro_sweep_merge).  The files are read and written by the report
 * stage, report.h: a record (ro_sweep_case_write, ro_sweep_case_read), shard.json
 * (ro_shard_write), the records of sweep folders (ro_sweep_collect) and the report
 * (ro_sweep_report_write); the curvature types it classifies: classify.h.
 */
#ifndef RAILOPT_SWEEP_H
#define RAILOPT_SWEEP_H

#include "railopt/common.h"
#include "railopt/geometry.h"
#include "railopt/problem.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------
 * The record of one case
 * ------------------------------------------------------------------------------- */

/** Length of the status string of a record. */
#define RO_SWEEP_STATUS_LEN 32

/** Everything the report needs about one case; NaN marks an absent number.  Status
 *  strings: "converged", a solve status name of common.h ("max_iter", ...),
 *  "bad_input" (the problem file or solve rejected the input), "failed" (solve stopped
 *  with a numerical failure before an iterate), "timeout" (the solve exceeded the
 *  sweep's time limit), "error" (input/output or internal error of a worker),
 *  "crashed" (a worker killed by a signal),
 *  "not_run" (the sweep was stopped first), "missing" (merge: no record). */
typedef struct ro_sweep_case {
  char id[64];                 /**< file name without `.ini`: the case's folder name */
  char file[128];              /**< file name in the problem folder */
  char name[64];               /**< [problem] name ("" if the file did not load) */
  int case_number;             /**< [problem] case (0: none) */
  int degree;                  /**< polynomial degree n (0: other families) */
  ro_int ncoef;                /**< coefficients A_3..A_n (n - 2) */
  double R, H, v;              /**< arc radius m, cant m, speed m/s */
  double l0;                   /**< transition length used, m */
  double l0_rule;              /**< length by the rule, m (NaN: no rule) */
  double l0_printed;           /**< printed length, m (NaN: none) */
  int l0_flagged;              /**< printed and rule lengths differ (ro_problem_l0_flagged) */
  double a_unb;                /**< v^2/R - g H/(2 b0), m/s^2 */
  int type_printed;            /**< printed curvature type (0: none) */

  char status[RO_SWEEP_STATUS_LEN]; /**< outcome (see above) */
  int ok;                      /**< 1: converged and the optimum re-simulated */
  char message[512];           /**< why it failed ("" if ok) */
  int iterations;              /**< Ipopt iterations (-1: unknown) */
  double A[RO_MAX_COEF];       /**< final coefficients A_3..A_n (NaN: none) */
  double k_end_R;              /**< R k(l0) of A: f(1) */
  double qf1_colloc;           /**< QF1 of the optimum by collocation (NaN unless the
                                    objective is QF1), m/s^2 */
  double qf1_opt;              /**< QF1 of the optimum by CVODES at verify_rtol, m/s^2 */
  double qf1_std;              /**< QF1 of the standard curve of degree n by CVODES, m/s^2 */
  double qf1_par;              /**< QF1 of the parabola of the same length by CVODES, m/s^2 */
  double qf1_seed;             /**< QF1 of the seed's printed optimum (Table 3) in this
                                    model, by CVODES, m/s^2 (NaN: none printed) */
  double defect_max;           /**< collocation defect / state scale after the solve */
  double kkt_error;            /**< recomputed KKT error (unscaled) */
  double rel_diff;             /**< |QF1 colloc - QF1 CVODES| / QF1 CVODES */
  double wall_s;               /**< wall time of all the case's workers, s (not in tables) */

  int has_printed_A;           /**< 1: the folder prints coefficients for this case */
  double A_printed[RO_MAX_COEF];  /**< printed A_3..A_n (table3.csv of the folder) */
  double qf1_printed_opt;      /**< printed QF1 of the optimum, m/s^2 (NaN: none) */
  double qf1_printed_par;      /**< printed QF1 of the parabola, m/s^2 */
  double qf1_printed_std;      /**< printed QF1 of the standard curve, m/s^2 */
  double ratio_printed_par;    /**< printed ratio optimum / parabola */
  double ratio_printed_std;    /**< printed ratio optimum / standard */
} ro_sweep_case;

/* ---------------------------------------------------------------------------------
 * Running a sweep
 * ------------------------------------------------------------------------------- */

/** Settings of a sweep. */
typedef struct ro_sweep_settings {
  const char *exe;   /**< the railopt binary each worker runs (the CLI passes
                          "/proc/self/exe"); not owned */
  int jobs;          /**< worker processes at a time, >= 1 */
  int shard_k;       /**< this shard, 1 <= shard_k <= shard_n */
  int shard_n;       /**< number of shards (1: the whole folder) */
  double solve_timeout; /**< wall-time limit of a solve worker, s (0: none); then it gets
                             SIGINT (Ipopt stops and the last iterate is written), and
                             SIGKILL RO_SWEEP_GRACE s later; the case is "timeout" */
  double sim_timeout;   /**< the same for a simulation worker, s (0: none); its QF1 is
                             then absent and the record says why */
} ro_sweep_settings;

/** Default wall-time limit of a solve worker, s. */
#define RO_SWEEP_SOLVE_TIMEOUT 900.0
/** Default wall-time limit of a simulation worker, s (a simulation takes about 0.1-1 s). */
#define RO_SWEEP_SIM_TIMEOUT 120.0
/** Seconds between the SIGINT of a timed-out worker and its SIGKILL. */
#define RO_SWEEP_GRACE 30.0

/** Defaults: exe "/proc/self/exe", jobs = online processors, shard 1 of 1, timeouts
 *  RO_SWEEP_SOLVE_TIMEOUT and RO_SWEEP_SIM_TIMEOUT. */
ro_sweep_settings ro_sweep_settings_default(void);

/** Progress of a running sweep, given to the progress callback after every case. */
typedef struct ro_sweep_progress {
  ro_int done;                /**< cases finished */
  ro_int total;               /**< cases of this shard */
  ro_int failed;              /**< finished cases that are not ok */
  ro_int running;             /**< cases in progress */
  double elapsed_s;           /**< wall time since the start, s */
  double eta_s;               /**< estimated time left, s: elapsed / done x (total - done) */
  const ro_sweep_case *last;  /**< the case just finished */
} ro_sweep_progress;

/** Progress callback (may print: it runs in the calling process). */
typedef void (*ro_sweep_progress_fn)(void *ctx, const ro_sweep_progress *p);

/** Outcome of a sweep or merge. */
typedef struct ro_sweep_info {
  ro_int total;      /**< cases in the report */
  ro_int ok;         /**< of which converged and re-simulated */
  ro_int failed;     /**< not ok (failed, bad input, crashed) */
  ro_int not_run;    /**< not run or missing */
  double wall_s;     /**< wall time, s */
} ro_sweep_info;

/** Solve the cases of shard k/n of problems_dir (ro_case_list_read) into out_dir:
 *  out_dir/shard.json (the case list and the shard), out_dir/cases/<id>/ (the workers'
 *  outputs and record.json), and the report of the shard's cases.  At most s->jobs
 *  workers run at a time; each case's workers run one after another.  Returns RO_OK
 *  when the sweep ran, whatever the cases' outcomes (in *info); RO_ERR_* for a bad
 *  folder, an unwritable out_dir or no memory. */
ro_status ro_sweep_run(const char *problems_dir, const char *out_dir,
                       const ro_sweep_settings *s, ro_sweep_progress_fn progress,
                       void *progress_ctx, ro_sweep_info *info, ro_error *err);

/** Ask a running ro_sweep_run() to start no further cases (async-signal-safe: call it
 *  from a SIGINT handler).  Running workers finish; the rest are recorded "not_run". */
void ro_sweep_request_stop(void);

/* ---------------------------------------------------------------------------------
 * Sets of records and merging (reading and writing them: report.h)
 * ------------------------------------------------------------------------------- */

/** The records of one report, sorted by id. */
typedef struct ro_sweep_set {
  ro_int n;                /**< records */
  ro_sweep_case *c;        /**< [n], owned */
  ro_int nshards_missing;  /**< shards of the split named by shard.json files but absent */
} ro_sweep_set;

/** Merge sweep folders into out_dir: copy every record to out_dir/cases/<id>/record.json,
 *  write out_dir/shard.json (the whole case list as one shard) and the report of the
 *  complete split.  *info counts the outcomes (missing cases in not_run). */
ro_status ro_sweep_merge(const char *const *dirs, int ndirs, const char *out_dir,
                         ro_sweep_info *info, ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
