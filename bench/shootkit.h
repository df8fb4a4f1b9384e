/* Pieces shared by the shooting and refinement benchmarks (bench_shoot.c,
 * bench_refine.c): one run of a solver with the objective of its accepted iterates
 * against wall time. */
#ifndef RAILOPT_BENCH_SHOOTKIT_H
#define RAILOPT_BENCH_SHOOTKIT_H

#include "railopt/pipeline.h"
#include "railopt/problem.h"
#include "railopt/shoot.h"

typedef struct run {
  const char *label;
  int ok, converged, iters;
  long sims, sens;
  double wall, cpu, J, t_reach;
  char status[64];
  double t_hist[RO_SOLVER_HISTORY], J_hist[RO_SOLVER_HISTORY]; /* accepted iterates */
  int nhist;
} run;

/* Process CPU time, s. */
double bk_cpu_now(void);

/* ro_design_solve of p, labelled; a static run (copy it to keep it). */
const run *bk_solve(const ro_problem *p, const char *label);

/* ro_shoot_solve of p with options o; its history to DIR/history_<problem>_<label>.csv;
 * t_reach the first time its objective came within reach (relative) of Jc.  A static
 * run. */
const run *bk_shoot(const ro_problem *p, ro_shoot_options o, const char *label,
                    const char *dir, double Jc, double reach);

/* A heap copy of r (free). */
run *bk_copy(const run *r);

/* The first time in r's history at which the objective is within rel of J (NaN: never). */
double bk_reach(const run *r, double J, double rel);

#endif
