/* Private: the local two-half-step solution of an interval (local_solve.c) used by the
 * error estimates (estimate.c; docs/collocation.md section 13). */
#ifndef RAILOPT_ESTIMATE_IMPL_H
#define RAILOPT_ESTIMATE_IMPL_H

#include "colloc_impl.h"

/* Newton iterations of a local solve, and its step tolerance (units of x_scale). */
#define RO_LOCAL_NEWTON_MAX 12
#define RO_LOCAL_NEWTON_TOL 1e-12

/* Working space: the local scheme t (3-stage Radau IIA, L-stable, whatever the
 * transcription's scheme) with nb = 2 (npts - 1) unknown state blocks. */
typedef struct loc_work {
  const scheme_table *t;
  int nf, fj[RO_SCHEME_MAXPTS];                  /* t's points where f is evaluated */
  double fM[RO_SCHEME_MAXPTS * RO_SCHEME_MAXPTS]; /* their Lagrange basis */
  int nb;
  double *X, *F, *Y, *FX;  /* [nb nx], [nb nx], [nb ny], [nb nx nx] at the unknown blocks */
  double *R, *J;           /* [nb nx], [(nb nx)^2] Newton's residual and matrix */
  double *u;               /* [nu] */
} loc_work;

/* The local scheme and its sizes into w (before allocating). */
void ro_local_setup(loc_work *w);

/* Solve interval k of c at the solution v (point buffers evaluated) on two half-steps
 * from its start state: w->X, F, Y at the unknown blocks.  Returns the Newton
 * iterations, or -1 if it did not converge or could not be evaluated. */
int ro_local_solve(ro_colloc *c, const double *v, ro_int k, loc_work *w);

/* The half-steps' collocation polynomial at t in [0, 1] of the interval: states into x. */
void ro_local_interp(const ro_colloc *c, const double *v, const cinterval *I, const loc_work *w,
                     double t, double *x);

#endif
