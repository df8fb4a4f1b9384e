/* report.md of a sweep: the seed's Tables 1-3 and QF1 values beside ours, verification,
 * failures (report/sweep_report_impl.h; the columns are explained in docs/study.md).
 * Deterministic: only the records' numbers enter, no times, paths or dates. */
#include "report/sweep_report_impl.h"
#include "railopt/alloc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NONE "-"

static int not_run(const ro_sweep_case *c)
{
  return !strcmp(c->status, "missing") || !strcmp(c->status, "not_run");
}

static void header(FILE *fp, const ro_sweep_set *set)
{
  ro_int ok = 0, nr = 0;
  for (ro_int i = 0; i < set->n; i++) ok += set->c[i].ok, nr += not_run(&set->c[i]);
  fprintf(fp, "# railopt sweep report: %d cases\n\n", (int)set->n);
  fprintf(fp, "%d converged and verified by CVODES, %d failed, %d not run or missing.\n",
          (int)ok, (int)(set->n - ok - nr), (int)nr);
  if (set->nshards_missing)
    fprintf(fp, "**%d shard(s) of the split are missing**: their cases are marked missing.\n",
            (int)set->nshards_missing);
  fprintf(fp, "\nEvery number is computed from the records cases/*/record.json (docs/study.md\n"
              "explains the columns). QF1 = (1/Lc) int |a_b| ds, by CVODES: the optimum at\n"
              "verify_rtol, the standard curve and the parabola of the same length at the\n"
              "problem's rtol. Printed values come from the problem files (l0, type) and the\n"
              "problem folder's table3.csv and qf1.csv.\n");
}

static void table1(FILE *fp, const ro_sweep_set *set)
{
  char b[7][48];
  fprintf(fp, "\n## Table 1: parameters\n\n");
  fprintf(fp, "| case | file | n | R m | H mm | v m/s | a_unb m/s^2 | l0 rule m | l0 printed m "
              "| rule - printed m | flag |\n");
  fprintf(fp, "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (ro_int i = 0; i < set->n; i++) {
    const ro_sweep_case *c = &set->c[i];
    fprintf(fp, "| %d | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s |\n", c->case_number,
            c->file, c->degree, ro_fmt_(b[0], "%.0f", c->R, NONE),
            ro_fmt_(b[1], "%.0f", 1000.0 * c->H, NONE), ro_fmt_(b[2], "%.2f", c->v, NONE),
            ro_fmt_(b[3], "%+.3f", c->a_unb, NONE), ro_fmt_(b[4], "%.2f", c->l0_rule, NONE),
            ro_fmt_(b[5], "%.2f", c->l0_printed, NONE),
            ro_fmt_(b[6], "%+.3f", c->l0_rule - c->l0_printed, NONE),
            c->l0_flagged ? "**FLAG**" : "");
  }
  fprintf(fp, "\nflag: printed and rule lengths differ by more than 0.1 %% (docs/problem-file.md,\n"
              "\"Length rule\"); the rule length is the one solved.\n");
}

/* "3" or "-" for a type. */
static const char *type_str(char *buf, int has, int t)
{
  if (!has || t <= 0) return NONE;
  snprintf(buf, 48, "%d", t);
  return buf;
}

static void table2_row(FILE *fp, const ro_sweep_row_ *r)
{
  const ro_sweep_case *c = r->c;
  const ro_curv_class *k = &r->cls;
  char b[10][48];
  const char *same = !r->has_cls || !c->type_printed ? NONE
                     : (int)k->type == c->type_printed ? "yes" : "**no**";
  fprintf(fp, "| %d | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
          c->case_number, c->degree, ro_fmt_(b[0], "%.0f", c->R, NONE),
          ro_fmt_(b[1], "%.0f", 1000.0 * c->H, NONE), c->status,
          type_str(b[2], c->type_printed > 0, c->type_printed), type_str(b[3], r->has_cls, (int)k->type),
          same, ro_fmt_(b[4], "%.3f", r->has_cls ? k->dev_line : NAN, NONE),
          ro_fmt_(b[5], "%.3f", r->has_cls ? k->dev_std : NAN, NONE),
          ro_fmt_(b[6], "%.3f", r->has_cls ? k->alpha : NAN, NONE),
          ro_fmt_(b[7], "%.3f", r->has_cls ? k->above : NAN, NONE),
          ro_fmt_(b[8], "%.3f", r->has_cls ? k->below : NAN, NONE),
          r->has_cls ? (k->changes_e == 1 ? "1" : k->changes_e == 0 ? "0" : "2+") : NONE,
          ro_fmt_(b[9], "%.2f", r->has_cls ? k->x_inflection : NAN, NONE));
}

/* Counts of each type, ours and printed, and the agreement. */
static void type_counts(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows)
{
  int ours[6] = {0}, printed[6] = {0}, agree = 0, both = 0;
  for (ro_int i = 0; i < set->n; i++) {
    const ro_sweep_row_ *r = &rows[i];
    int tp = r->c->type_printed;
    if (r->has_cls) ours[r->cls.type]++;
    if (tp >= 1 && tp <= 5) printed[tp]++;
    if (r->has_cls && tp >= 1 && tp <= 5) both++, agree += (int)r->cls.type == tp;
  }
  fprintf(fp, "\nSame type as printed: %d of %d.\n\n| type | printed | ours |\n| --- | --- | --- |\n",
          agree, both);
  for (int t = 1; t <= 5; t++)
    fprintf(fp, "| %d %s | %d | %d |\n", t, ro_curv_type_name((ro_curv_type)t), printed[t], ours[t]);
  if (ours[0]) fprintf(fp, "| none | 0 | %d |\n", ours[0]);
}

/* The rule applied to the printed coefficients: a check of the rule against the seed. */
static void printed_types(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows)
{
  int any = 0;
  for (ro_int i = 0; i < set->n; i++) {
    const ro_sweep_row_ *r = &rows[i];
    if (!r->has_cls_printed) continue;
    if (!any++)
      fprintf(fp, "\nThe rule applied to the seed's printed coefficients (Table 3):\n\n"
                  "| case | printed type | rule on printed coefficients | R k(l0) | dev. line | "
                  "dev. standard | alpha |\n| --- | --- | --- | --- | --- | --- | --- |\n");
    char b[6][48];
    const ro_curv_class *k = &r->cls_printed;
    fprintf(fp, "| %d | %s | %s | %s | %s | %s | %s |\n", r->c->case_number,
            type_str(b[0], r->c->type_printed > 0, r->c->type_printed),
            type_str(b[1], 1, (int)k->type), ro_fmt_(b[2], "%.4f", k->f1, NONE),
            ro_fmt_(b[3], "%.3f", k->dev_line, NONE), ro_fmt_(b[4], "%.3f", k->dev_std, NONE),
            ro_fmt_(b[5], "%.3f", k->alpha, NONE));
  }
}

static void table2(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows)
{
  fprintf(fp, "\n## Table 2: curvature type of the optimum\n\n");
  fprintf(fp, "Types: 1 standard-like, 2 inflection in the middle, 3 linear, 4 convex, 5 concave;\n"
              "rule and thresholds in docs/study.md. Deviations are in units of the standard\n"
              "curve's max |f - x|; alpha: g - x ~ alpha (f_std - x).\n\n");
  fprintf(fp, "| case | n | R m | H mm | status | printed | ours | same | dev. line | dev. standard "
              "| alpha | above | below | sign changes f-x | x inflection |\n");
  fprintf(fp, "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (ro_int i = 0; i < set->n; i++) table2_row(fp, &rows[i]);
  type_counts(fp, set, rows);
  printed_types(fp, set, rows);
}

static void table3_case(FILE *fp, const ro_sweep_row_ *r)
{
  const ro_sweep_case *c = r->c;
  char b[3][48];
  fprintf(fp, "\n### Case %d (degree %d), status %s\n\n| coefficient | printed | ours | ours - printed |\n"
              "| --- | --- | --- | --- |\n", c->case_number, c->degree, c->status);
  for (ro_int i = c->ncoef - 1; i >= 0; i--)
    fprintf(fp, "| A%d | %s | %s | %s |\n", (int)i + 3, ro_fmt_(b[0], "%.5f", c->A_printed[i], NONE),
            ro_fmt_(b[1], "%.5f", c->A[i], NONE), ro_fmt_(b[2], "%+.5f", c->A[i] - c->A_printed[i], NONE));
  fprintf(fp, "| R k(l0) | %s | %s | |\n", ro_fmt_(b[0], "%.4f", r->k_end_printed, NONE),
          ro_fmt_(b[1], "%.4f", c->k_end_R, NONE));
  if (fabs(r->k_end_printed - 1.0) > 1e-3)
    fprintf(fp, "\nThe printed coefficients give R k(l0) = %.4f: they violate k(l0) = 1/R, which the\n"
                "seed imposes (a misprint; shared/PAPER.md).\n", r->k_end_printed);
}

static void table3(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows)
{
  fprintf(fp, "\n## Table 3: optimum coefficients\n\n"
              "Cases whose coefficients the seed prints; every case's coefficients are in table3.csv.\n");
  int any = 0;
  for (ro_int i = 0; i < set->n; i++)
    if (set->c[i].has_printed_A) table3_case(fp, &rows[i]), any = 1;
  if (!any) fprintf(fp, "\n(no printed coefficients for these cases)\n");
}

static void qf1_row(FILE *fp, const ro_sweep_row_ *r)
{
  const ro_sweep_case *c = r->c;
  char b[8][48];
  fprintf(fp, "| %d | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", c->case_number, c->status,
          ro_fmt_(b[0], "%.6g", c->qf1_opt, NONE), ro_fmt_(b[1], "%.6g", c->qf1_colloc, NONE),
          ro_fmt_(b[2], "%.6g", c->qf1_par, NONE), ro_fmt_(b[3], "%.6g", c->qf1_std, NONE),
          ro_fmt_(b[4], "%.3f", r->r_par, NONE), ro_fmt_(b[5], "%.3f", r->r_std, NONE),
          ro_fmt_(b[6], "%.3f", r->r_par_std, NONE), ro_fmt_(b[7], "%.6g", c->qf1_seed, NONE));
}

static int cmp_dbl(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* min / median / max of the finite v[n] (sorted in place) into text. */
static void range(double *v, int n, char *text, size_t len)
{
  int m = 0;
  for (int i = 0; i < n; i++)
    if (isfinite(v[i])) v[m++] = v[i];
  if (!m) {
    snprintf(text, len, NONE);
    return;
  }
  qsort(v, (size_t)m, sizeof(double), cmp_dbl);
  double med = m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
  snprintf(text, len, "%.3f / %.3f / %.3f", v[0], med, v[m - 1]);
}

/* Ratios over the converged cases and the seed's ranking optimum < parabola < standard. */
static void qf1_summary(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows)
{
  double *a = ro_calloc(2 * (size_t)set->n + 2, sizeof(double)), *b = a ? a + set->n + 1 : NULL;
  if (!a) return;
  int n = 0, both = 0, below_both = 0, par_below_std = 0;
  for (ro_int i = 0; i < set->n; i++) {
    const ro_sweep_row_ *r = &rows[i];
    if (!r->c->ok) continue;
    a[n] = r->r_par, b[n] = r->r_std, n++;
    if (!isfinite(r->r_par) || !isfinite(r->r_std)) continue;
    both++;
    below_both += r->r_par < 1.0 && r->r_std < 1.0;
    par_below_std += r->r_par_std < 1.0;
  }
  char ta[64], tb[64];
  range(a, n, ta, sizeof ta);
  range(b, n, tb, sizeof tb);
  fprintf(fp, "\nOver the %d converged cases: optimum/parabola min / median / max %s,\n"
              "optimum/standard %s. Of the %d with both comparisons, the optimum is below both\n"
              "in %d; the parabola is below the standard curve in %d.\n",
          n, ta, tb, both, below_both, par_below_std);
  ro_free(a);
}

static void qf1_printed(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows)
{
  int any = 0;
  for (ro_int i = 0; i < set->n; i++) {
    const ro_sweep_case *c = &set->c[i];
    if (!isfinite(c->qf1_printed_opt) && !isfinite(c->ratio_printed_par)) continue;
    if (!any++)
      fprintf(fp, "\nThe seed's printed values beside ours:\n\n| case | | QF1 optimum | QF1 parabola "
                  "| QF1 standard | optimum/parabola | optimum/standard |\n| --- | --- | --- | --- | --- | --- | --- |\n");
    char b[8][48];
    fprintf(fp, "| %d | seed (printed) | %s | %s | %s | %s (%s) | %s (%s) |\n", c->case_number,
            ro_fmt_(b[0], "%.7f", c->qf1_printed_opt, NONE), ro_fmt_(b[1], "%.7f", c->qf1_printed_par, NONE),
            ro_fmt_(b[2], "%.7f", c->qf1_printed_std, NONE), ro_fmt_(b[3], "%.2f", c->ratio_printed_par, NONE),
            ro_fmt_(b[4], "%.3f", c->qf1_printed_opt / c->qf1_printed_par, NONE),
            ro_fmt_(b[5], "%.2f", c->ratio_printed_std, NONE),
            ro_fmt_(b[6], "%.3f", c->qf1_printed_opt / c->qf1_printed_std, NONE));
    fprintf(fp, "| %d | railopt, wagon2 | %s | %s | %s | %s | %s |\n", c->case_number,
            ro_fmt_(b[0], "%.7f", c->qf1_opt, NONE), ro_fmt_(b[1], "%.7f", c->qf1_par, NONE),
            ro_fmt_(b[2], "%.7f", c->qf1_std, NONE), ro_fmt_(b[3], "%.3f", rows[i].r_par, NONE),
            ro_fmt_(b[4], "%.3f", rows[i].r_std, NONE));
  }
  if (any)
    fprintf(fp, "\nIn parentheses: the quotient of the printed QF1 values (the printed ratios are\n"
                "truncated to two digits).\n");
}

static void qf1_table(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows)
{
  fprintf(fp, "\n## QF1 of the optimum, the parabola and the standard curve (m/s^2)\n\n");
  fprintf(fp, "| case | status | optimum (CVODES) | optimum (collocation) | parabola | standard "
              "| optimum/parabola | optimum/standard | parabola/standard | seed's optimum in wagon2 |\n");
  fprintf(fp, "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (ro_int i = 0; i < set->n; i++) qf1_row(fp, &rows[i]);
  fprintf(fp, "\nseed's optimum in wagon2: QF1 of the printed Table 3 coefficients simulated with\n"
              "this model (as printed, without imposing k(l0) = 1/R).\n");
  qf1_summary(fp, set, rows);
  qf1_printed(fp, set, rows);
}

static void verification(FILE *fp, const ro_sweep_set *set)
{
  char b[4][48];
  fprintf(fp, "\n## Verification\n\n| case | status | iterations | max defect / scale | KKT error "
              "| QF1 collocation vs CVODES | R k(l0) - 1 |\n| --- | --- | --- | --- | --- | --- | --- |\n");
  for (ro_int i = 0; i < set->n; i++) {
    const ro_sweep_case *c = &set->c[i];
    if (not_run(c) || !strcmp(c->status, "bad_input")) continue;
    fprintf(fp, "| %d | %s | %d | %s | %s | %s | %s |\n", c->case_number, c->status, c->iterations,
            ro_fmt_(b[0], "%.1e", c->defect_max, NONE), ro_fmt_(b[1], "%.1e", c->kkt_error, NONE),
            ro_fmt_(b[2], "%.1e", c->rel_diff, NONE), ro_fmt_(b[3], "%.1e", c->k_end_R - 1.0, NONE));
  }
}

static void failures(FILE *fp, const ro_sweep_set *set)
{
  int any = 0;
  for (ro_int i = 0; i < set->n; i++) {
    const ro_sweep_case *c = &set->c[i];
    if (!c->message[0]) continue;
    if (!any++) fprintf(fp, "\n## Failures and notes\n\n");
    char num[32] = "";  /* a file that did not load has no case number */
    if (c->case_number > 0) snprintf(num, sizeof num, " (case %d)", c->case_number);
    fprintf(fp, "- %s%s: %s%s: %s\n", c->id, num, c->status, c->ok ? "" : " (failed)", c->message);
  }
}

void ro_sweep_md_(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows)
{
  header(fp, set);
  table1(fp, set);
  table2(fp, set, rows);
  table3(fp, set, rows);
  qf1_table(fp, set, rows);
  verification(fp, set);
  failures(fp, set);
}
