/* The divergence guard of a solve (solver.h, ro_solver_diverging; docs/collocation.md
 * section 9.1): rules on the iteration history that stop a run-away Ipopt solve. */
#include "railopt/solver.h"

#include <math.h>
#include <stdio.h>

/* Median of the durations of the (at most RO_GUARD_WINDOW) iterations before the last,
 * by selection on a copy on the stack; NAN when fewer than RO_GUARD_MIN_ITER. */
static double median_step(const ro_iter *h, int n)
{
  double d[RO_GUARD_WINDOW];
  int k = 0;
  for (int i = n - 2; i >= 1 && k < RO_GUARD_WINDOW; i--) d[k++] = h[i].wall_s - h[i - 1].wall_s;
  if (k < RO_GUARD_MIN_ITER) return NAN;
  for (int i = 0; i <= k / 2; i++) /* partial selection sort up to the middle */
    for (int j = i + 1; j < k; j++)
      if (d[j] < d[i]) {
        double t = d[i];
        d[i] = d[j], d[j] = t;
      }
  return d[k / 2];
}

/* 1 if inf_du is above RO_GUARD_DU and grew in each of the last RO_GUARD_GROWTH iterations. */
static int du_growing(const ro_iter *h, int n)
{
  if (n <= RO_GUARD_GROWTH || !(h[n - 1].inf_du > RO_GUARD_DU)) return 0;
  for (int i = n - RO_GUARD_GROWTH; i < n; i++)
    if (!(h[i].inf_du > h[i - 1].inf_du)) return 0;
  return 1;
}

int ro_solver_diverging(const ro_iter *h, int n, char *why, size_t len)
{
  if (n < 2) return 0;
  if (du_growing(h, n)) {
    snprintf(why, len, "divergence guard: inf_du %.2e grew %d iterations in a row",
             h[n - 1].inf_du, RO_GUARD_GROWTH);
    return 1;
  }
  double med = median_step(h, n), dt = h[n - 1].wall_s - h[n - 2].wall_s;
  if (dt > RO_GUARD_SLOW_S && dt > RO_GUARD_SLOW * med) {
    snprintf(why, len, "divergence guard: iteration %d took %.1f s, %.0f x the median %.3f s",
             h[n - 1].iter, dt, dt / med, med);
    return 1;
  }
  return 0;
}
