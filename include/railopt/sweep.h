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
 * The curvature classifier ro_curve_classify() assigns the seed's five curvature types
 * (Table 2) by a rule on the normalised curvature f(x) = R k documented in docs/study.md.
 */
#ifndef RAILOPT_SWEEP_H
#define RAILOPT_SWEEP_H

#include "railopt/common.h"
#include "railopt/geometry.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------
 * Curvature types (docs/study.md, "Classification of the curvature")
 * ------------------------------------------------------------------------------- */

/** The seed's five curvature types (Table 2). */
typedef enum ro_curv_type {
  RO_CURV_NONE = 0,        /**< not classifiable: f(1) = R k(l0) not positive or not finite */
  RO_CURV_STANDARD = 1,    /**< 1: the shape of the standard curve */
  RO_CURV_INFLECTION = 2,  /**< 2: inflection in the middle (an S between line and standard) */
  RO_CURV_LINEAR = 3,      /**< 3: linear, as the 3rd-degree parabola */
  RO_CURV_CONVEX = 4,      /**< 4: convex on [0, l0] (below the line f = x) */
  RO_CURV_CONCAVE = 5      /**< 5: concave on [0, l0] (above the line f = x) */
} ro_curv_type;

/** Grid intervals on [0, 1] on which the classifier samples f. */
#define RO_CLASS_GRID 2000
/** Type 3 when max |g - x| <= RO_CLASS_T_LINE * D (D: the standard curve's max |f - x|). */
#define RO_CLASS_T_LINE 0.2
/** Types 4 / 5 when the smaller one-sided deviation (above or below the line) is at most
 *  RO_CLASS_T_SIDE times the larger one. */
#define RO_CLASS_T_SIDE 0.25
/** Type 1 (else 2) when max |g - g_std| <= RO_CLASS_T_STD * D. */
#define RO_CLASS_T_STD 0.35
/** A lobe (sign-constant piece) counts in the sign-change counts when its integral of
 *  |.| is at least this share of the integral over [0, 1]. */
#define RO_CLASS_LOBE 0.05

/** Result of the classification and the features it used (docs/study.md). g = f / f(1)
 *  is the shape scaled to end at 1; D = max |f_std - x| of the reference standard curve. */
typedef struct ro_curv_class {
  ro_curv_type type;      /**< the type */
  int ref_degree;         /**< degree of the reference standard curve (the curve's own
                               odd degree >= 5, else 9) */
  double f1;              /**< f(1) = R k(l0) (1 for a curve meeting k(l0) = 1/R) */
  double dev_line;        /**< max |g - x| / D */
  double dev_std;         /**< max |g - g_std| / D */
  double alpha;           /**< least-squares blend: g - x ~ alpha (g_std - x); 1 standard, 0 line */
  double above;           /**< max (g - x) / D, >= 0 */
  double below;           /**< max (x - g) / D, >= 0 */
  int changes_e;          /**< significant sign changes of g - x on (0, 1) */
  int changes_ddf;        /**< significant sign changes of g'' on (0, 1) */
  double x_inflection;    /**< the significant sign change of g'' closest to x = 1/2 (NaN: none) */
} ro_curv_class;

/** Short name of a type ("standard-like", "inflection", "linear", "convex", "concave",
 *  "none"); never NULL. */
const char *ro_curv_type_name(ro_curv_type t);

/** Classify the curvature of a transition curve (any family) by the rule of
 *  docs/study.md: f is sampled on RO_CLASS_GRID intervals with ro_curve_shape().
 *  RO_ERR_INPUT for an invalid curve; a curve with f(1) <= 0 gets RO_CURV_NONE. */
ro_status ro_curve_classify(const ro_curve *c, ro_curv_class *out, ro_error *err);

/* ---------------------------------------------------------------------------------
 * Case lists and shards
 * ------------------------------------------------------------------------------- */

/** The problem files of a folder: every `*.ini` whose name does not start with `.`,
 *  sorted by strcmp (byte order, locale-independent). */
typedef struct ro_case_list {
  ro_int n;      /**< number of files */
  char **file;   /**< [n] file names (no folder), owned */
} ro_case_list;

/** List the problem files of dir into *out (owned: ro_case_list_clear).  RO_ERR_IO if
 *  the folder cannot be read, RO_ERR_INPUT if it holds no `*.ini`. */
ro_status ro_case_list_read(const char *dir, ro_case_list *out, ro_error *err);

/** Free a list (NULL allowed) and zero it. */
void ro_case_list_clear(ro_case_list *l);

/** 1 if case `index` (0-based, in the sorted list) belongs to shard k of n: the split is
 *  round robin, index mod n == k - 1 (1 <= k <= n), so the shards of a sorted list are
 *  disjoint, cover it, and differ in size by at most one. */
int ro_shard_contains(int k, int n, ro_int index);

/** Parse "K/N" (1 <= K <= N <= 100000).  RO_ERR_INPUT with "what is wrong (allowed ...)". */
ro_status ro_shard_parse(const char *text, int *k, int *n, ro_error *err);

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

/** A record with every number NaN, status "not_run", iterations -1. */
void ro_sweep_case_init(ro_sweep_case *c);

/** Write a record as JSON to path, atomically (fileio.h; the folder must exist). */
ro_status ro_sweep_case_write(const char *path, const ro_sweep_case *c, ro_error *err);

/** Read a record written by ro_sweep_case_write().  RO_ERR_IO if unreadable,
 *  RO_ERR_INPUT if it is not a record ("path: what is wrong"). */
ro_status ro_sweep_case_read(const char *path, ro_sweep_case *c, ro_error *err);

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
 * Collecting, merging, reporting
 * ------------------------------------------------------------------------------- */

/** The records of one report, sorted by id. */
typedef struct ro_sweep_set {
  ro_int n;                /**< records */
  ro_sweep_case *c;        /**< [n], owned */
  ro_int nshards_missing;  /**< shards of the split named by shard.json files but absent */
} ro_sweep_set;

/** Read the records of the sweep folders dirs[ndirs] (each with shard.json and
 *  cases/<id>/record.json).  complete = 0: the cases selected by the folders' shards;
 *  complete = 1: every case of the split (all shards); a case without a record is
 *  given status "missing".  RO_ERR_INPUT when a case appears in two folders or the
 *  folders come from different splits or case lists. */
ro_status ro_sweep_collect(const char *const *dirs, int ndirs, int complete,
                           ro_sweep_set *set, ro_error *err);

/** Free a set (NULL allowed) and zero it. */
void ro_sweep_set_clear(ro_sweep_set *set);

/** Write the report of a set into out_dir (created): report.md, table1.csv,
 *  table2.csv, table3.csv, qf1.csv and sweep.json, each atomically.  Deterministic:
 *  the same records give byte-identical files. */
ro_status ro_sweep_report_write(const char *out_dir, const ro_sweep_set *set, ro_error *err);

/** Merge sweep folders into out_dir: copy every record to out_dir/cases/<id>/record.json,
 *  write out_dir/shard.json (the whole case list as one shard) and the report of the
 *  complete split.  *info counts the outcomes (missing cases in not_run). */
ro_status ro_sweep_merge(const char *const *dirs, int ndirs, const char *out_dir,
                         ro_sweep_info *info, ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
