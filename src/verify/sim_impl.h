/* Private parts of the simulation by CVODES (sim.h; docs/simulation.md). */
#ifndef RAILOPT_SIM_IMPL_H
#define RAILOPT_SIM_IMPL_H

#include "railopt/sim.h"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

/* Stand-in for an exact zero of a root function.  Not DBL_MIN: CVODES tests a sign
 * change by glo * ghi < 0, and DBL_MIN times a value below ~1e-16 underflows to -0.0,
 * so a root located exactly at a zero was returned again and again with no function
 * flagged (an endless loop; docs/shooting.md section 7).  1e-150 times any value above
 * 1e-170 stays a normal number. */
#define RO_SIM_ROOT_ZERO 1e-150

/* Quadratures: int a_b ds, int a_t ds, int a_b^2 ds. */
enum { SQ_AB = 0, SQ_AT, SQ_MS, SQ_N };

/* Root functions, in this order: a_b, a_t, the wheel loads (lift), then the
 * s-derivatives of a_b, of every u_j, of every N and every Y/Q (their extrema). */
typedef struct sim_roots {
  int n;          /* number of root functions */
  int lift0;      /* first wheel-load function */
  int dab;        /* d a_b/ds, or -1 when the model's a_b depends on k'' or phi_t'' */
  int dout0;      /* first extremum function of u, N, Y/Q (-1: none) */
  int ndout;      /* their number */
  ro_int outs[64];/* output index of each extremum function */
} sim_roots;

/* Everything the CVODES callbacks need; allocated once by ro_sim_run. */
typedef struct sim_ctx {
  const ro_model *m;
  const ro_route *r;
  double lo, hi;             /* current integration segment */
  double *g, *dg;            /* [ng] samples and their s-derivatives */
  double *f, *y, *fx, *yx, *yg;
  ro_geom geo[RO_MODEL_MAX_POS];
  sim_roots roots;
  ro_int *csc_p, *csc_i;     /* KLU: pattern of df/dx plus the diagonal */
  ro_int nnz;
  int bad_eval;              /* a model evaluation failed (non-finite) */
  int nbad;                  /* failed evaluations so far */
  double bad_s;              /* where */
  char cv_msg[256];          /* last CVODES error message */
} sim_ctx;

/* Geometry samples of every position at s, side chosen inside the current segment. */
void ro_sim_samples(sim_ctx *c, double s, int side);
/* Side that selects the current segment's piece at s. */
int ro_sim_side(const sim_ctx *c, double s);
/* Model outputs y, dy/dx, dy/dg and dy/ds at (s, x); returns the eval code. */
int ro_sim_outputs(sim_ctx *c, double s, const double *x, int side);
/* s-derivative of output r after ro_sim_outputs (needs f, yx, yg, dg). */
double ro_sim_dyds(const sim_ctx *c, ro_int r);

/* CVODES callbacks (sim_cb.c). */
int ro_sim_rhs(double s, N_Vector x, N_Vector xdot, void *data);
int ro_sim_jac_dense(double s, N_Vector x, N_Vector fx, SUNMatrix J, void *data,
                     N_Vector t1, N_Vector t2, N_Vector t3);
int ro_sim_jac_klu(double s, N_Vector x, N_Vector fx, SUNMatrix J, void *data,
                   N_Vector t1, N_Vector t2, N_Vector t3);
int ro_sim_quad(double s, N_Vector x, N_Vector q, void *data);
int ro_sim_root(double s, N_Vector x, double *gout, void *data);

#endif
