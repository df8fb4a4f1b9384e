/* Cost of the contact tables (docs/contact.md section 2.1): the table build of S1002 on
 * UIC60 1:40 (401 rows, step 0.05 mm, what a profile vehicle file's read builds), the
 * same rows each searched on its own (ro_contact_at: the global search, the peer in the
 * same run), and the smooth functions of the vehicle models.  CPU seconds, best of 3.
 * Prints figures; not a test. */
#include <stdio.h>
#include <time.h>

#include "railopt/contact.h"

static double cpu(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* 0 table build, 1 row by row, 2 smooth build: CPU seconds of one run. */
static double run(const ro_contact_setup *s, int what, double *sink)
{
  ro_contact_table t;
  ro_contact_row row;
  static ro_contact_smooth sm;
  ro_error err;
  double t0 = cpu();
  if (what == 0 && ro_contact_table_build(s, 0.05, &t, &err) == RO_OK)
    *sink += t.row[t.n - 1].dr, ro_contact_table_clear(&t);
  for (int i = -200; what == 1 && i <= 200; i++)
    if (ro_contact_at(s, 0.05 * i, &row, &err) == RO_OK) *sink += row.dr;
  if (what == 2 && ro_contact_smooth_build(s, 0.05, 0.5, &sm, &err) == RO_OK)
    *sink += sm.rho[0].c[10];
  return cpu() - t0;
}

int main(void)
{
  static const char *const name[] = {"table build (ro_contact_table_build)",
                                     "row by row (ro_contact_at, global search)",
                                     "smooth functions (ro_contact_smooth_build)"};
  ro_contact_setup s;
  ro_contact_setup_default(&s);
  double sink = 0, best[3];
  for (int w = 0; w < 3; w++) {
    best[w] = 1e30;
    for (int k = 0; k < 3; k++) {
      double c = run(&s, w, &sink);
      if (c < best[w]) best[w] = c;
    }
    printf("%-44s %8.3f s CPU\n", name[w], best[w]);
  }
  printf("ratio row by row / table build: %.1f   (checksum %.6f)\n", best[1] / best[0], sink);
  return 0;
}
