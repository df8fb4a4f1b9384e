/* The table of validation problems (benchmarks.h). */
#include "bench_impl.h"

#include <string.h>

typedef ro_status (*ctor)(ro_ocp **, ro_benchmark *, ro_error *);

static const char *const names[] = {"betts-huffman", "bryson-denham", "min-energy",
                                    "target-line", "hypersensitive", "abs-sine", "min-time",
                                    "terminal-cost", NULL};
static const ctor ctors[] = {ro_bench_betts_huffman, ro_bench_bryson_denham,
                             ro_bench_min_energy, ro_bench_target_line,
                             ro_bench_hypersensitive, ro_bench_abs_sine,
                             ro_bench_min_time, ro_bench_terminal_cost};

const char *const *ro_benchmark_names(void) { return names; }

ro_status ro_benchmark_create(const char *name, ro_ocp **ocp, ro_benchmark *info,
                              ro_error *err)
{
  *ocp = NULL;
  for (int k = 0; names[k]; k++)
    if (strcmp(names[k], name) == 0) return ctors[k](ocp, info, err);
  return ro_error_set(err, RO_ERR_INPUT,
                      "unknown benchmark '%s' (allowed: betts-huffman, bryson-denham, "
                      "min-energy, target-line, hypersensitive, abs-sine, min-time, "
                      "terminal-cost)", name);
}
