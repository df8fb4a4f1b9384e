/* Private layout of a collocation transcription (docs/collocation.md).
 *
 * NLP variables, in this order:
 *   p[np] | state slots (one per mesh node and interior stage point) [nx each] |
 *   controls (one set per evaluation point) [nu each] | slacks.
 * An evaluation point ("point") is where f and y are evaluated: a collocation point of
 * one interval, or a mesh node shared by two intervals when it is not a breakpoint.
 * Constraint rows, in this order:
 *   defects (interval by interval, ndef blocks of nx) | path bounds (point by point,
 *   bounded outputs in order) | objective rows (per objective point: 2 slack rows
 *   sigma -+ y >= 0, or 1 row eta - y = 0 for the interpolant of |y|) |
 *   linear endpoint rows.
 */
#ifndef RAILOPT_COLLOC_IMPL_H
#define RAILOPT_COLLOC_IMPL_H

#include "railopt/nlp.h"
#include "railopt/ocp.h"
#include "railopt/transcription.h"

/* Largest number of points of a scheme (both ends included). */
#define RO_SCHEME_MAXPTS 4
/* Largest number of defect blocks of a scheme. */
#define RO_SCHEME_MAXDEF 3

/* A collocation scheme in "defect table" form: defect r of an interval of width h is
 *   sum_j alpha[r][j] X_j + h sum_j beta[r][j] f(X_j) = 0,
 * and the objective quadrature is h sum_j w[j] y(X_j). */
typedef struct scheme_table {
  int npts;                                   /* points incl. both ends */
  double c[RO_SCHEME_MAXPTS];                 /* positions in [0, 1]; c[0]=0, c[npts-1]=1 */
  int ndef;                                   /* defect blocks */
  double alpha[RO_SCHEME_MAXDEF][RO_SCHEME_MAXPTS];
  double beta[RO_SCHEME_MAXDEF][RO_SCHEME_MAXPTS];
  double w[RO_SCHEME_MAXPTS];                 /* quadrature weights, sum 1 */
  int order;                                  /* classical order at the nodes */
} scheme_table;

/* The table of a scheme (scheme.c). */
const scheme_table *ro_scheme_table(ro_scheme s);

/* Mesh nodes from the breakpoints and the settings (mesh.c).  *nodes allocated. */
ro_status ro_mesh_build(double s0, double s1, const double *breaks, ro_int nbreak,
                        const ro_mesh_settings *ms, double **nodes, ro_int *nnodes,
                        ro_error *err);
/* The same with a rest piece [s0, s_rest] (s_rest one of the breakpoints) meshed by a
 * single interval. */
ro_status ro_mesh_build_rest(double s0, double s1, double s_rest, const double *breaks,
                             ro_int nbreak, const ro_mesh_settings *ms, double **nodes,
                             ro_int *nnodes, ro_error *err);

/* Pattern of the sum alpha*I + h*beta*fx of one (defect, point) pair. */
enum { PAT_NONE = 0, PAT_DIAG = 1, PAT_FX = 2, PAT_BOTH = 3 };

/* A merged pattern of an nx x nx block: entries (row, col). */
typedef struct mpat {
  ro_int n;
  ro_int *row, *col;
} mpat;

/* Row-wise view of a CSC pattern: columns of row r are col[ptr[r] .. ptr[r+1]). */
typedef struct csr {
  ro_int *ptr, *col;
} csr;

typedef struct cpoint {
  double s;        /* position */
  int side;        /* +1 / -1 */
  ro_int xv;       /* first variable of its states */
  ro_int uv;       /* first variable of its controls (-1 if nu = 0) */
  ro_int sv;       /* its first objective slack variable, one per term (-1 if none) */
  double w;        /* objective quadrature weight h w_j (times tl[t] for term t) */
  int pact;        /* f, y depend on p here */
  int need_f;      /* f appears in some defect */
} cpoint;

typedef struct cinterval {
  double s, h;                    /* start and width */
  ro_int xv[RO_SCHEME_MAXPTS];    /* state variables of each scheme point */
  ro_int pt[RO_SCHEME_MAXPTS];    /* evaluation point of each scheme point (-1: none) */
  ro_int row;                     /* first defect row */
  int pact;                       /* some point with beta != 0 has p active */
} cinterval;

/* Per-point evaluation buffers (values and dense Jacobians). */
typedef struct cbuf {
  double *f, *y;                  /* [nx], [ny] */
  double *fx, *fu, *fp;           /* dense column-major */
  double *yx, *yu, *yp;
} cbuf;

/* The Hessian entries of one evaluation point (pattern.c, docs/collocation.md 7.2): a
 * lower triangle over its V = (x, u, p), grouped by block: (x, u) x (x, u) first
 * (entries [0, n_xu)), then p x (x, u) ([n_xu, n_xu + n_xp)), then p x p (the rest,
 * summed over the points into one shared block).  Differences: every entry; exact: the
 * OCP's pat_hess and the Gauss-Newton pairs of the mean-square terms. */
typedef struct hpat {
  ro_int nv;                   /* nx + nu + np */
  ro_int n, n_xu, n_xp;        /* entries, of which (x,u) x (x,u), p x (x,u) */
  ro_int *row, *col;           /* [n] row >= col in V */
  ro_int *ocp_pos;             /* [nnz pat_hess] local position of each OCP entry */
  ro_int ngn;                  /* Gauss-Newton pairs (i >= j) of the mean-square terms */
  ro_int *gn_row, *gn_col, *gn_pos;
  ro_int gn_start[RO_OCP_MAX_OBJ_TERMS + 1]; /* term t's pairs: [gn_start[t], gn_start[t+1]) */
} hpat;

struct ro_colloc {
  const ro_ocp *ocp;
  const scheme_table *sch;
  ro_scheme scheme;
  ro_mesh_settings ms;            /* mesh settings (copy) */
  ro_int obj;                     /* objective output (the first term's) or -1 */
  int nterm;                      /* weighted terms (1 with an objective; 0 without) */
  ro_int tout[RO_OCP_MAX_OBJ_TERMS]; /* their outputs */
  ro_objective_kind tkind[RO_OCP_MAX_OBJ_TERMS]; /* their kinds (section 5.6) */
  double tw[RO_OCP_MAX_OBJ_TERMS];   /* their weights */
  double tl[RO_OCP_MAX_OBJ_TERMS];   /* weight / L for the mean kinds, weight otherwise: the
                                        factor of the points' quadrature weights W_q */
  int tsv[RO_OCP_MAX_OBJ_TERMS];     /* slack (or eta) of a mean_abs term in a point's block
                                        of nsv, -1 for the other kinds */
  ro_int ttau[RO_OCP_MAX_OBJ_TERMS]; /* bound variable tau of a max_abs term, -1 otherwise */
  int trow[RO_OCP_MAX_OBJ_TERMS];    /* first of its rows among a point's prow objective rows */
  int trows[RO_OCP_MAX_OBJ_TERMS];   /* its rows per point: 2 (sigma or tau -+ y >= 0), 1
                                        (eta - y = 0), 0 (mean_square, integral) */
  int nsv;                        /* slack (eta) variables per objective point */
  int prow;                       /* objective rows per objective point */
  double tband[RO_OCP_MAX_OBJ_TERMS]; /* Huber band of each term (units of its output) */
  double L;                       /* horizon length */

  ro_int nnode, nint, npt;
  double *nodes;                  /* [nnode] */
  const double *given;            /* nodes given by the caller (NULL: from ms), during setup */
  ro_int ngiven;
  cinterval *iv;                  /* [nint] */
  cpoint *pt;                     /* [npt] */
  ro_int nslot;                   /* state slots */
  ro_int *node_slot;              /* [nnode] state variable of each node */

  ro_int nvar, ncon;
  ro_int n_def_rows, n_path_rows, n_slack_rows, n_end_rows;
  ro_int row_path, row_slack, row_end;
  ro_int nbnd;                    /* bounded outputs */
  ro_int *bnd;                    /* [nbnd] their indices */
  ro_int *path_pt, *path_out;     /* [n_path_rows] point and output of each path row */
  ro_int nq;                      /* objective points (w > 0, or every point for the
                                     interpolant of |y|) */
  ro_int *qpt;                    /* [nq] their point indices */
  int interp;                     /* mean_abs terms by the exact int |p| (objective.c): one
                                     variable eta = y per objective point and term (in sv) */
  double lagM[RO_SCHEME_MAXPTS * RO_SCHEME_MAXPTS]; /* Lagrange basis on the scheme's c */
  int nf;                         /* scheme points where f is evaluated (interp.c) */
  int fj[RO_SCHEME_MAXPTS];       /* their indices */
  double fM[RO_SCHEME_MAXPTS * RO_SCHEME_MAXPTS]; /* Lagrange basis on their c (nf x nf) */
  ro_int rest_iv;                 /* interval of a rest piece whose objective is a known
                                     constant (fixed x(s0), no controls, no p): left out of
                                     the interpolant objective, -1 if none */
  double tconst[RO_OCP_MAX_OBJ_TERMS]; /* that constant part of each term */
  int worst;                      /* the objective is max_t w_t J_t (worst.c, section 5.7) */
  ro_int zeta;                    /* its bound variable, -1 without */
  ro_int row_wc, n_wc_rows;       /* its rows w_t J_t - zeta <= 0, one per term */
  ro_int *wc_ptr, *wc_col;        /* their columns: row t's in [wc_ptr[t], wc_ptr[t+1]) */
  double *wc_g;                   /* [nvar] scratch of their gradients */
  int ncomp;                      /* composite rows (composite.c, section 5.8): the rows
                                     row_wc.. are theirs when > 0 */
  ro_int hess_comp;               /* first triplet of their Hessian (diagonal in tau) */
  double tfac[RO_OCP_MAX_OBJ_TERMS]; /* Hessian factor of each term: obj_factor, or the
                                        multiplier of its worst-case row */

  /* sparsity helpers */
  mpat dpat[4];                   /* merged alpha*I + beta*fx patterns, by PAT_* type */
  csr yx_rows, yu_rows, yp_rows;  /* row-wise patterns of yx, yu, yp */

  /* Jacobian triplets */
  ro_int nnz_jac;
  ro_int *jrow, *jcol;
  /* Hessian triplets: per point its (x,u) x (x,u) and p x (x,u) entries of hp, plus one
   * shared p x p lower triangle */
  ro_int nnz_hess;
  ro_int *hrow, *hcol;
  ro_int hess_pp;                 /* first triplet of the shared p block */
  hpat hp;                        /* entries of one point */
  ro_colloc_hessian hess_how;     /* requested method */
  int hess_ocp;                   /* 1: values from the OCP's hess, 0: differences */
  ro_int hess_obj;                /* first triplet of the objective's own block (obj_hess.c) */
  ro_int hess_term;               /* first triplet of the terminal cost's (terminal.c) */
  double *twork;                  /* terminal cost's scratch: gradient, Hessian values */

  /* evaluation state */
  cbuf *buf;                      /* [npt] */
  double *vcache;                 /* [nvar] point of the cached evaluations */
  int have_vals, have_jac;
  double *wf, *wy;                /* [npt*nx], [npt*ny] Lagrangian weights (Hessian) */
  double *hwork;                  /* scratch of the Hessian (differences, point values) */
  ro_nlp nlp;
  int eval_error;                 /* last OCP error code */
  int hess_central;               /* 1: central differences, 0: forward */
};

/* Pattern type of defect r, scheme point j (pattern.c). */
int ro_colloc_pat_type(const ro_colloc *c, const cinterval *I, int r, int j);
/* Layout: points, intervals, variables and rows (layout.c). */
ro_status ro_colloc_layout(ro_colloc *c, ro_error *err);
/* Jacobian and Hessian structures (pattern.c). */
ro_status ro_colloc_patterns(ro_colloc *c, ro_error *err);
/* The Hessian structure alone, for c->hess_ocp (pattern.c); frees a previous one. */
ro_status ro_colloc_hess_pattern(ro_colloc *c, ro_error *err);
/* Free the Hessian structure (pattern.c). */
void ro_colloc_hess_pattern_free(ro_colloc *c);
/* Doubles of Hessian scratch c->hwork needs besides the point buffers (hess.c). */
size_t ro_colloc_hess_scratch(const ro_ocp *o);
/* Evaluate every point at v: values (jac = 0) or values and Jacobians (jac = 1). */
int ro_colloc_eval_points(ro_colloc *c, const double *v, int jac);
/* Variable and constraint bounds, scaling (bounds.c). */
int ro_colloc_bounds_cb(void *d, double *xl, double *xu, double *gl, double *gu);
int ro_colloc_scaling_cb(void *d, double *obj, double *xs, double *gs);
/* NLP callbacks (eval.c, hess.c). */
int ro_colloc_f_cb(void *d, const double *v, int new_x, double *f);
int ro_colloc_grad_cb(void *d, const double *v, int new_x, double *g);
int ro_colloc_g_cb(void *d, const double *v, int new_x, double *g);
int ro_colloc_jacs_cb(void *d, ro_int *irow, ro_int *jcol);
int ro_colloc_jac_cb(void *d, const double *v, int new_x, double *vals);
int ro_colloc_hesss_cb(void *d, ro_int *irow, ro_int *jcol);
int ro_colloc_hess_cb(void *d, const double *v, int new_x, double obj_factor,
                      const double *lambda, int new_lambda, double *vals);

/* The collocation polynomial of a solution (interp.c; docs/collocation.md section 13):
 * x(t) = X_0 + h sum_{j in F} f_j int_0^t l^F_j, F the points where f is evaluated; it
 * takes the values X_j at every scheme point of the three schemes.  Needs the point
 * buffers evaluated at v. */
void ro_colloc_interp_setup(ro_colloc *c);
/* Interval containing s, seen from side (+1: the one starting at a node s). */
ro_int ro_colloc_find_interval(const ro_colloc *c, double s, int side);
/* States x[nx] at t in [0, 1] of interval k. */
void ro_colloc_interp_x(const ro_colloc *c, const double *v, ro_int k, double t, double *x);
/* Its derivative dx/ds at t (the interpolant of f). */
void ro_colloc_interp_dx(const ro_colloc *c, ro_int k, double t, double *dx);
/* Controls u[nu] at t: the Lagrange polynomial through the interval's points. */
void ro_colloc_interp_u(const ro_colloc *c, const double *v, ro_int k, double t, double *u);

/* Slacks of v set consistently with the outputs in the point buffers: sigma = |y| +
 * rel_margin y_scale, tau likewise, eta = y (guess.c). */
void ro_colloc_set_slacks(ro_colloc *c, double *v, double rel_margin);

/* The objective (objective.c, obj_hess.c; docs/collocation.md section 5). */
/* Objective row r of term t at objective point m (rows grouped by point, then term). */
static inline ro_int ro_colloc_obj_row(const ro_colloc *c, ro_int m, int t, int r)
{
  return c->row_slack + c->prow * m + c->trow[t] + r;
}
/* The variable of term t's rows at point q: its slack or eta, or its tau. */
static inline ro_int ro_colloc_obj_var(const ro_colloc *c, ro_int q, int t)
{
  return c->ttau[t] >= 0 ? c->ttau[t] : c->pt[q].sv + c->tsv[t];
}
/* 1 if term t is a mean_abs term transcribed by the interpolant. */
static inline int ro_colloc_term_interp(const ro_colloc *c, int t)
{
  return c->interp && c->tkind[t] == RO_OBJ_MEAN_ABS;
}
/* Objective rows' sign of y in row r of term t: sigma - y, sigma + y, eta - y. */
double ro_colloc_obj_row_sign(const ro_colloc *c, int t, int r);
/* The term and row (in *r) of objective row i - row_slack among a point's rows. */
int ro_colloc_obj_row_term(const ro_colloc *c, ro_int i, int *r);
/* The interval's values of term t at its scheme points (interpolant of |y|): eta from
 * v, or the outputs in the point buffers when v is NULL. */
void ro_colloc_interval_y(const ro_colloc *c, const cinterval *I, int t, const double *v,
                          double *y);
/* Objective recomputed from the outputs in the point buffers (no slacks). */
double ro_colloc_obj_from_outputs(const ro_colloc *c);
/* The term of largest w_t J_t from the outputs in the point buffers (the worst case's
 * active one). */
int ro_colloc_obj_active(const ro_colloc *c);
/* w_t J_t of term t at v as the NLP has it (slacks, tau, eta from v; mean_square and
 * integral from the point buffers, evaluated at v). */
double ro_colloc_oterm_at(const ro_colloc *c, const double *v, int t);
/* Add its gradient to g[nvar] (point buffers with Jacobians at v). */
void ro_colloc_oterm_grad(const ro_colloc *c, const double *v, int t, double *g);
/* The worst case (worst.c, section 5.7): its rows' columns (setup), their values into
 * g[ncon] and their Jacobian values from val[*n] on. */
ro_status ro_colloc_wc_pattern(ro_colloc *c, ro_error *err);
void ro_colloc_wc_values(ro_colloc *c, const double *v, double *g);
void ro_colloc_wc_jac(ro_colloc *c, const double *v, double *val, ro_int *n);
/* Composite rows (composite.c, section 5.8): the OCP's rows checked; g_r at the terms'
 * tau[nterm] or at v; its gradient added to gr[nvar]; the Hessian's triplets from n on
 * (count only when c->hrow is NULL) and their values with the rows' multipliers lam. */
ro_status ro_colloc_comp_check(const ro_ocp *o, ro_error *err);
double ro_colloc_comp_value(const ro_colloc *c, const double *tau, int r);
double ro_colloc_comp_at(const ro_colloc *c, const double *v, int r);
void ro_colloc_comp_grad(const ro_colloc *c, const double *v, int r, double *gr);
ro_int ro_colloc_comp_hess_walk(ro_colloc *c, ro_int n);
void ro_colloc_comp_hess(ro_colloc *c, const double *v, const double *lam, double *val);
/* 1 if max_abs term t's rows at point q are outside its window (relaxed, section 5.8). */
static inline int ro_colloc_off_window(const ro_colloc *c, int t, ro_int q)
{
  const ro_ocp *o = c->ocp;
  return c->tkind[t] == RO_OBJ_MAX_ABS && t < o->obj_nterm && o->obj_window[t] &&
         (c->pt[q].s < o->obj_win_lo[t] || c->pt[q].s > o->obj_win_hi[t]);
}
/* Constant part of the interpolant objective: a rest piece with a known state. */
ro_status ro_colloc_obj_setup(ro_colloc *c, ro_error *err);
/* Objective and its gradient at v (the points evaluated as needed). */
int ro_colloc_obj_value(ro_colloc *c, const double *v, double *f);
int ro_colloc_obj_grad(ro_colloc *c, const double *v, double *g);
/* Hessian hook: the objective's and the objective rows' weights on y into c->wy. */
void ro_colloc_obj_weights(ro_colloc *c, double obj_factor, const double *lam);
/* Hessian hook: append the objective's own triplets from n on (count only when
 * c->hrow is NULL); returns the new count. */
ro_int ro_colloc_obj_hess_walk(ro_colloc *c, ro_int n);
/* Hessian hook: the values of the objective's own triplets at v. */
void ro_colloc_obj_hess(ro_colloc *c, const double *v, double obj_factor, double *vals);

/* The terminal cost phi(x(s1), p) (terminal.c; docs/collocation.md section 5.5). */
/* Its pattern against the OCP's sizes (RO_ERR_INPUT naming what is wrong). */
ro_status ro_colloc_term_check(const ro_ocp *o, ro_error *err);
/* Doubles of c->twork it needs. */
size_t ro_colloc_term_scratch(const ro_ocp *o);
/* phi at v (0 without a terminal cost); returns 0 or the OCP's error. */
int ro_colloc_term_value(ro_colloc *c, const double *v, double *phi);
/* Add its gradient to g[nvar]. */
int ro_colloc_term_grad(ro_colloc *c, const double *v, double *g);
/* Append its Hessian triplets from n on (count only when c->hrow is NULL). */
ro_int ro_colloc_term_hess_walk(ro_colloc *c, ro_int n);
/* The values of its triplets: obj_factor times the OCP's terminal Hessian. */
int ro_colloc_term_hess(ro_colloc *c, const double *v, double obj_factor, double *vals);
/* Objective recomputed from the outputs in the point buffers plus phi at v (verify.c,
 * estimate.c). */
double ro_colloc_obj_total(ro_colloc *c, const double *v);

#endif
