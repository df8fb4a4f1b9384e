/**
 * @file design.h
 * @brief The design problem as an OCP: a vehicle model on a route whose transition
 *        coefficients are the parameters (docs/collocation.md, "The design OCP").
 *
 * Parameters p = z, the free coefficients of the null-space parametrization
 * A = A_p + N z (bc.h), so the boundary conditions hold at every iterate.  States are
 * the model's, starting from the straight-track equilibrium x(0) = 0 with the end state
 * free.  Outputs are the model's outputs followed by RO_DG_N geometry quantities at the
 * car-body position s (curvature, cant, ramp inclination, ...), on which path bounds
 * may be put; those linear in the coefficients are flagged linear_p.
 *
 * Second derivatives (docs/collocation.md section 7.3): the OCP's hess is the model's
 * second-order callback carried to (x, z) by the chain rule through the samples, with
 * the curvature of the cant samples in A (ro_route_cant_d2A).  For a model without a
 * callback it differences the model's Jacobians (ro_model_hess_diff) and is marked
 * hess_by_differences, so that `hessian = exact` uses the transcription's cheaper
 * differences.
 */
#ifndef RAILOPT_DESIGN_H
#define RAILOPT_DESIGN_H

#include "railopt/bc.h"
#include "railopt/common.h"
#include "railopt/geometry.h"
#include "railopt/model.h"
#include "railopt/ocp.h"
#include "railopt/transcription.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Geometry outputs of the design OCP, after the model's outputs. */
enum ro_design_geom_output {
  RO_DG_K = 0,  /**< "k": curvature, 1/m */
  RO_DG_DK,     /**< "dk": dk/ds, 1/m^2 */
  RO_DG_DDK,    /**< "ddk": d2k/ds2, 1/m^3 */
  RO_DG_PSI,    /**< "psi": heading, rad */
  RO_DG_Y,      /**< "y": offset of the centre line, m */
  RO_DG_H,      /**< "h": cant, m */
  RO_DG_DH,     /**< "dh": ramp inclination dh/ds, - */
  RO_DG_PHI,    /**< "phi": cant angle, rad */
  RO_DG_DPHI,   /**< "dphi": dphi/ds, rad/m */
  RO_DG_N       /**< number of geometry outputs */
};

/** The geometry outputs of g in the order of ro_design_geom_output (v[RO_DG_N]); also
 *  for a ro_geom of derivatives (d/dA_i), giving the outputs' derivatives. */
void ro_design_geom_values(const ro_geom *g, double *v);

/** Create the design OCP.  route: copied (its curve holds the starting coefficients for
 *  families without free ones); model and bc: borrowed, must outlive the OCP; bc NULL
 *  means no free parameters (the curve is fixed).  *out owned by the caller. */
ro_status ro_design_ocp_create(const ro_route *route, const ro_model *model,
                               const ro_bc *bc, ro_ocp **out, ro_error *err);

/** Apply path bounds by name: a model output, a geometry output or a state.  An
 *  unknown name gives `file:line: name: unknown quantity (allowed: ...)`. */
ro_status ro_design_set_bounds(ro_ocp *ocp, const ro_bound_spec *b, ro_int nb,
                               const char *file, ro_error *err);

/** Coefficients A[ncoef] of the parameters z of a design OCP (the starting curve's when
 *  it has no free parameters). */
void ro_design_coeffs(const ro_ocp *ocp, const double *z, double *A);

/** The route of a design OCP with the coefficients of z (copied into *route). */
void ro_design_route(const ro_ocp *ocp, const double *z, ro_route *route);

#ifdef __cplusplus
}
#endif
#endif
