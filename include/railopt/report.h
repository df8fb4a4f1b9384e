/**
 * @file report.h
 * @brief Last stage of the pipeline: results as files for people and scripts.
 *
 * The report stage (src/report/) knows the result structs of the stages before it
 * (ro_sim_result, ro_design_result, ro_compare_result, the sweep's records and sets)
 * and nothing of how they were computed: it calls no function of src/pipeline/, which
 * calls it.  Everything is written atomically (fileio.h): a reader never sees half a
 * file, and a failed write leaves the previous file in place.  Figures by gnuplot:
 * plot.h; the curvature types of the sweep report: classify.h.
 */
#ifndef RAILOPT_REPORT_H
#define RAILOPT_REPORT_H

#include <stdio.h>

#include "railopt/common.h"
#include "railopt/compare.h"
#include "railopt/pareto.h"
#include "railopt/pipeline.h"
#include "railopt/problem.h"
#include "railopt/setout.h"
#include "railopt/sim.h"
#include "railopt/sweep.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------
 * Problems and routes (`railopt geometry`)
 * ------------------------------------------------------------------------------- */

/** Output formats of ro_setout_write(). */
typedef enum ro_setout_format {
  RO_SETOUT_TEXT = 0, /**< aligned table and the arc's shift, for reading */
  RO_SETOUT_CSV,      /**< one header line and one line per row */
  RO_SETOUT_JSON      /**< object with the route, the arc and the rows */
} ro_setout_format;

/** Write the setting-out table of route r (speed v for the cant rate, label: the source
 *  named in the output, e.g. the file) to fp in the given format (docs/cli.md,
 *  "railopt setout").  RO_ERR_INPUT for a bad step (as ro_setout_table), RO_ERR_NOMEM
 *  when the rows cannot be allocated (ro_malloc; freed before return). */
ro_status ro_setout_write(FILE *fp, const ro_route *r, double v, double step,
                          ro_setout_format format, const char *label, ro_error *err);

/** The problem of a solve folder and its curves (dir/summary.json of `railopt solve`):
 *  the problem file named by its "file" (or `problem` when not NULL), loaded with
 *  RO_LOAD_ALLOW_IPOPT_FILES (nothing of it runs Ipopt), and its "initial_coefficients"
 *  and "coefficients" as polynomial curves of the problem's degree (initial and optimum
 *  may be NULL).  status (NULL or nstatus bytes) receives summary.json's "status" ("?"
 *  if none).  RO_ERR_UNSUPPORTED when the problem's family is not the polynomial one;
 *  RO_ERR_IO when summary.json cannot be read; messages name the file. */
ro_status ro_solve_dir_load(const char *dir, const char *problem, ro_problem *p,
                            ro_curve *initial, ro_curve *optimum, char *status, size_t nstatus,
                            ro_error *err);

/** Largest number of rows ro_route_write_csv() writes (guards against a tiny ds). */
#define RO_ROUTE_CSV_MAX_ROWS 10000000.0

/** Write the geometry of route r as CSV to fp: the header
 *  `s,piece,k,dk,ddk,psi,y,h,dh,phi,dphi,ddphi` (SI units; piece 0 straight, 1
 *  transition, 2 arc), then rows at s = 0, ds, 2 ds, ..., Lc; at every junction two rows
 *  at the same s, the limit from the left, then from the right.  RO_ERR_INPUT when ds is
 *  not in (0, 100] m or gives more than RO_ROUTE_CSV_MAX_ROWS rows. */
ro_status ro_route_write_csv(FILE *fp, const ro_route *r, double ds, ro_error *err);

/** Write a summary of problem p to fp, one `name  value` line per item: the route and
 *  its length rule, the arc, the vehicle, a_unb, the curve and its coefficients, the
 *  boundary conditions, k(l0) R and the peak cant rate v max |dh/ds| over the transition
 *  (sampled at 2000 intervals), the objective, the output folder. */
void ro_problem_write_summary(FILE *fp, const ro_problem *p);

/* ---------------------------------------------------------------------------------
 * Simulations, solves, comparisons
 * ------------------------------------------------------------------------------- */

/** Write a simulation's trajectory as CSV: s, the states (x_names[nx]), the model
 *  outputs (y_names, at least ny names), jerk, then the geometry at s (k, dk, ddk, psi,
 *  y, h, dh, phi, dphi, ddphi).  SI units. */
ro_status ro_sim_write_csv(const char *path, const char *const *x_names,
                           const char *const *y_names, const ro_sim_result *r,
                           ro_error *err);

/** The summary of simulation r of problem p with the curve named `curve` (e.g.
 *  "parabola"; with [scenario NAME] sections r is the stacked model's run and scen[i]
 *  scenario i's own run, NULL without scenarios) as one JSON object (owned by the
 *  caller, ro_free; NULL on failure): the keys status ("completed" or "failed"), message, problem, curve, speed, rtol,
 *  objective_kind, objective_output, objective (ro_sim_objective: null for a failed run
 *  or an output that was not integrated), qf1,
 *  qf1_at, ms_ab (null for a failed run), max_abs_ab, max_abs_jerk, max_abs_u,
 *  min_wheel_load, max_yq, s_fail (null for a completed run), steps, rhs, jacobians,
 *  wall_s, trajectory (the path of its CSV, as given).  With scenarios the figures are
 *  the scenarios' own runs combined (docs/cli.md, simulate): qf1, qf1_at and ms_ab the
 *  weighted sums over the objective scenarios, the max figures the largest and
 *  min_wheel_load the smallest over all, status "failed" if any run failed; "scenarios"
 *  lists each one's name, speed, weight, role, a_unb, status, message and figures. */
char *ro_sim_json(const ro_problem *p, const char *curve, const ro_sim_result *r,
                  const ro_sim_result *scen, const char *trajectory);

/** Write the solve outputs into dir (created): ro_design_write_files(), then
 *  ro_design_write_summary().  A failure part-way leaves no summary.json beside files of
 *  another run (docs/cli.md, "Output folders").  warm_start.json is not written here
 *  (ro_warm_start_write, pipeline.h: `railopt solve` writes it between the two steps). */
ro_status ro_design_write(const char *dir, const ro_problem *p, const ro_design_result *r,
                          ro_error *err);

/** First step of ro_design_write: remove the previous run's files of dir (summary.json
 *  first, also warm_start.json and dir/polish/summary.json) and the temporary files of
 *  a killed run (ro_outdir_clean), then write solution.csv (collocation points: s,
 *  states, outputs, geometry), history.csv (Ipopt iterations) and simulation.csv
 *  (CVODES re-simulation), each atomically. */
ro_status ro_design_write_files(const char *dir, const ro_design_result *r, ro_error *err);

/** Last step of ro_design_write: dir/summary.json (ro_design_json), atomically: the
 *  folder's commit marker, written after every other file of the run. */
ro_status ro_design_write_summary(const char *dir, const ro_problem *p,
                                  const ro_design_result *r, ro_error *err);

/** The JSON summary of a solve as a NUL-terminated string (owned by the caller,
 *  ro_free); NULL on failure.  polish: a shooting result from the solve's optimum
 *  (ro_shoot_polish, shoot.h), whose own summary goes under the key "polish"; NULL for
 *  none. */
char *ro_design_json(const ro_problem *p, const ro_design_result *r,
                     const ro_design_result *polish);

/** The JSON summary of a multi-start (owned by the caller, ro_free; NULL on failure):
 *  ro_design_json of ms->result (the best converged start), with "multistart", one
 *  object per start (start, kind, draws, rho, converged, status, error, iterations,
 *  objective, objective_simulated, qf1, qf1_simulated, cluster, best, wall_s,
 *  initial_coefficients, coefficients), and "multistart_info" (starts, seed, clusters,
 *  best_start, objective_rtol, coefficient_rtol, wall_s); docs/cli.md. */
char *ro_multistart_json(const ro_problem *p, const ro_multistart *ms);

/** The last step of writing a multi-start's folder: dir/summary.json
 *  (ro_multistart_json), atomically, after ro_design_write_files of ms->result. */
ro_status ro_multistart_write_summary(const char *dir, const ro_problem *p,
                                      const ro_multistart *ms, ro_error *err);

/** The table of a front as JSON (owned by the caller, ro_free; NULL on failure): "file",
 *  "mode" ("param" or "epsilon"), "name", "from", "to", "step", "cold", "objective" (its
 *  output), "wall_s", and "points", one object per point (point, value, converged,
 *  status, error, warm, iterations, objective, objective_simulated, qf1 (the
 *  collocation objective when it is QF1, else null), qf1_simulated, max_abs, l0, wall_s,
 *  coefficients); docs/cli.md, "railopt pareto". */
char *ro_pareto_json(const ro_problem *p, const ro_pareto *f);

/** Write a front's table into dir (created): pareto.csv (one row per point, the columns
 *  of ro_pareto_json's points, the coefficients as A3, A4, ...; NaN where a figure is
 *  missing) and pareto.json, each atomically. */
ro_status ro_pareto_write(const char *dir, const ro_problem *p, const ro_pareto *f, ro_error *err);

/** The comparison as one JSON object (owned by the caller, ro_free); NULL on failure.
 *  Keys: "curves" (name, qf1, max_abs_ab, max_abs_jerk, max_abs_u, min_wheel_load,
 *  wall_s, iterations, simulations, converged, coefficients, ...),
 *  "ratio_opt_parabola", "ratio_opt_standard", "difference", "agreement", "agree",
 *  "verdict". */
char *ro_compare_json(const ro_problem *p, const ro_compare_result *r);

/* ---------------------------------------------------------------------------------
 * The files of a sweep (sweep.h; docs/study.md, docs/cluster.md)
 * ------------------------------------------------------------------------------- */

/** A record with every number NaN, status "not_run", iterations -1. */
void ro_sweep_case_init(ro_sweep_case *c);

/** Write a record as JSON to path, atomically (fileio.h; the folder must exist). */
ro_status ro_sweep_case_write(const char *path, const ro_sweep_case *c, ro_error *err);

/** Read a record written by ro_sweep_case_write().  RO_ERR_IO if unreadable,
 *  RO_ERR_INPUT if it is not a record ("path: what is wrong"). */
ro_status ro_sweep_case_read(const char *path, ro_sweep_case *c, ro_error *err);

/** Write dir/shard.json: the whole case list `all` of the folder `problems`, the shard
 *  k of n and the ids of the cases it selects (ro_shard_contains). */
ro_status ro_shard_write(const char *dir, const char *problems, const ro_case_list *all,
                         int k, int n, ro_error *err);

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

#ifdef __cplusplus
}
#endif
#endif
