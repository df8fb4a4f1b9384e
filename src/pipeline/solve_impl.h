/* Private state of a design solve (solve.c, solve_mesh.c). */
#ifndef RAILOPT_SOLVE_IMPL_H
#define RAILOPT_SOLVE_IMPL_H

#include "railopt/pipeline.h"
#include "railopt/design.h"
#include "railopt/model.h"

typedef struct solve_ctx {
  const ro_problem *p;  /* the design problem (NULL: another OCP, ro_ocp_solve) */
  const ro_mesh_settings *mesh;     /* target mesh settings (p->mesh for a design) */
  const ro_solver_settings *solver; /* Ipopt settings */
  ro_objective_kind kind;           /* objective kind */
  ro_model *model;
  ro_bc *bc;
  ro_route route;       /* with the starting coefficients */
  ro_ocp *ocp;
  ro_int obj;           /* objective output */
  ro_mesh_settings ms;  /* settings of the current transcription */
  ro_colloc *col;       /* the current transcription */
  double *v, *mg, *ml, *mu; /* its point and multipliers (one block from v) */
  ro_progress_fn progress;  /* per-iteration callback (NULL: none) */
  void *progress_ctx;
  const ro_warm_start *warm; /* start from this solution (NULL: the starting curve) */
  int warm_mesh;            /* 1: on its mesh, mapped */
  double band;              /* the current transcription's Huber band (relative; 0: none) */
  int estimated;            /* 1: the current solution's estimates are in the result */
} solve_ctx;

/* Huber bands of the interpolant of |y|, relative to the output's scale
 * (docs/collocation.md section 5.3): the first NLP after the slacks, and the last one's,
 * RO_SOLVE_ABS_BAND_LAST, or RO_SOLVE_ABS_BAND_TIGHT when mesh_tol <= RO_SOLVE_TIGHT_TOL;
 * in between each NLP has a tenth of the last one's. */
#define RO_SOLVE_ABS_BAND_FIRST 1e-3
#define RO_SOLVE_ABS_BAND_LAST 1e-4
#define RO_SOLVE_ABS_BAND_TIGHT 1e-5
#define RO_SOLVE_TIGHT_TOL 1e-6

/* 1 if the objective has a mean_abs term (the interpolant of |y| and its bands apply). */
static inline int ro_solve_has_abs(const solve_ctx *c)
{
  return c->p ? ro_objective_uses(&c->p->objective, RO_OBJ_MEAN_ABS) : c->kind == RO_OBJ_MEAN_ABS;
}

/* The last NLP's band for the settings of c (solve_mesh.c). */
double ro_solve_band_final(const solve_ctx *c);

/* The model, the starting curve and its boundary conditions of c->p (and c->warm) into
 * c, the starting coefficients into res (solve.c). */
ro_status ro_solve_setup(solve_ctx *c, ro_design_result *res, ro_error *err);

/* The design OCP of the problem: with [route] length = free, l0 an unknown and the
 * objective's integrand scaled (ro_design_ocp_create_length); c->obj is then the index
 * of the output the objective integrates (docs/problem-file.md, "Free length"). */
ro_status ro_solve_design_ocp(solve_ctx *c, ro_error *err);
/* P_CT's windows and composite rows into the OCP when the objective names P_CT as the
 * objective or a bound (solve_pct.c; docs/comfort.md section 10). */
void ro_solve_pct_rows(ro_ocp *ocp, const ro_problem *p);

/* The Hessian of the current transcription as the solver settings ask (solve_mesh.c). */
ro_status ro_solve_set_hessian(solve_ctx *c, ro_error *err);

/* The derivative check of opt at the current point, if it asks for one (solve_check.c). */
ro_status ro_solve_check_derivs(solve_ctx *c, const ro_design_options *opt,
                                ro_design_result *res, ro_error *err);

/* The feasibility phase (feasibility.c, docs/collocation.md 15) into res->feas: run when
 * the problem has path bounds and asks for it; a conflict is res->feas.conflict. */
ro_status ro_solve_feasibility(solve_ctx *c, ro_design_result *res, ro_error *err);

/* Point and multipliers for the current transcription (the old ones freed). */
ro_status ro_solve_alloc_point(solve_ctx *c, ro_error *err);

/* The form of |y| of the first solve: slacks, whose barrier copes with a start far from
 * the optimum (docs/collocation.md section 5.3). */
ro_abs_quad ro_solve_first_abs(const ro_problem *p);

/* The mesh settings of the first solve: ms with h_max = h_first (h_min scaled alike) when
 * ms refines (tol > 0) and names one (docs/collocation.md section 13.3). */
ro_mesh_settings ro_solve_first_mesh(const ro_mesh_settings *ms);

/* The scheme of the first solve (docs/collocation.md section 11). */
ro_scheme ro_solve_first_scheme(const ro_problem *p);

/* Solve on the first mesh from the initial point in c (warm: its multipliers too), then
 * on the interpolant form and on refined meshes, each warm-started from the last
 * (solve_mesh.c). */
ro_status ro_solve_mesh(solve_ctx *c, int warm, ro_design_result *res, ro_error *err);

/* The first NLP from a warm start: the old mesh mapped onto this route (warm_mesh) or the
 * problem's, the point and multipliers transferred (warm.c). */
ro_status ro_solve_warm_setup(solve_ctx *c, const ro_warm_start *w, int warm_mesh,
                              ro_design_result *res, ro_error *err);

/* The final solution kept in res->warm (warm.c). */
ro_status ro_solve_keep_warm(solve_ctx *c, ro_design_result *res, ro_error *err);

/* Shadow prices of the active sides of the bounds of [constraints] into res->sens
 * (shadow.c, docs/sensitivity.md 5). */
void ro_solve_shadow_prices(const solve_ctx *c, ro_design_result *res);

/* Shadow prices of a converged solve, and the derivatives of the optimum with respect
 * to the parameters opt asks for (sensitivity.c, docs/sensitivity.md). */
ro_status ro_solve_sensitivity(solve_ctx *c, const ro_design_options *opt,
                               ro_design_result *res, ro_error *err);

#endif
