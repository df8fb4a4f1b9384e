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

/** Default scheme, chosen from the accuracy-per-cost figures in docs/collocation.md: the
 *  kinks of |a_b| at its zero crossings limit every scheme to order 2 in QF1, so the
 *  cheapest second-order scheme wins. */
#define RO_MESH_SCHEME_DEFAULT RO_SCHEME_TRAPEZOIDAL
/** Default largest interval, m (docs/collocation.md, "Choice of the default"). */
#define RO_MESH_HMAX_DEFAULT 0.5
/** Default first interval after a breakpoint, m (= h_max: uniform pieces). */
#define RO_MESH_HMIN_DEFAULT 0.5
/** Default growth ratio of graded intervals. */
#define RO_MESH_GROWTH_DEFAULT 1.5

/** Mesh settings. */
typedef struct ro_mesh_settings {
  ro_scheme scheme;  /**< collocation scheme */
  double h_max;      /**< largest interval, in the units of s (m for routes) */
  double h_min;      /**< first interval after each breakpoint (h_min = h_max: uniform) */
  double growth;     /**< ratio of successive graded intervals, > 1 */
} ro_mesh_settings;

/** Defaults (RO_MESH_*_DEFAULT). */
ro_mesh_settings ro_mesh_settings_default(void);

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

/** The objective: a kind applied to one named output. */
typedef struct ro_objective_spec {
  ro_objective_kind kind;    /**< kind */
  char output[RO_NAME_LEN];  /**< output name (default "a_b") */
} ro_objective_spec;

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

/** Free (NULL allowed). */
void ro_colloc_free(ro_colloc *c);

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
  double objective;      /**< objective recomputed from the outputs (no slacks) */
  double objective_nlp;  /**< objective as the NLP sees it (with slacks) */
} ro_colloc_check;

/** Recompute the constraint residuals and the objective of v from the OCP. */
ro_status ro_colloc_verify(ro_colloc *c, const double *v, ro_colloc_check *chk,
                           ro_error *err);

#ifdef __cplusplus
}
#endif
#endif
