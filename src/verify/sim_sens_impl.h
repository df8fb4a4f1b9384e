/* Private parts of the simulation with forward sensitivities (sim_sens.h;
 * docs/shooting.md sections 2-3). */
#ifndef RAILOPT_SIM_SENS_IMPL_H
#define RAILOPT_SIM_SENS_IMPL_H

#include "railopt/sim_sens.h"
#include "sim_impl.h"

/* The model and its Jacobians at one (s, side, x), kept while CVODES calls the
 * sensitivity right-hand side for every parameter at the same point. */
typedef struct sens_cache {
  int valid;
  double s;
  int side;
  double *x;     /* [nx] */
} sens_cache;

/* Everything the callbacks need.  The simulation context comes first, so that the
 * plain simulation's callbacks (ro_sim_rhs, ro_sim_jac_dense) accept the same pointer. */
struct ro_sim_sens {
  sim_ctx c;                 /* must stay the first member */
  ro_route route;            /* working copy; curve.A set by every run */
  ro_sim_settings set;
  ro_sim_sens_spec spec;
  ro_int nA, np, nx, ng;
  double T[RO_MAX_COEF * RO_MAX_COEF]; /* [nA * np] column-major dA/dp */
  double *fg;                /* [nx * ng] df/dg */
  double *dgA;               /* [ng * nA] column-major d samples / dA (relative samples) */
  double *G;                 /* [ng * np] column-major d samples / dp */
  double *fp;                /* [nx * np] column-major df/dp = fg G */
  double *yp;                /* [np] dy/dp of the objective's output = yg(out, :) G */
  double *fxs;               /* [nx * nx] df/dx at the cached point (the plain callbacks
                                overwrite c.fx) */
  double *yxo;               /* [nx] dy/dx of the objective's output at the cached point */
  double yo;                 /* the objective's output at the cached point */
  ro_geom dgeom[RO_MAX_COEF];
  sens_cache cache;
  int nroots;                /* y (|y| only), then the wheel loads (c.kinds) */
  int root_lift0;            /* first wheel-load root */
  int *rfound;               /* [nroots] */
  double bp[RO_SIM_MAX_BP];  /* breakpoints */
  ro_int nbp;
  double s_end;
  /* CVODES */
  SUNContext sun;
  void *cv;
  N_Vector x, q, atol, qatol;
  N_Vector *yS, *qS, *satol; /* [np] state and quadrature sensitivities, tolerances */
  SUNMatrix A;
  SUNLinearSolver LS;
  double qatolS[RO_MAX_COEF];
  /* run state */
  sim_outcome out;           /* res's ok, s_fail, message */
  int want_grad;
  double qstart, gstart[RO_MAX_COEF], acc, gacc[RO_MAX_COEF];
  ro_sim_sens_result *res;
};

/* Callbacks (sim_sens_cb.c). */
int ro_sens_rhs1(int Ns, double s, N_Vector x, N_Vector xdot, int iS, N_Vector yS,
                 N_Vector ySdot, void *data, N_Vector t1, N_Vector t2);
int ro_sens_quad(double s, N_Vector x, N_Vector q, void *data);
int ro_sens_quad_sens(int Ns, double s, N_Vector x, N_Vector *yS, N_Vector q,
                      N_Vector *qS, void *data, N_Vector t1, N_Vector tq);
int ro_sens_root(double s, N_Vector x, double *gout, void *data);

#endif
