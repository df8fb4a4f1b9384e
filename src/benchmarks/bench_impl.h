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

/* Give o the second-order callback hess with a diagonal lower-triangle pattern over V:
 * the n entries (d[k], d[k]), d ascending (pattern.c).  RO_ERR_NOMEM on failure. */
ro_status ro_bench_diag_hessian(ro_ocp *o, ro_ocp_hess_fn hess, const ro_int *d, ro_int n,
                                ro_error *err);

#endif
