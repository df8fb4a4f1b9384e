/**
 * @file pipeline.h
 * @brief The whole pipeline on one problem file: geometry -> model -> transcription ->
 *        NLP -> verification, as used by `railopt solve` (docs/collocation.md, docs/cli.md).
 *
 * ro_design_solve() builds the model, the boundary-condition parametrization and the
 * route from a problem, simulates the starting curve with CVODES for the initial guess,
 * transcribes by collocation, solves with Ipopt, and verifies the optimum independently:
 * residuals recomputed from the raw OCP, boundary conditions evaluated, and QF1
 * re-simulated by CVODES at a tight tolerance.  A failed solve still returns its last
 * iterate, marked not converged.  Its outputs are written by the report stage
 * (report.h: ro_design_write, ro_design_json).
 */
#ifndef RAILOPT_PIPELINE_H
#define RAILOPT_PIPELINE_H

#include "railopt/bc.h"
#include "railopt/benchmarks.h"
#include "railopt/ocp.h"
#include "railopt/common.h"
#include "railopt/problem.h"
#include "railopt/sensitivity.h"
#include "railopt/sim.h"
#include "railopt/solver.h"
#include "railopt/transcription.h"

#ifdef __cplusplus
extern "C" {
#endif

/** One scenario's figures at the optimum (docs/problem-file.md, "[scenario NAME]"). */
typedef struct ro_scenario_result {
  double qf1;      /**< QF1 of its a_b on the collocation solution: the NLP's quadrature
                        for the objective scenario, the trapezoidal rule over the
                        evaluation points for the others, m/s^2 (NaN: no a_b) */
  double qf1_sim;  /**< QF1 of its own CVODES re-simulation at verify_rtol, m/s^2 (NaN:
                        failed) */
} ro_scenario_result;

/** The collocation solution at its evaluation points. */
typedef struct ro_colloc_traj {
  ro_int n;        /**< points */
  ro_int nx;       /**< states per point */
  ro_int ny;       /**< OCP outputs per point (model outputs, then geometry) */
  double *s;       /**< [n] */
  int *side;       /**< [n] side of the evaluation (+1/-1) */
  double *x;       /**< [n * nx] */
  double *y;       /**< [n * ny] */
  char **x_names;  /**< [nx] state names, owned copies */
  char **y_names;  /**< [ny] output names, owned copies */
} ro_colloc_traj;

/** A collocation solution kept to warm-start another solve (docs/collocation.md
 *  section 14): a refined mesh, a mesh study's next level, or a neighbouring case on the
 *  same route topology (same number of breakpoints).  Written as DIR/warm_start.json by
 *  `railopt solve` (ro_warm_start_write, before summary.json) and read back by `railopt solve
 *  --warm-start DIR`. */
typedef struct ro_warm_start {
  ro_scheme scheme;            /**< its scheme */
  ro_int nx, np;               /**< states and parameters of its OCP */
  ro_int nbreak;               /**< route breakpoints, s0 and s1 included */
  double breaks[RO_OCP_MAX_BREAKS + 2]; /**< [nbreak] ascending */
  ro_int ncoef;                /**< curve coefficients */
  double A[RO_MAX_COEF];       /**< the curve, A_3 .. */
  ro_int nnodes;               /**< mesh nodes */
  double *nodes;               /**< [nnodes], owned */
  double *X;                   /**< [(nnodes - 1) * npts * nx] states (ro_colloc_export), owned */
  double *L;                   /**< [(nnodes - 1) * ndef * nx] defect multipliers, owned */
  ro_int ny;                   /**< OCP outputs */
  double *y_scale;             /**< [ny] their scales (ocp.h), taken over on the same route
                                    so that a re-solve is the same NLP, owned */
} ro_warm_start;

/** Free what a warm start owns and the struct (NULL allowed). */
void ro_warm_start_free(ro_warm_start *w);

/** Read DIR/warm_start.json (written by ro_warm_start_write).  *out owned by the caller. */
ro_status ro_warm_start_load(const char *dir, ro_warm_start **out, ro_error *err);

/** Write w as DIR/warm_start.json, atomically (DIR must exist). */
ro_status ro_warm_start_write(const char *dir, const ro_warm_start *w, ro_error *err);

/** Largest number of meshes recorded for one solve. */
#define RO_MAX_MESH_RECORDS 24

/** How |y| was transcribed on one recorded mesh (docs/collocation.md section 5). */
typedef enum ro_mesh_form {
  RO_FORM_SLACKS = 0,  /**< slacks sigma >= +-y (the first solve, from the starting curve) */
  RO_FORM_BAND,        /**< the interpolant with a Huber band (section 5.3) */
  RO_FORM_EXACT        /**< the exact interpolant, or the objective as it is for other kinds */
} ro_mesh_form;

/** One NLP of a solve: the first mesh, the interpolant on it, a refined mesh
 *  (docs/collocation.md section 13). */
typedef struct ro_mesh_record {
  ro_int nintervals;        /**< mesh intervals */
  ro_int nvar;              /**< NLP variables */
  ro_mesh_form form;        /**< transcription of |y| */
  int warm;                 /**< 1: warm-started from the previous NLP */
  ro_solve_status status;   /**< Ipopt's outcome */
  int iterations;           /**< Ipopt iterations */
  double objective;         /**< objective recomputed from the outputs */
  double err_objective;     /**< estimated relative error of the objective (NaN: none) */
  double err_state;         /**< estimated relative error of the states (NaN: none) */
  double wall_s;            /**< wall time of this NLP (Ipopt and the estimate), s */
} ro_mesh_record;

/** The feasibility phase of a solve (docs/collocation.md section 15): the least
 *  violation of the path bounds of [constraints] over the curve, on a coarse mesh from
 *  the starting curve, before the optimisation. */
typedef struct ro_feasibility {
  int ran;                      /**< 1 if the phase ran (path bounds among the NLP's rows,
                                     [solver] feasibility = 1, no warm start) */
  ro_solve_status status;       /**< outcome of its NLP (RO_SOLVE_NOT_RUN if not run) */
  int iterations;               /**< its Ipopt iterations */
  double wall_s;                /**< its wall time, s */
  double h;                     /**< interval width of its mesh, m */
  int conflict;                 /**< 1: the least violation is clearly positive: the bounds
                                     cannot hold together and the optimisation was not run */
  double viol_lo[RO_MAX_BOUNDS]; /**< violation below lo each bound needs at the minimum
                                     (its unit; 0 unless clearly positive) */
  double viol_hi[RO_MAX_BOUNDS]; /**< violation above hi each bound needs */
  char message[1024];           /**< "" or the conflict: file:line, key and need of each
                                     bound taking part */
} ro_feasibility;

/** Everything a solve produced (by collocation, ro_design_solve, or by shooting,
 *  ro_shoot_solve in shoot.h: then the collocation-only fields are empty or NaN). */
typedef struct ro_design_result {
  char method[32];             /**< "collocation", "shooting-gradient" or
                                    "shooting-nelder-mead" */
  int converged;               /**< 1 only when the optimizer reported success */
  ro_solve_info info;          /**< Ipopt's outcome and recomputed KKT figures */
  ro_colloc_sizes sizes;       /**< NLP size */
  char hessian_used[24];       /**< the Hessian the solve used: "exact" (analytic),
                                    "differences" (central differences of the Jacobian:
                                    `hessian = differences`, or the fallback of
                                    `hessian = exact` for a model without second
                                    derivatives), "forward", "limited-memory"; "" when
                                    not a collocation solve */
  ro_int ncoef;                /**< coefficients A_3..A_n */
  ro_int nz;                   /**< free parameters */
  double A0[RO_MAX_COEF];      /**< starting coefficients */
  double A[RO_MAX_COEF];       /**< final coefficients (the optimum when converged) */
  double z[RO_MAX_COEF];       /**< final free parameters, then l0 with a free length */
  int length_free;             /**< 1: [route] length = free, l0 an unknown */
  double l0;                   /**< the transition length of A, m (free length: the
                                    final l0; docs/problem-file.md, "Free length") */
  double length_cost;          /**< free length: length_cost * l0, the objective's
                                    length term (objective and objective_sim exclude it) */
  ro_int nbc;                  /**< boundary conditions */
  double bc_res[RO_MAX_BC];    /**< their residuals at A (k(l0) R - 1, ...) */
  char bc_name[RO_MAX_BC][16]; /**< their names, e.g. "k(l0)" */
  ro_colloc_check check;       /**< residuals and objective recomputed from the OCP */
  double objective;            /**< objective recomputed from the collocation outputs */
  double objective_sim;        /**< the same objective by CVODES at verify_rtol (NaN if
                                    the simulation has no such figure) */
  double objective_rel_diff;   /**< |objective - objective_sim| / |objective_sim| */
  double objective_init_sim;   /**< objective of the starting curve by CVODES */
  ro_sim_result sim_init;      /**< simulation of the starting curve (initial guess) */
  ro_sim_result sim_opt;       /**< re-simulation of the final curve */
  ro_colloc_traj traj;         /**< collocation solution */
  ro_int nscen;                /**< scenarios of the problem (0: none) */
  ro_scenario_result scen[RO_MAX_SCENARIOS]; /**< [nscen] each one's QF1 (docs/cli.md,
                                                  "scenarios") */
  double t_setup;              /**< model, route, boundary conditions, s */
  double t_guess;              /**< simulation of the starting curve, s */
  double t_transcription;      /**< building the NLP and its initial point, s */
  double t_solve;              /**< Ipopt, s */
  double t_verify;             /**< verification, s */
  double t_total;              /**< everything, s */
  long n_sim;                  /**< CVODES simulations run, all of them (starting curve,
                                    optimizer evaluations, verification) */
  long n_sim_sens;             /**< of which with forward sensitivities (shooting) */
  double t_sim;                /**< wall time of those simulations, s */
  long peak_rss_kb;            /**< peak resident memory of the process, kB */
  int deriv_checked;           /**< 1 if the derivative check ran */
  ro_deriv_check deriv;        /**< its result (at the initial point) */
  char hint[512];              /**< "" or a likely cause of failure found before the
                                    solve: a path bound violated at the end of the route,
                                    on the arc, where the state does not depend on the
                                    transition (docs/collocation.md section 12); when
                                    set, Ipopt is not run: status RO_SOLVE_INFEASIBLE,
                                    0 iterations, the starting point as last iterate */
  ro_feasibility feas;         /**< the feasibility phase before the optimisation (not
                                    run when hint is set) */
  int nmesh;                   /**< NLPs solved (collocation) */
  int nestimates;              /**< error estimates computed: at most one per NLP's
                                    solution (docs/collocation.md section 13) */
  ro_mesh_record mesh[RO_MAX_MESH_RECORDS]; /**< each of them, in order */
  double mesh_tol;             /**< the refinement's target (0: none) */
  int mesh_reached;            /**< 1 if the final estimates are within mesh_tol */
  ro_colloc_estimate_info estimate; /**< error estimates of the final solution */
  double err_objective;        /**< estimate.rel: estimated relative error of the
                                    objective, beside objective_rel_diff, the true one
                                    (NaN: no estimate) */
  double err_state;            /**< estimate.state (NaN: no estimate) */
  double *final_nodes;         /**< [sizes.nnodes] final mesh nodes, owned */
  ro_warm_start *warm;         /**< the final solution for warm starts, owned (NULL if
                                    none) */
  ro_sens_result sens;         /**< shadow prices of a converged solve, and the
                                    parameter derivatives ro_design_options.sens_names
                                    asks for (docs/sensitivity.md) */
} ro_design_result;

/** Options of a solve beyond the problem file. */
typedef struct ro_design_options {
  int check_derivatives;       /**< 1: central-difference check of the NLP Jacobian and
                                    Hessian at the initial point before solving */
  double deriv_atol;           /**< entries below this absolute difference are not compared */
  int no_solve;                /**< 1: stop after the initial point (and the check) */
  const ro_warm_start *warm;   /**< start from this solution (borrowed; NULL: from the
                                    starting curve): its curve, its multipliers, and its
                                    states when the route is the same */
  int warm_mesh;               /**< 1: on the warm start's mesh if the route is the same
                                    (a re-solve); 0, or another route: on the problem's
                                    own first mesh; RO_WARM_MESH_MAPPED: on the warm
                                    start's mesh mapped onto this route whatever the
                                    route, with the final Huber band at once (a
                                    neighbour in a front, docs/collocation.md 17) */
  ro_int deriv_columns;        /**< check_derivatives on a sample: the parameters' columns
                                    and this many others drawn with the fixed seed
                                    RO_DERIV_SEED, each column's every entry (0, or at
                                    least the NLP's size: every column) */
  ro_deriv_progress_fn deriv_progress; /**< progress of the check (NULL: none) */
  void *deriv_progress_ctx;    /**< passed to deriv_progress */
  ro_int nsens;                /**< parameters to differentiate the optimum in (0: none;
                                    at most RO_SENS_MAX_PARAMS) */
  const char *const *sens_names; /**< [nsens] their names (ro_problem_param_get) */
} ro_design_options;

/** ro_design_options.warm_mesh: the warm start's mesh mapped onto any route. */
#define RO_WARM_MESH_MAPPED 2

/** Seed of the derivative check's sample of columns (ro_design_options.deriv_columns). */
#define RO_DERIV_SEED 20261217ull
/** Columns of `railopt solve --check-derivatives` without --all (docs/cli.md). */
#define RO_DERIV_SAMPLE 300

/** One level of a mesh study. */
typedef struct ro_mesh_level {
  double h_max, h_min;         /**< mesh of the level */
  ro_solve_status status;      /**< outcome */
  int iterations;              /**< Ipopt iterations */
  double objective;            /**< collocation objective */
  double objective_sim;        /**< CVODES objective of the level's optimum */
  double A[RO_MAX_COEF];       /**< coefficients */
  double order;                /**< observed order log2(|J(h)-J(h/2)| / |J(h/2)-J(h/4)|)
                                    of the collocation objective J (objective) at the
                                    level and the two before it (NaN on the first two
                                    levels, and when a difference is at the rounding
                                    floor: ro_observed_order, benchmarks.h) */
  double order_sim;            /**< the same of objective_sim, the CVODES objective of
                                    each level's curve (docs/collocation.md 5.4) */
  ro_int nvar;                 /**< NLP size */
  double wall_s;               /**< wall time, s */
} ro_mesh_level;

/** Free what a result owns (NULL allowed). */
void ro_design_result_clear(ro_design_result *r);

/** The boundary conditions of a result: nbc, and for each condition of bc its name
 *  (bc_name) and residual at the final coefficients res->A (bc_res).  bc NULL: nothing. */
void ro_design_result_bc(ro_design_result *res, const ro_bc *bc);

/** The verdict of a finished solve (docs/cli.md, "Exit status"): res->converged = 1 only
 *  when res->info.status is RO_SOLVE_CONVERGED, the CVODES re-simulation completed
 *  (sim_opt.ok) and its objective (objective_sim) is finite; a solver success that fails
 *  the check becomes RO_SOLVE_SIM_FAILED or RO_SOLVE_UNVERIFIED.  Other statuses stay. */
void ro_design_result_verdict(ro_design_result *res);

/** Solve the design problem p.  Returns RO_OK whenever the solver ran (the outcome is
 *  in res: converged or not, with the last iterate); RO_ERR_* for bad input (a bound on
 *  an unknown quantity, inconsistent boundary conditions, ...) with a message.
 *  progress: per-iteration callback (NULL: none). */
ro_status ro_design_solve(const ro_problem *p, const ro_design_options *opt,
                          ro_progress_fn progress, void *progress_ctx, ro_design_result *res,
                          ro_error *err);

/** The result of a design solve of p (with options opt) that another thread is still
 *  running and that will not be waited for (the CLI's watchdog, docs/cli.md "Ctrl-C and
 *  time_limit"): the curve of the solver's latest iterate (ro_solver_snapshot_get; the
 *  starting curve if it has none), its boundary-condition residuals and its CVODES
 *  re-simulation (sim_opt, objective_sim), status `status` (not converged), the
 *  iterations done so far, and why[] in info.ipopt_status_name.  What needs the running
 *  solve's transcription is NaN, not computed: the collocation objective and checks, the
 *  KKT figures, the estimates, the starting curve's simulation.  Reads only p and opt, so
 *  it is safe beside the running solve; returns as ro_design_solve. */
ro_status ro_design_result_snapshot(const ro_problem *p, const ro_design_options *opt,
                                    ro_solve_status status, const char *why,
                                    ro_design_result *res, ro_error *err);

/** The initial point v of the first transcription c of ro_ocp_solve. */
typedef ro_status (*ro_ocp_init_fn)(void *ctx, ro_colloc *c, double *v, ro_error *err);

/** Solve any OCP (a validation problem) by the same sequence of NLPs as ro_design_solve:
 *  the first mesh from ms (|y| by slacks), the interpolant of |y|, refinement while the
 *  estimates exceed ms->tol, each NLP warm-started (docs/collocation.md section 13).
 *  res receives info, sizes, check (residuals and objective of the final point), objective,
 *  the parameters in z[nz], the estimates and the records of every NLP (the design and
 *  simulation fields stay empty). */
ro_status ro_ocp_solve(ro_ocp *ocp, const ro_mesh_settings *ms, const ro_solver_settings *set,
                       ro_objective_kind kind, ro_int obj, ro_ocp_init_fn init, void *init_ctx,
                       ro_design_result *res, ro_error *err);

/** Solve validation problem `name` (benchmarks.h) from its starting guess by
 *  ro_ocp_solve on the first mesh of ms, refined to ms->tol when it is > 0 (set: NULL for
 *  the defaults): out as ro_benchmark_solve's, with the estimate, the final intervals and
 *  the NLPs solved. */
ro_status ro_benchmark_solve_refined(const char *name, const ro_mesh_settings *ms,
                                     const ro_solver_settings *set, ro_benchmark_run *out,
                                     ro_error *err);

/** Mesh study: solve at h, h/2, ..., h/2^(nlev-1) (h_max and h_min both halved) and
 *  fill lev[nlev] with the objective, coefficients and observed order. */
ro_status ro_design_mesh_study(const ro_problem *p, int nlev, ro_mesh_level *lev,
                               ro_error *err);

/** The simulation settings of problem p for model m: its [simulation] settings at rtol
 *  (0: the problem's own), with the objective's output among the outputs whose mean |y|,
 *  mean square and max |y| are integrated (mean_out) when it is one of m's outputs, so
 *  that ro_sim_objective() finds the objective of any model output. */
ro_sim_settings ro_design_sim_settings(const ro_problem *p, const ro_model *m, double rtol);


/** Most starts of a multi-start (ro_design_multistart). */
#define RO_MULTISTART_MAX 64
/** Seed of the random starts when none is given (`railopt solve --multistart N`). */
#define RO_MULTISTART_SEED 1ull
/** Random starts (docs/collocation.md section 16): the starting curvature f = R k must
 *  lie in [0, RO_MULTISTART_F_MAX] at x = j / RO_MULTISTART_GRID, j = 0..GRID, of the
 *  transition; a draw outside is rejected and drawn again, at most RO_MULTISTART_DRAWS
 *  times. */
#define RO_MULTISTART_F_MAX 1.5
/** Points of the curvature check of a random start, minus one. */
#define RO_MULTISTART_GRID 200
/** Draws of one random start before it is given up (reported as failed). */
#define RO_MULTISTART_DRAWS 1000
/** Clustering: two converged optima are one local optimum when their objectives agree
 *  within this relative difference (about case 2's mesh error, collocation against
 *  CVODES; at Ipopt's tol 1e-9 one optimum is reached only to about 2e-6 from other
 *  starts: docs/collocation.md 16.2) ... */
#define RO_MULTISTART_OBJ_RTOL 1e-5
/** ... and their coefficients within max_i |A_i - B_i| <= this * max(1, max_i |B_i|). */
#define RO_MULTISTART_COEF_RTOL 1e-2

/** How a start of a multi-start began. */
typedef enum ro_start_kind {
  RO_START_STANDARD = 0, /**< the standard curve of the degree */
  RO_START_PARABOLA,     /**< the parabola A_3 = 1/6 */
  RO_START_RANDOM        /**< a random draw around the standard curve */
} ro_start_kind;

/** What one design solve gave, in brief: the figures a multi-start keeps of each start
 *  (ro_multistart_start) and a front of each point (ro_pareto_point, pareto.h). */
typedef struct ro_solve_outcome {
  ro_solve_status status;      /**< the solve's verdict (RO_SOLVE_NOT_RUN: not solved) */
  int converged;               /**< 1: converged and verified (ro_design_result_verdict) */
  int iterations;              /**< Ipopt iterations, all meshes */
  double objective;            /**< collocation objective at the final point (NaN: none) */
  double objective_sim;        /**< the same by CVODES (verify_rtol) */
  double qf1_sim;              /**< QF1 = mean |a_b| of the final curve by CVODES (NaN:
                                    the re-simulation failed) */
  double A[RO_MAX_COEF];       /**< final coefficients */
} ro_solve_outcome;

/** One start of a multi-start and what its solve gave. */
typedef struct ro_multistart_start {
  ro_start_kind kind;          /**< how it began */
  char kind_name[12];          /**< its name: "standard", "parabola" or "random" */
  int draws;                   /**< random start: draws until one was accepted (0 else) */
  double rho;                  /**< random start: max |f - f_standard| of the draw (0 else) */
  ro_status error;             /**< RO_OK, or why the start could not be solved (message) */
  char message[RO_ERROR_LEN];  /**< "" or the error of the start */
  ro_solve_outcome outcome;    /**< what its solve gave (status RO_SOLVE_NOT_RUN after
                                    an error) */
  double A0[RO_MAX_COEF];      /**< starting coefficients (projected onto the conditions) */
  double wall_s;               /**< wall time of the start, s */
  int cluster;                 /**< local optimum it belongs to, 1 = the lowest objective;
                                    0: not converged */
} ro_multistart_start;

/** A multi-start and its result. */
typedef struct ro_multistart {
  int nstarts;                 /**< starts run (1..RO_MULTISTART_MAX) */
  unsigned long long seed;     /**< seed of the random starts */
  ro_int ncoef;                /**< coefficients A_3..A_n */
  ro_multistart_start start[RO_MULTISTART_MAX]; /**< each start, in order */
  int nclusters;               /**< distinct local optima among the converged starts */
  int best;                    /**< start of the lowest converged objective (-1: none) */
  ro_design_result result;     /**< the full result of start best (of start 0 when none
                                    converged), owned: ro_multistart_clear */
  double t_total;              /**< wall time of all starts, s */
} ro_multistart;

/** Progress of a multi-start: called after start k (0-based) of ms. */
typedef void (*ro_multistart_fn)(void *ctx, const ro_multistart *ms, int k);

/** Multi-start (docs/collocation.md section 16): solve p from nstarts starting curves,
 *  one after the other: the standard curve, the parabola, then nstarts - 2 random
 *  curves A = A_p + N (z_std + delta) drawn with splitmix64 from seed, delta uniform in
 *  a box, scaled so that max_x |f - f_std| = rho, rho uniform in [0.05, 0.5], and
 *  accepted only if 0 <= f <= RO_MULTISTART_F_MAX on the grid.  The file's [curve]
 *  initial is not used.  A start that fails (no accepted draw, a solver error) is
 *  recorded and the others go on.  The converged optima are clustered
 *  (RO_MULTISTART_OBJ_RTOL and RO_MULTISTART_COEF_RTOL, each start compared with the
 *  first member of each cluster).  Returns RO_OK when a start produced a result
 *  (whatever its outcome), the first start's error when none did, RO_ERR_INPUT for a problem that is not of the polynomial family or nstarts
 *  outside 1..RO_MULTISTART_MAX.  progress: per-iteration callback of each solve;
 *  on_start after each start (both NULL: none). */
ro_status ro_design_multistart(const ro_problem *p, int nstarts, unsigned long long seed,
                               ro_progress_fn progress, void *progress_ctx,
                               ro_multistart_fn on_start, void *start_ctx,
                               ro_multistart *ms, ro_error *err);

/** 1 if two converged optima are the same local optimum by the rule of
 *  ro_design_multistart: |Ja - Jb| <= RO_MULTISTART_OBJ_RTOL max(|Ja|, |Jb|) and
 *  max_i |A_i - B_i| <= RO_MULTISTART_COEF_RTOL max(1, max_i |B_i|) over n coefficients. */
int ro_multistart_same(double Ja, const double *A, double Jb, const double *B, ro_int n);

/** Free what ms owns (its result). */
void ro_multistart_clear(ro_multistart *ms);


#ifdef __cplusplus
}
#endif
#endif
