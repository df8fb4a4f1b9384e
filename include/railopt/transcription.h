/**
 * @file transcription.h
 * @brief Direct collocation along the route: mesh, schemes, objective and path bounds.
 *
 * Third stage of the pipeline (docs/collocation.md).  An optimal control problem
 * (ocp.h) is transcribed on a mesh whose nodes include every breakpoint into one
 * sparse NLP (nlp.h) in the parameters, the states at every collocation point and
 * one slack per quadrature point of the objective.
 */
#ifndef RAILOPT_TRANSCRIPTION_H
#define RAILOPT_TRANSCRIPTION_H

#include "railopt/common.h"
#include "railopt/nlp.h"
#include "railopt/ocp.h"
#include "railopt/solver.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Collocation schemes. */
typedef enum ro_scheme {
  RO_SCHEME_TRAPEZOIDAL = 0,   /**< trapezoidal rule, order 2 */
  RO_SCHEME_HERMITE_SIMPSON,   /**< Hermite-Simpson, separated form, order 4 */
  RO_SCHEME_RADAU3,            /**< 3-stage Radau IIA, order 5, L-stable */
  RO_SCHEME_COUNT
} ro_scheme;

/** Name of a scheme ("trapezoidal", "hermite-simpson", "radau3"). */
const char *ro_scheme_name(ro_scheme s);
/** Scheme from its name, -1 if unknown. */
int ro_scheme_from_name(const char *name);

/** Default scheme: Radau IIA, whose order 5 the interpolant of |y| keeps, and the only
 *  L-stable one, for which the error estimates hold on the stiff vehicle model
 *  (docs/collocation.md sections 11.5 and 13). */
#define RO_MESH_SCHEME_DEFAULT RO_SCHEME_RADAU3
/** Default largest interval of the first mesh, m (docs/collocation.md section 11.5; Radau
 *  IIA from the starting curve did not converge at 4 m). */
#define RO_MESH_HMAX_DEFAULT 2.0
/** Default first interval after a breakpoint, m (= h_max: uniform pieces). */
#define RO_MESH_HMIN_DEFAULT 2.0
/** Default growth ratio of graded intervals. */
#define RO_MESH_GROWTH_DEFAULT 1.5
/** Most intervals of a mesh, first or refined: beyond it the NLP (intervals x points x
 *  states unknowns, their Jacobian's entries in ro_int) would not fit in memory or in
 *  ro_int (docs/collocation.md, "Mesh"; docs/problem-file.md, "Sizes"). */
#define RO_MESH_MAX_INTERVALS 50000

/** How the integral of |y| (objective kind mean_abs) is transcribed
 *  (docs/collocation.md section 5). */
typedef enum ro_abs_quad {
  RO_ABS_INTERPOLANT = 0, /**< exact int |p| of each interval's interpolating polynomial of
                               y between its real roots: the scheme's order */
  RO_ABS_SLACKS,          /**< slacks sigma >= +-y at the quadrature points: order 2 */
  RO_ABS_AUTO,            /**< the interpolant for Hermite-Simpson and Radau IIA, slacks for
                               the trapezoidal rule (whose linear interpolant gains no
                               order) */
  RO_ABS_COUNT
} ro_abs_quad;

/** The form auto stands for with scheme s (others unchanged). */
ro_abs_quad ro_abs_quad_resolve(ro_abs_quad q, ro_scheme s);

/** Name of an ro_abs_quad ("interpolant", "slacks", "auto"). */
const char *ro_abs_quad_name(ro_abs_quad q);
/** ro_abs_quad from its name, -1 if unknown. */
int ro_abs_quad_from_name(const char *name);

/** Default transcription of |y|. */
#define RO_MESH_ABS_DEFAULT RO_ABS_AUTO
/** Default target of the adaptive mesh refinement, mesh_tol: the curve's CVODES QF1 then
 *  lands within 1e-7 of the integrator-exact optimum on cases 2, 4, 14 (0: no refinement;
 *  docs/collocation.md sections 11.5 and 13). */
#define RO_MESH_TOL_DEFAULT 1e-4
/** Default largest number of refinements after the first mesh. */
#define RO_MESH_MAX_REFINE_DEFAULT 8

/** Mesh settings. */
typedef struct ro_mesh_settings {
  ro_scheme scheme;  /**< collocation scheme */
  double h_max;      /**< largest interval, in the units of s (m for routes) */
  double h_min;      /**< first interval after each breakpoint (h_min = h_max: uniform) */
  double h_first;    /**< largest interval of the first NLP's mesh when tol > 0 (0: h_max),
                          h_min scaled by h_first / h_max (docs/collocation.md 13.3) */
  double growth;     /**< ratio of successive graded intervals, > 1 */
  ro_abs_quad abs_quad; /**< transcription of the mean_abs objective */
  double tol;        /**< mesh_tol: estimated relative error of the objective and of the
                          states to refine the mesh to (0: no refinement, one mesh) */
  int max_refine;    /**< largest number of refined meshes after the first */
} ro_mesh_settings;

/** Defaults (RO_MESH_*_DEFAULT). */
ro_mesh_settings ro_mesh_settings_default(void);
/** Number of intervals the first mesh gives a piece of length len (m) between two
 *  breakpoints, computed in double without building it (so it never overflows): the
 *  bound that ro_mesh_build and the problem loader compare with RO_MESH_MAX_INTERVALS. */
double ro_mesh_piece_intervals(double len, const ro_mesh_settings *ms);

/** Objective kinds over one output y(s) on [s0, s1] (docs/collocation.md, "Objective"). */
typedef enum ro_objective_kind {
  RO_OBJ_MEAN_ABS = 0,   /**< (1/L) int |y| ds via slacks sigma >= +-y (QF1) */
  RO_OBJ_MEAN_SQUARE,    /**< (1/L) int y^2 ds */
  RO_OBJ_MAX_ABS,        /**< max |y| over the quadrature points, one slack */
  RO_OBJ_INTEGRAL,       /**< int y ds (signed, Lagrange term; validation problems) */
  RO_OBJ_COUNT
} ro_objective_kind;

/** Name of an objective kind ("mean_abs", "mean_square", "max_abs", "integral"). */
const char *ro_objective_name(ro_objective_kind k);
/** Objective kind from its name, -1 if unknown. */
int ro_objective_from_name(const char *name);

/** Longest name of a quantity (model output, state or geometry field). */
#define RO_NAME_LEN 32

/** One weighted term of an objective: weight x kind(output). */
typedef struct ro_objective_term {
  char output[RO_NAME_LEN];  /**< output name */
  double weight;             /**< weight (> 0) */
  ro_objective_kind kind;    /**< its kind */
} ro_objective_term;

/** The objective: a kind applied to one named output, or the weighted sum
 *  sum_t weight_t kind_t(output_t) of nterm terms, each of its own kind
 *  (docs/collocation.md section 5.6; several objective scenarios, docs/problem-file.md
 *  "[scenario NAME]"). */
typedef struct ro_objective_spec {
  ro_objective_kind kind;    /**< kind (with terms: of the terms written W*NAME) */
  char output[RO_NAME_LEN];  /**< output name (default "a_b"); with terms the first's */
  int nterm;                 /**< weighted terms (0: the one output, weight 1) */
  ro_objective_term term[RO_OCP_MAX_OBJ_TERMS]; /**< [nterm] the terms */
  int worst;                 /**< 1: the worst case max_t weight_t kind_t(output_t) of the
                                  terms (`combine = worst`, section 5.7), 0: their sum */
  int pct;                   /**< EN 12299's P_CT as the objective (`[objective] pct`, docs/
                                  comfort.md section 10): 1 standing, 2 seated, 0 none */
  int pct_bound;             /**< P_CT <= pct_hi (`[constraints] pct_standing` or
                                  `pct_seated`): 1 standing, 2 seated, 0 none */
  double pct_hi;             /**< that bound */
  int pct_term;              /**< with pct or pct_bound: the first of the three max_abs
                                  terms a_pf, jerk_pf, roll_f (section 10) */
} ro_objective_spec;

/** 1 if the objective has a term of kind k (without terms: its kind is k), else 0. */
int ro_objective_uses(const ro_objective_spec *o, ro_objective_kind k);
/** The kind of its first term (without terms: its kind): the kind to transcribe with. */
ro_objective_kind ro_objective_first_kind(const ro_objective_spec *o);
/** The objective in words into buf[len] (NUL-terminated, truncated to fit): `KIND of
 *  OUTPUT`, or with terms `sum of N terms W*KIND(NAME) + ...` (`worst case of N terms
 *  ...` under combine = worst; `P_CT standing % (EN 12299, NLP's upper bound)` with
 *  `[objective] pct`), as the text reports print it (docs/cli.md).  Returns buf. */
const char *ro_objective_describe(const ro_objective_spec *o, char *buf, size_t len);

/** A bound lo <= q(s) <= hi on a named quantity at every collocation point. */
typedef struct ro_bound_spec {
  char name[RO_NAME_LEN];  /**< model output, state, or geometry field (k, dk, h, dh, ...) */
  double lo;               /**< lower bound (-HUGE_VAL: none) */
  double hi;               /**< upper bound (HUGE_VAL: none) */
  int line;                /**< line in the problem file (0 if not from a file) */
} ro_bound_spec;

/** The transcription of one OCP on one mesh (opaque). */
typedef struct ro_colloc ro_colloc;

/** Sizes of a transcription. */
typedef struct ro_colloc_sizes {
  ro_int nintervals;  /**< mesh intervals */
  ro_int nnodes;      /**< mesh nodes (nintervals + 1) */
  ro_int npoints;     /**< evaluation points (collocation points, two at a breakpoint node
                           of a scheme that evaluates f at both ends) */
  ro_int nvar;        /**< NLP variables */
  ro_int ncon;        /**< NLP constraints */
  ro_int nnz_jac;     /**< Jacobian triplets */
  ro_int nnz_hess;    /**< Hessian triplets (lower triangle) */
} ro_colloc_sizes;

/** Transcribe ocp (borrowed: must outlive the transcription) on a mesh built from ms
 *  and the OCP's breakpoints.  The objective is `kind` over output obj_output (-1: no
 *  objective, a feasibility problem).  *out owned by the caller (ro_colloc_free). */
ro_status ro_colloc_create(const ro_ocp *ocp, const ro_mesh_settings *ms,
                           ro_objective_kind kind, ro_int obj_output, ro_colloc **out,
                           ro_error *err);

/** The same on given mesh nodes[nnodes] (copied): strictly increasing from s0 to s1,
 *  every breakpoint of the OCP among them (a refined or a neighbouring mesh).  ms gives
 *  the scheme and the form of |y|; its widths are not used. */
ro_status ro_colloc_create_on_nodes(const ro_ocp *ocp, const ro_mesh_settings *ms,
                                    const double *nodes, ro_int nnodes,
                                    ro_objective_kind kind, ro_int obj_output,
                                    ro_colloc **out, ro_error *err);

/** Free (NULL allowed). */
void ro_colloc_free(ro_colloc *c);

/** Warm start of `to` from a solution of `from`, another transcription of the same OCP
 *  (a refined mesh, a neighbouring mesh, the other form of |y|; docs/collocation.md
 *  section 14): v[nvar] the states of from's collocation polynomial at to's points, its
 *  controls and parameters, slacks from the outputs; mg[ncon], ml[nvar], mu_x[nvar] the
 *  multipliers (Ipopt's signs) transferred from from's mult_g mg0: defect rows through
 *  the costate, path rows from the nearest point, the objective's rows exactly; bound
 *  multipliers and the other inequality rows on the central path mu / gap. */
ro_status ro_colloc_warm_start(ro_colloc *from, const double *v0, const double *mg0,
                               ro_colloc *to, double mu, double *v, double *mg, double *ml,
                               double *mu_x, ro_error *err);

/** What NLP variable j is, into buf[len]: "parameter z2", "state y_b at s = 12.5 m",
 *  "control u at s = ...", "objective slack at s = ...", "max-abs bound tau". */
void ro_colloc_var_name(const ro_colloc *c, ro_int j, char *buf, size_t len);

/** What NLP row i is, into buf[len]: "defect 1 of state y_b on [10, 12.5] m", "path
 *  bound on u_1 at s = ...", "objective row 2 at s = ...", "endpoint condition 1". */
void ro_colloc_con_name(const ro_colloc *c, ro_int i, char *buf, size_t len);

/** The OCP output whose path bound NLP row i is (y_lo <= y <= y_hi at a point), -1 for
 *  any other row: the rows the feasibility phase relaxes (docs/collocation.md 15). */
ro_int ro_colloc_row_output(const ro_colloc *c, ro_int i);

/** The NLP view of the transcription, for ro_solver_solve (borrowed). */
const ro_nlp *ro_colloc_nlp(const ro_colloc *c);

/** How the transcription forms the Hessian of the Lagrangian (docs/collocation.md
 *  section 7). */
typedef enum ro_colloc_hessian {
  RO_COLLOC_HESS_EXACT = 0, /**< the OCP's analytic second derivatives (its hess, unless
                                 hess_by_differences); central differences for an OCP
                                 without them (the fallback; ro_colloc_hessian_method says
                                 which).  The default */
  RO_COLLOC_HESS_OCP,       /**< the OCP's hess whatever it is (also one that differences
                                 inside: checks and benchmarks) */
  RO_COLLOC_HESS_CENTRAL,   /**< central differences of the Jacobian, point by point */
  RO_COLLOC_HESS_FORWARD    /**< forward differences of the Jacobian */
} ro_colloc_hessian;

/** Choose the Hessian (setup: rebuilds its triplet structure when the method changes,
 *  so call it before handing the NLP to a solver).  RO_ERR_INPUT for RO_COLLOC_HESS_OCP
 *  when the OCP has no hess; after RO_ERR_NOMEM the NLP has no Hessian (nnz_hess = 0:
 *  the solver falls back to limited-memory) until a later call succeeds. */
ro_status ro_colloc_set_hessian(ro_colloc *c, ro_colloc_hessian how, ro_error *err);

/** The transcription's method for a solver Hessian choice (solver.h): exact -> EXACT,
 *  differences -> CENTRAL, forward -> FORWARD, limited-memory (Ipopt approximates the
 *  Hessian and never calls the callback) -> EXACT. */
ro_colloc_hessian ro_colloc_hessian_for(ro_hessian h);

/** The Hessian in use: "exact" (the OCP's analytic second derivatives),
 *  "model-differences" (the OCP's hess over a model differenced by ro_model_hess_diff),
 *  "differences" (central differences of the Jacobian) or "forward". */
const char *ro_colloc_hessian_method(const ro_colloc *c);

/** Huber band of the interpolant of |y| in the NLP, relative to the objective output's
 *  scale (0: the exact int |p|, the default; docs/collocation.md section 5.3).  The
 *  objective reported by ro_colloc_verify is the exact one. */
void ro_colloc_set_abs_band(ro_colloc *c, double rel);

/** Sizes. */
void ro_colloc_get_sizes(const ro_colloc *c, ro_colloc_sizes *sz);

/** Mesh nodes [nnodes] (borrowed). */
const double *ro_colloc_nodes(const ro_colloc *c);

/** Initial guess: parameters p[np], states (and controls, u may be NULL) interpolated
 *  linearly from a trajectory of n samples s[n] (non-decreasing; a repeated s is a jump:
 *  the left value serves the left side), x[n*nx] row-major, u[n*nu]; slacks set
 *  consistently.  v[nvar] receives the NLP point. */
ro_status ro_colloc_guess(ro_colloc *c, const double *p, ro_int n, const double *s,
                          const double *x, const double *u, double *v, ro_error *err);

/** Parameters of an NLP point: p[np]. */
void ro_colloc_get_params(const ro_colloc *c, const double *v, double *p);

/** Evaluation point k of NLP point v: its s, side, states x[nx], controls u[nu] (may be
 *  NULL) and outputs y[ny] (may be NULL; evaluated).  Returns 0 or the OCP's error. */
int ro_colloc_get_point(ro_colloc *c, const double *v, ro_int k, double *s, int *side,
                        double *x, double *u, double *y);

/** Independent check of an NLP point against the raw OCP. */
typedef struct ro_colloc_check {
  double defect_max;     /**< max |defect| / x_scale over all collocation equations */
  double bound_viol;     /**< max violation of the output path bounds (units of the output) */
  double var_bound_viol; /**< max violation of the variable bounds */
  double endpoint_viol;  /**< max violation of the linear endpoint rows */
  double objective;      /**< objective recomputed from the outputs (no slacks), plus the
                              terminal cost phi(x(s1), p) when the OCP has one */
  double objective_nlp;  /**< objective as the NLP sees it (with slacks) */
} ro_colloc_check;

/** Recompute the constraint residuals and the objective of v from the OCP. */
ro_status ro_colloc_verify(ro_colloc *c, const double *v, ro_colloc_check *chk,
                           ro_error *err);

/** A posteriori error estimates of a solution (docs/collocation.md section 13). */
typedef struct ro_colloc_estimate_info {
  double objective;  /**< the objective recomputed from the outputs (exact int |p|) */
  double error;      /**< estimated J_exact - J_collocation, units of the objective:
                          quad + dwr */
  double quad;       /**< its part from the objective's quadrature on each interval */
  double dwr;        /**< its part from the dynamics: the defect rows' residual at the
                          re-integrated states weighted by their multipliers */
  double rel;        /**< |error| / |objective|: the estimated relative error of the
                          objective */
  double bound;      /**< sum over the intervals of |quad_k + dwr_k| (no cancellation
                          between intervals) */
  double rel_bound;  /**< bound / |objective| */
  double state;      /**< max over intervals, points and states of |Xf - X| / x_scale, Xf
                          the interval solved again on two half-steps: the estimated
                          relative error of the states */
  ro_int nfail;      /**< intervals whose local solution failed (estimates infinite) */
} ro_colloc_estimate_info;

/** Error estimates of the solution v with defect multipliers in mg (Ipopt's mult_g) into
 *  est, and per interval (arrays [nintervals], may be NULL) eta_obj[k] = |quad_k +
 *  dwr_k| (units of the objective; the two parts cancel where a stiff component's
 *  boundary layer follows a breakpoint) and eta_state[k] (relative to x_scale).  Evaluates
 *  the OCP at a few points inside every interval. */
ro_status ro_colloc_estimate(ro_colloc *c, const double *v, const double *mg, double *eta_obj,
                             double *eta_state, ro_colloc_estimate_info *est, ro_error *err);

/** Refined mesh nodes for c from the per-interval estimates (docs/collocation.md section
 *  13): interval k is split into m_k parts (equal, or growing by RO_REFINE_GRADE from a
 *  breakpoint at its start), m_k = ceil(max((eta_obj_k / b_k)^(1/p),
 *  (eta_state_k / tol_state)^(1/q))), at most RO_REFINE_MAX_SPLIT, with b_k = tol_obj h_k
 *  / L the interval's share of the objective's tolerance (units of the objective), p the
 *  scheme's order and q its interpolant's local order; two neighbours far below both
 *  targets are merged (never across a breakpoint, never wider than h_cap).  *nodes
 *  allocated (ro_free). */
ro_status ro_colloc_refine(const ro_colloc *c, const double *eta_obj, const double *eta_state,
                           double tol_obj, double tol_state, double h_cap, double **nodes,
                           ro_int *nnodes, ro_error *err);

/** Points (both ends included) and defect blocks of an interval of scheme s. */
void ro_scheme_sizes(ro_scheme s, int *npts, int *ndef);

/** A solution in portable form (warm starts, docs/collocation.md section 14):
 *  X[nintervals * npts * nx] the states at every scheme point, interval by interval;
 *  L[nintervals * ndef * nx] the defect rows' multipliers (the first rows of mult_g). */
void ro_colloc_export(const ro_colloc *c, const double *v, const double *mg, double *X,
                      double *L);

/** The inverse: v from the parameters p[np] and X (slacks and eta from the outputs,
 *  controls 0), mg from L (the other rows 0).  Errors if the OCP cannot be evaluated. */
ro_status ro_colloc_import(ro_colloc *c, const double *p, const double *X, const double *L,
                           double *v, double *mg, ro_error *err);

/** Largest number of parts an interval is split into by one refinement. */
#define RO_REFINE_MAX_SPLIT 8
/** Fraction of mesh_tol that a refined mesh aims at (the loop stops below mesh_tol). */
#define RO_REFINE_SAFETY 0.5
/** Ratio of successive parts of an interval split after a breakpoint. */
#define RO_REFINE_GRADE 2.0

#ifdef __cplusplus
}
#endif
#endif
