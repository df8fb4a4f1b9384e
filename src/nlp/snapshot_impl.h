/* The latest iterate of the running solve, kept for other threads (snapshot.c, used by
 * ipopt_solve.c; solver.h ro_solver_snapshot_get, docs/collocation.md section 9.2). */
#ifndef RAILOPT_SNAPSHOT_IMPL_H
#define RAILOPT_SNAPSHOT_IMPL_H

#include "railopt/solver.h"

/* A solve starts at x0[n] (its first iterate), clock time t0 (CLOCK_MONOTONIC, s), with
 * the time limit tl; allocates the copy when it has to grow (never in a callback). */
ro_status ro_snapshot_begin_(const double *x0, ro_int n, double t0, double tl, ro_error *err);

/* An accepted point x[n] (the gradient callback's), the iterate after iteration `iter`
 * of the running solve (0: its starting point). */
void ro_snapshot_point_(const double *x, ro_int n, int iter);

/* Iteration iter of the running solve is done (the intermediate callback). */
void ro_snapshot_iter_(int iter);

/* The running solve returned after `iterations` iterations. */
void ro_snapshot_end_(int iterations);

#endif
