/**
 * @file problem.h
 * @brief Problem files: a complete railopt problem in one INI file (docs/problem-file.md).
 *
 * Sections: [problem] [route] [curve] [boundary] [vehicle] [objective] [constraints]
 * [collocation] [solver] [ipopt] [simulation] [output].  Every key is documented in
 * docs/problem-file.md with unit, default and allowed range.  Validation is strict:
 * an unknown section or key, a missing required key, a non-numeric or out-of-range
 * value each give one message `file:line: key: what is wrong (allowed ...)`.
 */
#ifndef RAILOPT_PROBLEM_H
#define RAILOPT_PROBLEM_H

#include "railopt/bc.h"
#include "railopt/common.h"
#include "railopt/geometry.h"
#include "railopt/model.h"
#include "railopt/sim.h"
#include "railopt/solver.h"
#include "railopt/transcription.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Printed and rule lengths whose relative difference exceeds this are flagged (the
 *  printed inputs of the seed carry 3-4 significant digits; docs/problem-file.md). */
#define RO_L0_FLAG_RTOL 1e-3

/** Largest number of path bounds in [constraints]. */
#define RO_MAX_BOUNDS 32
/** Longest path stored in a problem. */
#define RO_PATH_LEN 512
/** Longest straight, transition or arc of a problem file's route, m: 10 km, so that the
 *  default mesh and trajectory stay far below RO_MESH_MAX_INTERVALS and RO_SIM_MAX_ROWS
 *  (docs/problem-file.md, "Sizes"). */
#define RO_ROUTE_MAX_PIECE 1e4
/** Smallest and largest arc radius of a problem file, m. */
#define RO_ROUTE_R_MIN 10.0
#define RO_ROUTE_R_MAX 1e6

/** Most [scenario NAME] sections of a problem file. */
#define RO_MAX_SCENARIOS 8
/** Longest scenario name (fewer characters; the stacked outputs are "NAME.output"). */
#define RO_SCENARIO_NAME_LEN 20

/** What a scenario is for (docs/problem-file.md, "[scenario NAME]"). */
typedef enum ro_scenario_role {
  RO_ROLE_OBJECTIVE = 0,  /**< its objective counts (weighted) */
  RO_ROLE_CONSTRAINT      /**< only its [constraints] bounds count */
} ro_scenario_role;

/** One [scenario NAME] section: a vehicle at a speed, with a weight and a role. */
typedef struct ro_scenario {
  char name[RO_SCENARIO_NAME_LEN];  /**< NAME of the section header */
  char model[32];                   /**< model, as [vehicle] model */
  char vehicle_file[RO_PATH_LEN];   /**< parameters or file, resolved ("": defaults) */
  double v;                         /**< speed, m/s */
  double weight;                    /**< weight of its objective (default 1) */
  ro_scenario_role role;            /**< objective (default) or constraint */
  int line;                         /**< line of its section header */
} ro_scenario;

/** How the starting curve of an optimisation is chosen. */
typedef enum ro_initial_curve {
  RO_INIT_STANDARD = 0,  /**< standard curve of the degree (default) */
  RO_INIT_PARABOLA,      /**< 3rd-degree parabola A_3 = 1/6 */
  RO_INIT_COEFFICIENTS   /**< coefficients given in [curve] A3 = ..., A4 = ... */
} ro_initial_curve;

/** A complete problem. */
typedef struct ro_problem {
  char path[RO_PATH_LEN];        /**< the problem file */
  char name[64];                 /**< [problem] name (default: file name without .ini) */
  int case_number;               /**< [problem] case: seed case number, 0 if none */
  double l0_printed;             /**< [problem] l0_printed: length printed in the seed, m (0: none) */
  int type_printed;              /**< [problem] type_printed: curvature type of the seed optimum (Table 2), 0: none */
  char description[256];         /**< [problem] description ("" if none) */

  ro_route route;                /**< [route] + [curve]: geometry and the starting curve */
  int length_from_rule;          /**< 1 if [route] length = rule */
  int length_free;               /**< 1 if [route] length = free: l0 is an unknown
                                      (docs/problem-file.md, "Free length") */
  double l0_min, l0_max;         /**< [route] length_min, length_max, m (length = free) */
  double length_cost;            /**< [route] length_cost: added to the objective per metre
                                      of l0 (objective units / m; 0) */
  double arc_min;                /**< [route] arc as given: with length = free the arc
                                      after the longest transition, m */
  double f_adm;                  /**< [route] f_adm: admissible cant rate, m/s (0.056) */
  double l0_rule;                /**< length by the rule c H v / f_adm, m (docs/problem-file.md;
                                      0 when it does not apply: polynomial or standard
                                      family of even degree) */
  ro_initial_curve initial;      /**< [curve] initial */

  ro_int nbc;                    /**< number of boundary conditions */
  ro_bc_cond bc[RO_MAX_BC];      /**< [boundary] conditions (default k(l0) = 1/R) */
  int bc_line[RO_MAX_BC];        /**< line of each condition in the file (0: the default) */

  char model[32];                /**< [vehicle] model (default "wagon2") */
  char vehicle_file[RO_PATH_LEN];/**< [vehicle] parameters: path resolved against the problem
                                      file's folder ("" : model defaults) */
  double v;                      /**< [vehicle] speed, m/s; with scenarios the highest of
                                      their speeds (the design speed of the length rule,
                                      cant_rate and a_unb) */
  char veh_key[32];              /**< a wagon2 parameter set over the parameter file's
                                      value ("" : none; ro_problem_param_set, for
                                      sensitivities: docs/sensitivity.md) */
  double veh_value;              /**< its value, in the parameter file's unit */

  ro_int nscen;                  /**< [scenario NAME] sections (0: [vehicle] is the one
                                      scenario); model, vehicle_file and v are then the
                                      first scenario's */
  ro_scenario scen[RO_MAX_SCENARIOS]; /**< [nscen] the scenarios, in file order */
  ro_int scen_obj;               /**< the scenario whose objective is the NLP's (-1: none) */

  ro_objective_spec objective;   /**< [objective] kind and output ("NAME.output" of the
                                      objective scenario with scenarios) */
  int objective_line;            /**< line of [objective] output (0: default), for later checks */
  ro_int nbounds;                /**< number of path bounds */
  ro_bound_spec bounds[RO_MAX_BOUNDS]; /**< [constraints] name = lo, hi */

  ro_mesh_settings mesh;         /**< [collocation] */
  ro_solver_settings solver;     /**< [solver] and [ipopt] */
  ro_sim_settings sim;           /**< [simulation] */
  int feasibility;               /**< [solver] feasibility: 1 (default) runs the feasibility
                                      phase before the optimisation when the problem has
                                      path bounds (docs/collocation.md 15), 0 skips it */
  double verify_rtol;            /**< [simulation] verify_rtol: re-simulation of optima (1e-10) */

  char output_dir[RO_PATH_LEN];  /**< [output] dir, resolved against the problem file's
                                      folder (default out/<name>, from the working
                                      directory) */
} ro_problem;

/** Defaults of every optional key (the problem is not valid until loaded). */
void ro_problem_default(ro_problem *p);

/** Load and validate a problem file into *p (which needs no initialisation).  Every
 *  failure is RO_ERR_INPUT with one message `file:line: key: what is wrong (allowed
 *  ...)`, except an unreadable problem file (RO_ERR_IO) and memory (RO_ERR_NOMEM).
 *  Names of outputs and bounds are checked later against the model; their lines are
 *  kept.  *p owns no memory. */
ro_status ro_problem_load(const char *path, ro_problem *p, ro_error *err);

/** ro_problem_load_flags(): also accept the keys that make Ipopt read or write files of
 *  the problem file's choosing, `[ipopt] output_file`, `[ipopt] option_file_name` and
 *  `[solver] option_file` (`--allow-ipopt-files`, docs/problem-file.md, "Files a problem
 *  file may name").  Their paths are taken from the problem file's folder. */
#define RO_LOAD_ALLOW_IPOPT_FILES 1u

/** ro_problem_load() with flags (RO_LOAD_ALLOW_IPOPT_FILES or 0).  Without that flag a
 *  problem file that names one of Ipopt's file options is refused (RO_ERR_INPUT,
 *  `file:line: key: ...`): a problem file written by someone else (a sweep folder)
 *  reads and writes no file but its vehicle file and its results. */
ro_status ro_problem_load_flags(const char *path, unsigned flags, ro_problem *p,
                                ro_error *err);

/** Unbalanced lateral acceleration on the arc at the problem's speed p->v (with
 *  scenarios the highest): ro_problem_a_unb_at(p, p->v). */
double ro_problem_a_unb(const ro_problem *p);

/** Unbalanced lateral acceleration on the arc at speed v, linearised:
 *  a_unb = v^2/R - g H/(2 b0), m/s^2 (docs/problem-file.md, "Derived quantity a_unb"). */
double ro_problem_a_unb_at(const ro_problem *p, double v);

/** Replace the problem's vehicle by the file at path, taken as given (relative to the
 *  working directory; `--vehicle FILE`, docs/cli.md): an element-based vehicle file
 *  (ro_vehicle_file_is_elements) makes the model "vehicle", any other file is taken as
 *  a wagon2 parameter file (model "wagon2").  The file is read and validated here, so
 *  that its errors (`file:line: key: ...`, RO_ERR_INPUT; RO_ERR_IO if unreadable) come
 *  before any work; p is unchanged on failure. */
ro_status ro_problem_set_vehicle(ro_problem *p, const char *path, ro_error *err);

/** RO_ERR_INPUT `file:line: [objective] output: 'X' is not an output of MODEL ...`
 *  (`[objective] terms: ...` for a term of `terms`) unless model m has the objective's
 *  output and every term's (checked by solve, shoot and simulate, since `--vehicle` may
 *  change the outputs). */
ro_status ro_problem_check_objective(const ro_problem *p, const ro_model *m, ro_error *err);

/** The problem's vehicle model at its speed: ro_model_create(p->model, p->vehicle_file,
 *  p->v) (no file: the model's defaults); with scenarios the stacked model of all of
 *  them (ro_model_stack, states and outputs "NAME.name").  When the objective or a bound
 *  names a_pf, jerk_pf, roll_f or jerk_b, each vehicle's model is the comfort wrapper of
 *  it (ro_model_comfort, docs/comfort.md section 9; each scenario's before stacking); on
 *  a model without a_p, roll_rate_b or a_b that is RO_ERR_INPUT `file:line: KEY: ...`
 *  naming the key.  *out owned by the caller (ro_model_free). */
ro_status ro_problem_model(const ro_problem *p, ro_model **out, ro_error *err);

/** Scenario i's own model at its speed (i < p->nscen), wrapped as in ro_problem_model
 *  when the problem names a comfort output.  *out owned by the caller. */
ro_status ro_problem_scenario_model(const ro_problem *p, ro_int i, ro_model **out,
                                    ro_error *err);

/** Longest list of parameter names (ro_problem_param_names). */
#define RO_PARAM_NAMES_LEN 1024

/** Value of the problem parameter called name into *v (docs/sensitivity.md,
 *  "Parameters"): "vehicle.speed", "route.radius", "route.cant", "route.length" (a
 *  numeric length only), "route.f_adm" (with length = rule only), and for the wagon2
 *  model "wagon2.KEY" with KEY a key of its parameter file (docs/model.md).  Any other
 *  name is RO_ERR_INPUT `name: unknown parameter (allowed: ...)` listing the names this
 *  problem allows. */
ro_status ro_problem_param_get(const ro_problem *p, const char *name, double *v,
                               ro_error *err);

/** Set the parameter called name to v and what follows from it: with length = rule the
 *  transition length follows the rule (speed, cant, f_adm); a radius change moves a
 *  condition k(l0) = 1/R with it.  The value is not range-checked (small perturbations).
 *  Errors as ro_problem_param_get. */
ro_status ro_problem_param_set(ro_problem *p, const char *name, double v, ro_error *err);

/** The parameter names p allows, comma-separated, into buf[len]. */
void ro_problem_param_names(const ro_problem *p, char *buf, size_t len);

/** The length rule's l0 = c H v / f_adm for the problem as it stands (0 where the rule
 *  does not apply; docs/problem-file.md, "Length rule"). */
double ro_problem_length_rule(const ro_problem *p);

/** 1 if the seed's printed length and the rule length differ by more than
 *  RO_L0_FLAG_RTOL relative to the rule (0 when either is absent). */
int ro_problem_l0_flagged(const ro_problem *p);

/** A curve by name, of degree n (n < 3: 9): "standard" (the standard curve of degree
 *  n), "parabola" or "clothoid" (the same curve: the 3rd-degree parabola, whose
 *  curvature is linear in l, written with n - 2 coefficients), or a family
 *  without coefficients ("bloss", "cosine", "sine", "helmert", "viennese").
 *  RO_ERR_INPUT for any other name, naming the allowed ones. */
ro_status ro_curve_by_name(const char *name, int n, ro_curve *c, ro_error *err);

/** Polynomial coefficients from a coefficients file (`railopt simulate --coefficients`):
 *  one `A<i> = value` line each, no [section], i = 3 ... n with n the degree of c; the
 *  absent ones are 0.  On success c becomes the polynomial of degree n with those
 *  coefficients; a bad line is RO_ERR_INPUT `file:line: key: what is wrong (allowed
 *  ...)`, an unreadable file RO_ERR_IO. */
ro_status ro_curve_read_coefficients(const char *path, ro_curve *c, ro_error *err);

/* ---------------------------------------------------------------------------------
 * Case lists: the problem files of a folder, and their shards (src/problem/case_list.c;
 * docs/cluster.md, "Shards")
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

#ifdef __cplusplus
}
#endif
#endif
