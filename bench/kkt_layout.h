/* The KKT matrix of a collocation NLP under MUMPS, in railopt's layout and with
 * per-interval copies of the parameters (bench/kkt_layout.c; docs/collocation.md
 * section 9.3). */
#ifndef RAILOPT_BENCH_KKT_LAYOUT_H
#define RAILOPT_BENCH_KKT_LAYOUT_H

#include "railopt/railopt.h"

/* A point of the NLP with Ipopt's multipliers and objective scaling. */
typedef struct bench_kkt_point {
  const double *v, *mg, *ml, *mu; /* [n], [m], [n], [n] */
  double obj_scaling;             /* ro_solve_info obj_scaling */
} bench_kkt_point;

/* Assemble the KKT matrix of c's NLP at P and print MUMPS's analysis
 * and factorisation figures, with Ipopt 3.11.9's MUMPS settings as railopt sets them, for
 * railopt's layout (AMD and QAMD orderings) and for the layout with one copy of the np
 * parameters per mesh interval chained by linear rows.  reps factorisations each (median
 * printed).  With the environment variable RO_KKT_MUMPS = "icntl12=2,cntl1=1e-8;icntl7=6"
 * (MUMPS's 1-based control numbers; ';' between sets), railopt's layout only, once per
 * set of controls on top of railopt's.  Returns 0, or 1 when MUMPS, an allocation or a
 * control set failed. */
int bench_kkt_layouts(const ro_colloc *c, ro_int np, const bench_kkt_point *P, int reps);

#endif
