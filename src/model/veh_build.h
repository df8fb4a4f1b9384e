/* Assembly of an element-based vehicle model from its specification (vehicle.h;
 * docs/vehicle-model.md section 7): the steps of ro_vehicle_create, in order. */
#ifndef RAILOPT_VEH_BUILD_H
#define RAILOPT_VEH_BUILD_H

#include "veh_impl.h"

#include <stddef.h>

/* Route positions and the states: order, names, scales (veh_layout.c); 0 on no memory. */
int veh_layout_states(veh_model *m);
/* The outputs: order, names, units, kinds (veh_layout.c); 0 on no memory. */
int veh_layout_outputs(veh_model *m);
/* The groups, their local inputs and the element assignment (veh_groups.c). */
ro_status veh_groups_build(veh_model *m, ro_error *err);
/* Rest deflections, static preloads and the gravity calibration that makes the rest
 * state an equilibrium to the last bit (veh_statics.c). */
ro_status veh_statics(veh_model *m, ro_error *err);
/* Jacobian patterns (by probing) and the Hessian pattern with each group's map into it
 * (veh_groups.c). */
ro_status veh_patterns(veh_model *m, ro_error *err);

/* The model's evaluation without the final division of the state rows by v (the rows
 * hold time rates), and its Hessian (veh_eval.c).  Return 0, > 0 recoverable (no
 * convergence of the normal forces, a non-finite Jacobian entry), < 0 internal (tape
 * overflow). */
int veh_eval_raw(veh_model *m, const double *x, const double *g, double *f, double *y,
                 double *fx, double *fg, double *yx, double *yg);
int veh_hess_raw(veh_model *m, const double *x, const double *g, const double *wf,
                 const double *wy, double *H);
/* One tangent pass (veh_eval.c, docs/vehicle-model.md 9): f (time rates, as
 * veh_eval_raw), y and yd = (dy/dx) xd + (dy/dg) dg, each group's tangent on the tape
 * with its inputs' components of (xd, dg); f and y may be NULL.  Returns as
 * veh_eval_raw. */
int veh_dyds_raw(veh_model *m, const double *x, const double *g, const double *xd,
                 const double *dg, double *f, double *y, double *yd);

/* Return code of veh_tape_need() and of the rest-state evaluation of veh_statics.c when
 * their work space cannot be allocated (distinct from -1, a tape overflow). */
#define VEH_NOMEM (-2)

/* Largest number of tape nodes or aliases of any group at a generic probe point (-1:
 * overflow of the current tape, VEH_NOMEM: out of memory; veh_eval.c, probe point of
 * veh_groups.c). */
int veh_tape_need(veh_model *m);
/* A generic probe point: every state and sample nonzero (veh_groups.c). */
void veh_probe_point(const veh_model *m, unsigned seed, double *x, double *g);

/* Validation of a specification: every message names the file, line and key
 * (veh_check.c). */
ro_status veh_spec_check(const ro_vehicle_spec *s, ro_error *err);
/* Mirror twins: twin[e] = the element mirrored from e (adjacent in the list) or -1. */
void veh_find_twins(const ro_vehicle_spec *s, int *twin);

/* Size of a specification (for callers outside the vehicle files). */
size_t veh_spec_size(void);
/* wagon2's parameters as a specification in the given physics (VP_*; veh_wagon2.c). */
struct ro_wagon2_params;
void veh_spec_wagon2(const struct ro_wagon2_params *p, int physics, ro_vehicle_spec *s);

#endif
