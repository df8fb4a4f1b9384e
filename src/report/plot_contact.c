/* Figures of the contact tables (plot.h, ro_plot_contact; docs/contact.md section 6):
 * the geometry (delta r, contact angles, wheelset roll, rolling radii), the contact
 * patch (Hertz semi-axes, Kalker's coefficients) against the lateral shift u, and the
 * equivalent conicity against the amplitude. */
#include "railopt/plot.h"
#include "railopt/fileio.h"
#include "util/util_impl.h"
#include "report/plot_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Amplitude step of conicity.csv, mm. */
#define CONICITY_DA 0.1

/* contact.csv: the table as `railopt contact --csv` prints it. */
static ro_status write_table(const ro_contact_table *t, const ro_plot_result *res, ro_error *err)
{
  ro_afile *f;
  ro_status st = ro_plot_open_(res, "contact.csv", &f, err);
  if (st != RO_OK) return st;
  ro_contact_write_csv(f->fp, t);
  return ro_afile_commit(f, err);
}

/* conicity.csv: lambda_e at A = 0.1, 0.2, ... mm up to the table's half range. */
static ro_status write_conicity(const ro_contact_table *t, const ro_plot_result *res, ro_error *err)
{
  ro_afile *f;
  ro_status st = ro_plot_open_(res, "conicity.csv", &f, err);
  if (st != RO_OK) return st;
  fprintf(f->fp, "A_mm,lambda_e\n");
  double amax = t->n > 1 ? fmin(-t->row[0].u, t->row[t->n - 1].u) : 0;
  for (int k = 1; k * CONICITY_DA <= amax + 1e-9; k++)
    fprintf(f->fp, "%.4f,%.9g\n", k * CONICITY_DA, ro_conicity(t, k * CONICITY_DA));
  return ro_afile_commit(f, err);
}

/* Columns of contact.csv (ro_contact_write_csv): left side from 5, right from 17. */
enum { COL_SIDE = 12, COL_GAMMA = 8, COL_R = 9, COL_A = 12, COL_C11 = 14 };

/* One quantity of both wheels: left solid, right dashed; scale multiplies column col. */
static void both_sides(FILE *fp, int col, const char *scale, const char *name, int ls)
{
  fprintf(fp, "'contact.csv' skip 1 u 1:($%d%s) w l ls %d t '%s_L', "
              "'' skip 1 u 1:($%d%s) w l ls %d dt 2 t '%s_R'", col, scale, ls, name,
          col + COL_SIDE, scale, ls, name);
}

static void fig_geometry(FILE *fp, const void *ctx)
{
  fprintf(fp, "set multiplot layout 2,2 title '%s: contact geometry' noenhanced\n", (const char *)ctx);
  fprintf(fp, "set xlabel 'lateral shift u (mm)'\nset key left top\n");
  fprintf(fp, "set ylabel '{/Symbol D}r = r_L - r_R (mm)'\n"
              "plot 'contact.csv' skip 1 u 1:2 w l ls 1 t '{/Symbol D}r'\n");
  fprintf(fp, "set key center top\nset ylabel 'contact angle {/Symbol g} (deg)'\nplot ");
  both_sides(fp, COL_GAMMA, "*180/pi", "{/Symbol g}", 2);
  fprintf(fp, "\nset key left top\nset ylabel 'wheelset roll {/Symbol f} (mrad)'\n"
              "plot 'contact.csv' skip 1 u 1:($3*1000) w l ls 4 t '{/Symbol f}'\n");
  fprintf(fp, "set key center top\nset ylabel 'rolling radius r (mm)'\nplot ");
  both_sides(fp, COL_R, "", "r", 5);
  fprintf(fp, "\nunset multiplot\nset key left top\n");
}

static void fig_patch(FILE *fp, const void *ctx)
{
  fprintf(fp, "set multiplot layout 2,1 title '%s: contact patch (Hertz, Kalker)' noenhanced\n",
          (const char *)ctx);
  fprintf(fp, "set xlabel 'lateral shift u (mm)'\nset key outside right top\nset ylabel 'Hertz semi-axis (mm)'\nplot ");
  both_sides(fp, COL_A, "", "a", 2);
  fprintf(fp, ", ");
  both_sides(fp, COL_A + 1, "", "b", 5);
  fprintf(fp, "\nset ylabel 'Kalker coefficient'\nplot ");
  both_sides(fp, COL_C11, "", "C11", 1);
  fprintf(fp, ", ");
  both_sides(fp, COL_C11 + 1, "", "C22", 2);
  fprintf(fp, ", ");
  both_sides(fp, COL_C11 + 2, "", "C23", 4);
  fprintf(fp, "\nunset multiplot\nset key inside left top\n");
}

static void fig_conicity(FILE *fp, const void *ctx)
{
  fprintf(fp, "set title '%s: equivalent conicity (harmonic linearisation)' noenhanced\n",
          (const char *)ctx);
  fprintf(fp, "set xlabel 'amplitude A (mm)'\nset ylabel '{/Symbol l}_e'\nset key left top\n"
              "plot 'conicity.csv' skip 1 u 1:2 w l ls 2 t '{/Symbol l}_e'\nunset title\n");
}

static ro_status write_script(const char *title, const ro_plot_options *opt, ro_plot_result *res,
                              ro_error *err)
{
  ro_afile *f;
  ro_status st = ro_plot_open_(res, "plot.gp", &f, err);
  if (st != RO_OK) return st;
  ro_plot_script_begin_(f->fp, title);
  ro_plot_figure_(f->fp, opt, "contact_geometry", 1100, 850, fig_geometry, title, res);
  ro_plot_figure_(f->fp, opt, "contact_patch", 1000, 850, fig_patch, title, res);
  ro_plot_figure_(f->fp, opt, "conicity", 800, 500, fig_conicity, title, res);
  return ro_afile_commit(f, err);
}

ro_status ro_plot_contact(const char *title, const ro_contact_table *t, const ro_plot_options *opt,
                          ro_plot_result *res, ro_error *err)
{
  memset(res, 0, sizeof *res);
  ro_plot_options o = opt ? *opt : ro_plot_options_default();
  char name[128];
  ro_strlcpy_(name, sizeof name, title ? title : "contact");
  name[strcspn(name, "'")] = '\0';
  ro_status st = ro_plot_dir_(".", &o, res, err);
  if (st == RO_OK) st = write_table(t, res, err);
  if (st == RO_OK) st = write_conicity(t, res, err);
  if (st == RO_OK) st = write_script(name, &o, res, err);
  if (st == RO_OK) st = ro_plot_run_(&o, res, err);
  return st;
}
