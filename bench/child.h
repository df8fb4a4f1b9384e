/* Solving in a child process for the benchmarks (bench/child.c). */
#ifndef RAILOPT_BENCH_CHILD_H
#define RAILOPT_BENCH_CHILD_H

#include "railopt/railopt.h"

#include <stddef.h>

/* Solve p in a child process, so that its figures (peak memory included) are the solve's
 * own: on success fill(r, out) runs in the child and out[size] comes back through a
 * pipe.  Returns 1 when the figures came back, 0 when the solve or the pipe failed (out
 * then zero; the solve's error is printed on stderr). */
int bk_child_solve(const ro_problem *p, void (*fill)(const ro_design_result *r, void *out),
                   void *out, size_t size);

#endif
