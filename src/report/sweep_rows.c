/* What the sweep report derives from each record: the curvature type of the final and
 * of the printed coefficients, R k(l0) of the printed ones, the QF1 ratios
 * (report/sweep_report_impl.h; docs/study.md). */
#include "report/sweep_report_impl.h"

#include <math.h>
#include <string.h>

const char *ro_fmt_(char *buf, const char *fmt, double v, const char *none)
{
  if (!isfinite(v)) return none;
  snprintf(buf, 48, fmt, v);
  if (buf[0] == '-' && strspn(buf + 1, "0.") == strlen(buf + 1)) buf[0] = fmt[1] == '+' ? '+' : ' ';
  if (buf[0] == ' ') memmove(buf, buf + 1, strlen(buf));  /* no "-0.000" */
  return buf;
}

/* A polynomial curve of c's degree with coefficients A; 0 if any is not finite. */
static int poly_curve(const ro_sweep_case *c, const double *A, ro_curve *cv)
{
  ro_error err;
  if (c->degree < 3 || c->ncoef != c->degree - 2) return 0;
  if (ro_curve_init(cv, RO_FAM_POLY, c->degree, 0.0, &err) != RO_OK) return 0;
  for (ro_int i = 0; i < c->ncoef; i++) {
    if (!isfinite(A[i])) return 0;
    cv->A[i] = A[i];
  }
  return 1;
}

static void classify(const ro_sweep_case *c, const double *A, int *has, ro_curv_class *k)
{
  ro_curve cv;
  ro_error err;
  *has = poly_curve(c, A, &cv) && ro_curve_classify(&cv, k, &err) == RO_OK;
}

void ro_sweep_rows_(const ro_sweep_set *set, ro_sweep_row_ *rows)
{
  for (ro_int i = 0; i < set->n; i++) {
    ro_sweep_row_ *r = &rows[i];
    const ro_sweep_case *c = &set->c[i];
    memset(r, 0, sizeof *r);
    r->c = c;
    classify(c, c->A, &r->has_cls, &r->cls);
    if (c->has_printed_A) classify(c, c->A_printed, &r->has_cls_printed, &r->cls_printed);
    r->k_end_printed = r->has_cls_printed ? r->cls_printed.f1 : NAN;
    r->r_par = c->qf1_opt / c->qf1_par;
    r->r_std = c->qf1_opt / c->qf1_std;
    r->r_par_std = c->qf1_par / c->qf1_std;
  }
}
