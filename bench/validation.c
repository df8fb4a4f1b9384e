/* Validation table: every problem with a known optimum (src/benchmarks/) solved by every
 * scheme at h, h/2, h/4; prints the error against the reference, the observed order
 * log2(e(h)/e(h/2)), Ipopt iterations and time, as a Markdown table for
 * docs/validation.md.  Usage: bench_validation */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "railopt/benchmarks.h"
#include "railopt/railopt.h"

typedef struct row {
  double err, t;
  int it, nvar;
  ro_solve_status st;
} row;

static int run(const char *name, ro_scheme sch, double h, row *r)
{
  ro_benchmark_run out;
  ro_error err;
  if (ro_benchmark_solve(name, sch, h, NULL, 0, &out, &err) != RO_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  r->err = out.error, r->t = out.wall_s, r->it = out.iterations, r->nvar = out.nvar;
  r->st = out.status;
  return 0;
}

int main(void)
{
  const char *const *names = ro_benchmark_names();
  printf("| problem | quantity | scheme | h | NLP vars | status | iters | error | observed order | time s |\n");
  printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (int k = 0; names[k]; k++) {
    ro_ocp *o;
    ro_benchmark b;
    ro_error err;
    if (ro_benchmark_create(names[k], &o, &b, &err) != RO_OK) return 1;
    double h0 = b.h_default;
    ro_ocp_free(o);
    for (int sc = 0; sc < RO_SCHEME_COUNT; sc++) {
      row r[3];
      for (int m = 0; m < 3; m++)
        if (run(names[k], sc, h0 / (1 << m), &r[m])) return 1;
      for (int m = 0; m < 3; m++) {
        char ord[32] = "";
        if (m > 0 && fabs(r[m].err) > 1e-13 && fabs(r[m - 1].err) > 1e-13)
          snprintf(ord, sizeof ord, "%.2f", log2(fabs(r[m - 1].err / r[m].err)));
        printf("| %s | %s | %s | %.5g | %d | %s | %d | %.3e | %s | %.3f |\n", names[k],
               b.has_p_ref ? "p - pi" : "J - J*", ro_scheme_name(sc), h0 / (1 << m), r[m].nvar,
               ro_solve_status_name(r[m].st), r[m].it, r[m].err, ord, r[m].t);
      }
    }
  }
  return 0;
}
