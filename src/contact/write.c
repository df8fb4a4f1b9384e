/* The contact table as CSV and as a readable summary with the equivalent conicity
 * (docs/contact.md section 6). */
#include "contact/contact_impl.h"

#include <math.h>

#define DEG (180.0 / RO_PI)

void ro_contact_write_csv(FILE *fp, const ro_contact_table *t)
{
  fprintf(fp, "u,dr,phi,z");
  for (int k = 0; k < 2; k++) {
    const char *sd = k ? "R" : "L";
    fprintf(fp, ",s_%s,y_%s,Y_%s,gamma_%s,r_%s,kw_%s,kr_%s,a_%s,b_%s,C11_%s,C22_%s,C23_%s",
            sd, sd, sd, sd, sd, sd, sd, sd, sd, sd, sd, sd);
  }
  fprintf(fp, "\n");
  for (ro_int i = 0; i < t->n; i++) {
    const ro_contact_row *r = &t->row[i];
    fprintf(fp, "%.6f,%.9g,%.9g,%.9g", r->u, r->dr, r->phi, r->z);
    for (int k = 0; k < 2; k++) {
      const ro_contact_point *p = &r->side[k];
      fprintf(fp, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g,%.6g,%.6g", p->s,
              p->y, p->Y, p->gamma, p->r, p->kw, p->kr, p->a, p->b, p->c11, p->c22,
              p->c23);
    }
    fprintf(fp, "\n");
  }
}

/* One row of the summary. */
static void text_row(FILE *fp, const ro_contact_row *r)
{
  const ro_contact_point *L = &r->side[0], *R = &r->side[1];
  fprintf(fp, "%7.2f %8.4f %8.4f %7.2f %7.2f %7.2f %7.2f %6.2f %6.2f %6.2f %6.2f %5.2f %5.2f %5.2f\n",
          r->u, r->dr, 1e3 * r->phi, L->gamma * DEG, R->gamma * DEG, L->s, R->s, L->a, L->b,
          R->a, R->b, L->c11, L->c22, L->c23);
}

void ro_contact_write_text(FILE *fp, const ro_contact_setup *s, const ro_contact_table *t,
                           ro_int every)
{
  fprintf(fp, "contact: rails inclined 1:%.0f, gauge %g mm at %g mm below the top, flange "
          "backs %g mm apart, r0 %g mm, load %g N, E %g N/mm^2, nu %g\n",
          s->incline > 0 ? 1 / tan(s->incline) : 0.0, s->gauge, s->gauge_depth,
          s->flange_back, s->r0, s->load, s->E, s->nu);
  fprintf(fp, "\n%7s %8s %8s %7s %7s %7s %7s %6s %6s %6s %6s %5s %5s %5s\n", "u mm", "dr mm",
          "phi mrad", "gamL deg", "gamR", "sL mm", "sR mm", "aL mm", "bL", "aR", "bR", "C11L",
          "C22L", "C23L");
  if (every < 1) every = 1;
  for (ro_int i = 0; i < t->n; i += every) text_row(fp, &t->row[i]);
  fprintf(fp, "\nequivalent conicity (harmonic linearisation)\n%7s %8s\n", "A mm", "lambda_e");
  for (int A = 1; A <= 6; A++) fprintf(fp, "%7d %8.4f\n", A, ro_conicity(t, A));
}
