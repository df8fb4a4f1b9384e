/* Figures of a sweep folder (plot.h, ro_plot_sweep_dir): the normalised curvature
 * g(x) - x of every optimum beside the standard curve's, one panel per degree, coloured
 * by the classified type (docs/study.md), and the QF1 ratios per case. */
#include "railopt/plot.h"
#include "railopt/alloc.h"
#include "railopt/fileio.h"
#include "railopt/classify.h"
#include "railopt/report.h"
#include "util/util_impl.h"
#include "report/plot_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Points of the curvature table on [0, 1]. */
enum { NX = 200, MAX_DEG = 4 };

typedef struct sweep_plot {
  const ro_sweep_set *set;
  int ndeg;
  int degree[MAX_DEG];   /* the degrees present (first MAX_DEG) */
  int ncol[MAX_DEG];     /* curves of each degree (cases with coefficients) */
} sweep_plot;

/* A record's final curve and its type; 0 if it has no finite coefficients. */
static int case_curve(const ro_sweep_case *c, ro_curve *cv, ro_curv_class *k)
{
  ro_error err;
  if (c->degree < 3 || c->ncoef != c->degree - 2) return 0;
  if (ro_curve_init(cv, RO_FAM_POLY, c->degree, 0.0, &err) != RO_OK) return 0;
  for (ro_int i = 0; i < c->ncoef; i++)
    if (!isfinite(cv->A[i] = c->A[i])) return 0;
  return ro_curve_classify(cv, k, &err) == RO_OK && k->type != RO_CURV_NONE;
}

static double g_minus_x(const ro_curve *cv, double f1, double x)
{
  ro_shape sh;
  ro_curve_shape(cv, x, x >= 1.0 ? -1 : +1, &sh);
  return sh.f / f1 - x;
}

/* curvatures_<n>.csv: x, the standard curve, then g - x of each case of degree n. */
static ro_status write_degree(const char *figdir, const ro_sweep_set *set, int n, int *ncol,
                              ro_error *err)
{
  char path[700];
  snprintf(path, sizeof path, "%s/curvatures_%d.csv", figdir, n);
  ro_curve *cv = ro_calloc((size_t)set->n + 1, sizeof(ro_curve)), std;
  double *f1 = ro_calloc((size_t)set->n + 1, sizeof(double));
  ro_afile *f = NULL;
  ro_status st = (!cv || !f1) ? ro_error_set(err, RO_ERR_NOMEM, "plot: out of memory")
                              : ro_curve_standard(n, &std, err);
  if (st == RO_OK) st = ro_afile_open(path, &f, err);
  if (st == RO_OK) {
    fprintf(f->fp, "x,standard %d", n);
    for (ro_int i = 0; i < set->n; i++) {
      ro_curv_class k;
      f1[i] = NAN;
      if (set->c[i].degree != n || !case_curve(&set->c[i], &cv[i], &k)) continue;
      f1[i] = k.f1;
      fprintf(f->fp, ",case %d (type %d)", set->c[i].case_number, (int)k.type);
      ++*ncol;
    }
    fputc('\n', f->fp);
    for (int j = 0; j <= NX; j++) {
      double x = (double)j / NX;
      fprintf(f->fp, "%.6g,%.8g", x, g_minus_x(&std, 1.0, x));
      for (ro_int i = 0; i < set->n; i++)
        if (isfinite(f1[i])) fprintf(f->fp, ",%.8g", g_minus_x(&cv[i], f1[i], x));
      fputc('\n', f->fp);
    }
    st = ro_afile_commit(f, err);
  }
  ro_free(cv);
  ro_free(f1);
  return st;
}

/* qf1_ratios.csv: case, optimum / parabola, optimum / standard. */
static ro_status write_ratios(const char *figdir, const ro_sweep_set *set, ro_error *err)
{
  char path[700];
  snprintf(path, sizeof path, "%s/qf1_ratios.csv", figdir);
  ro_afile *f;
  ro_status st = ro_afile_open(path, &f, err);
  if (st != RO_OK) return st;
  fprintf(f->fp, "# case,optimum_over_parabola,optimum_over_standard,printed_over_parabola,"
                 "printed_over_standard (converged cases; nan: none)\n");
  for (ro_int i = 0; i < set->n; i++) {
    const ro_sweep_case *c = &set->c[i];
    if (c->ok)
      fprintf(f->fp, "%d,%.8g,%.8g,%.8g,%.8g\n", c->case_number, c->qf1_opt / c->qf1_par,
              c->qf1_opt / c->qf1_std, c->ratio_printed_par, c->ratio_printed_std);
  }
  return ro_afile_commit(f, err);
}

/* Colours of the types 1..5 (0: none). */
static const char *const type_colour[] = {"#888888", "#000000", "#d62728", "#1f77b4", "#2ca02c", "#9467bd"};

static void curvatures(FILE *fp, const void *ctx)
{
  const sweep_plot *sp = ctx;
  fprintf(fp, "set multiplot layout %d,1 title 'Optimum curvatures g(x) - x, g = R k / R k(l0); colour: "
              "type (1 black, 2 red, 3 blue, 4 green, 5 violet)'\n", sp->ndeg);
  fprintf(fp, "set key outside right top\nset xlabel 'x = l / l0'\nset ylabel 'g(x) - x'\nset xrange [0:1]\n");
  for (int d = 0; d < sp->ndeg; d++) {
    fprintf(fp, "set title 'degree %d'\nplot 'curvatures_%d.csv' u 1:2 w l lc rgb '#aaaaaa' lw 3 dt 2 t columnheader(2)",
            sp->degree[d], sp->degree[d]);
    int col = 3;
    for (ro_int i = 0; i < sp->set->n; i++) {
      ro_curve cv;
      ro_curv_class k;
      if (sp->set->c[i].degree != sp->degree[d] || !case_curve(&sp->set->c[i], &cv, &k)) continue;
      fprintf(fp, ", '' u 1:%d w l lc rgb '%s' lw 1.2 dt %d t columnheader(%d)", col, type_colour[k.type],
              1 + (col - 3) % 4, col);
      col++;
    }
    fputc('\n', fp);
  }
  fprintf(fp, "unset multiplot\nunset title\nset xrange [*:*]\n");
}

static void ratios(FILE *fp, const void *ctx)
{
  (void)ctx;
  fprintf(fp, "set title 'QF1 of the optimum relative to the parabola and to the standard curve'\n"
              "set key inside top left maxrows 2 width -4\nset xlabel 'case'\nset ylabel 'ratio'\nset yrange [0:1.3]\n"
              "set style fill solid 0.8 border -1\nset boxwidth 0.35\nset xtics 1\nset xrange [0:*]\n"
              "plot 'qf1_ratios.csv' u ($1 - 0.2):2 w boxes lc rgb '#1f77b4' t 'optimum / parabola', "
              "'' u ($1 + 0.2):3 w boxes lc rgb '#d62728' t 'optimum / standard', "
              "'' u ($1 - 0.2):4 w p pt 9 ps 2 lc rgb '#000000' t 'seed, printed: optimum / parabola', "
              "'' u ($1 + 0.2):5 w p pt 11 ps 2 lc rgb '#000000' t 'seed, printed: optimum / standard', "
              "1 w l lc rgb '#000000' dt 3 notitle\n"
              "unset title\nset yrange [*:*]\nset xrange [*:*]\nset xtics autofreq\nset style fill empty\n");
}

/* The degrees present in the set (sorted, at most MAX_DEG). */
static void find_degrees(sweep_plot *sp)
{
  for (ro_int i = 0; i < sp->set->n; i++) {
    int n = sp->set->c[i].degree, k = 0;
    if (n < 3) continue;
    while (k < sp->ndeg && sp->degree[k] != n) k++;
    if (k == sp->ndeg && sp->ndeg < MAX_DEG) sp->degree[sp->ndeg++] = n;
  }
  for (int a = 0; a < sp->ndeg; a++)
    for (int b = a + 1; b < sp->ndeg; b++)
      if (sp->degree[b] < sp->degree[a]) {
        int t = sp->degree[a];
        sp->degree[a] = sp->degree[b], sp->degree[b] = t;
      }
}

static ro_status write_script(sweep_plot *sp, const ro_plot_options *opt, ro_plot_result *res, ro_error *err)
{
  ro_afile *f;
  ro_status st = ro_plot_open_(res, "plot.gp", &f, err);
  if (st != RO_OK) return st;
  ro_plot_script_begin_(f->fp, "sweep figures");
  if (sp->ndeg) ro_plot_figure_(f->fp, opt, "curvatures", 1000, 450 * sp->ndeg, curvatures, sp, res);
  ro_plot_figure_(f->fp, opt, "qf1_ratios", 1000, 500, ratios, sp, res);
  return ro_afile_commit(f, err);
}

ro_status ro_plot_sweep_dir(const char *dir, const ro_plot_options *opt, ro_plot_result *res,
                            ro_error *err)
{
  memset(res, 0, sizeof *res);
  ro_plot_options o = opt ? *opt : ro_plot_options_default();
  ro_sweep_set set;
  const char *dirs[1] = {dir};
  ro_status st = ro_sweep_collect(dirs, 1, 0, &set, err);
  if (st != RO_OK) return st;
  sweep_plot sp = {&set, 0, {0}, {0}};
  find_degrees(&sp);
  st = ro_plot_dir_(dir, &o, res, err);
  for (int d = 0; st == RO_OK && d < sp.ndeg; d++) st = write_degree(res->dir, &set, sp.degree[d], &sp.ncol[d], err);
  if (st == RO_OK) st = write_ratios(res->dir, &set, err);
  if (st == RO_OK) st = write_script(&sp, &o, res, err);
  if (st == RO_OK) st = ro_plot_run_(&o, res, err);
  ro_sweep_set_clear(&set);
  return st;
}
