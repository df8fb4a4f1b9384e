/* Constructors of the validation problems (benchmarks.h). */
#ifndef RAILOPT_BENCH_IMPL_H
#define RAILOPT_BENCH_IMPL_H

#include "railopt/benchmarks.h"

ro_status ro_bench_betts_huffman(ro_ocp **out, ro_benchmark *b, ro_error *err);
ro_status ro_bench_bryson_denham(ro_ocp **out, ro_benchmark *b, ro_error *err);
ro_status ro_bench_min_energy(ro_ocp **out, ro_benchmark *b, ro_error *err);
ro_status ro_bench_target_line(ro_ocp **out, ro_benchmark *b, ro_error *err);
ro_status ro_bench_hypersensitive(ro_ocp **out, ro_benchmark *b, ro_error *err);
ro_status ro_bench_abs_sine(ro_ocp **out, ro_benchmark *b, ro_error *err);
ro_status ro_bench_min_time(ro_ocp **out, ro_benchmark *b, ro_error *err);
ro_status ro_bench_terminal_cost(ro_ocp **out, ro_benchmark *b, ro_error *err);

/* A second-order callback for problems whose only second derivative is that of
 * y0 = u^2/2 with the control last in V: its one entry (u, u) = wy[0] (pattern.c). */
int ro_bench_hess_half_u2(void *d, double t, int side, const double *x, const double *u,
                          const double *p, const double *wf, const double *wy, int with_p,
                          double *H);

/* Give o the second-order callback hess with a diagonal lower-triangle pattern over V:
 * the n entries (d[k], d[k]), d ascending (pattern.c).  RO_ERR_NOMEM on failure. */
ro_status ro_bench_diag_hessian(ro_ocp *o, ro_ocp_hess_fn hess, const ro_int *d, ro_int n,
                                ro_error *err);

#endif
