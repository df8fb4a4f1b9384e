/* Figures of a solve folder (plot.h, ro_plot_solve_dir): the starting curve, the
 * optimum and the parabola of the same length, re-simulated by CVODES; the seed's
 * Fig. 6 (offsets, curvatures), Fig. 7 (body lateral displacement and acceleration),
 * Fig. 8 (body roll acceleration), the designer's figures (plot_design.c) and the Ipopt
 * convergence (history.csv). */
#include "railopt/plot.h"
#include "railopt/alloc.h"
#include "railopt/fileio.h"
#include "railopt/model.h"
#include "railopt/problem.h"
#include "railopt/sim.h"
#include "util/util_impl.h"
#include "report/plot_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

enum { CV_INITIAL = 0, CV_OPTIMUM, CV_PARABOLA, NCURVE };
static const char *const curve_name[NCURVE] = {"initial", "optimum", "parabola"};
/* Points of the geometry table over the transition. */
enum { NGEOM = 500 };

typedef struct plot_ctx {
  ro_problem p;
  ro_curve curve[NCURVE];
  char title[128];
  char history[600];   /* history.csv, relative to the figure folder ("" if none) */
  char solution[600];  /* solution.csv, the same */
  const char *unit[RO_MAX_BOUNDS]; /* SI unit of each bound's quantity ("" unknown) */
  char objective[160]; /* the convergence plot's objective axis label */
} plot_ctx;

/* Problem and the three curves from dir/summary.json. */
static ro_status read_solve(const char *dir, const ro_plot_options *opt, plot_ctx *c, ro_error *err)
{
  char status[64];
  ro_status st = ro_solve_dir_load(dir, opt->problem, &c->p, &c->curve[CV_INITIAL],
                                   &c->curve[CV_OPTIMUM], status, sizeof status, err);
  const ro_curve *pc = &c->p.route.curve;
  int n = pc->family == RO_FAM_POLY ? pc->degree : 3;  /* the spline: the 3rd-degree parabola */
  if (st == RO_OK) st = ro_curve_parabola(n, &c->curve[CV_PARABOLA], err);
  snprintf(c->title, sizeof c->title, "%.80s (%.40s)", c->p.name, status);
  return st;
}

/* curves.csv: l, then y, k and y - y_parabola of each curve over the transition. */
static ro_status write_geometry(const plot_ctx *c, const char *figdir, ro_error *err)
{
  char path[700];
  snprintf(path, sizeof path, "%s/curves.csv", figdir);
  ro_afile *f;
  ro_status st = ro_afile_open(path, &f, err);
  if (st != RO_OK) return st;
  fprintf(f->fp, "# l_m,y_initial_m,y_optimum_m,y_parabola_m,k_initial_1_km,k_optimum_1_km,"
                 "k_parabola_1_km,dy_initial_mm,dy_optimum_mm\n");
  const ro_route *r0 = &c->p.route;
  for (int i = 0; i <= NGEOM; i++) {
    double l = r0->l0 * i / NGEOM, y[NCURVE], k[NCURVE];
    for (int j = 0; j < NCURVE; j++) {
      ro_route r = *r0;
      r.curve = c->curve[j];
      ro_geom g;
      ro_route_eval(&r, r.Ls + l, i == NGEOM ? -1 : +1, &g);
      y[j] = g.y, k[j] = 1000.0 * g.k;
    }
    fprintf(f->fp, "%.10g,%.12g,%.12g,%.12g,%.10g,%.10g,%.10g,%.8g,%.8g\n", l, y[0], y[1], y[2], k[0],
            k[1], k[2], 1000.0 * (y[0] - y[2]), 1000.0 * (y[1] - y[2]));
  }
  return ro_afile_commit(f, err);
}

/* sim_<curve>.csv: s, y_b (mm), a_b, roll_acc_b of one simulation. */
static ro_status write_sim(const ro_model *m, const ro_sim_result *r, const char *path, ro_error *err)
{
  ro_int iy = ro_model_state_index(m, "y_b"), ia = ro_model_output_index(m, "a_b");
  ro_int ir = ro_model_output_index(m, "roll_acc_b");
  ro_afile *f;
  ro_status st = ro_afile_open(path, &f, err);
  if (st != RO_OK) return st;
  fprintf(f->fp, "# s_m,y_b_mm,a_b_m_s2,roll_acc_b_rad_s2 (%s)\n", r->ok ? "completed" : r->message);
  const ro_traj *t = &r->traj;
  for (ro_int i = 0; i < t->n; i++)
    fprintf(f->fp, "%.10g,%.10g,%.10g,%.10g\n", t->s[i], iy >= 0 ? 1000.0 * t->x[i * t->nx + iy] : NAN,
            ia >= 0 ? t->y[i * t->ny + ia] : NAN, ir >= 0 ? t->y[i * t->ny + ir] : NAN);
  return ro_afile_commit(f, err);
}

/* SI unit of quantity q: a model output's, a geometry field's (docs/problem-file.md,
 * [constraints]), "" for a state. */
static const char *quantity_unit(const ro_model *m, const char *q)
{
  static const char *const gname[] = {"k", "dk", "ddk", "psi", "y", "h", "dh", "phi", "dphi"};
  static const char *const gunit[] = {"1/m", "1/m^2", "1/m^3", "rad", "m", "m", "-", "rad", "rad/m"};
  ro_int io = ro_model_output_index(m, q);
  if (io >= 0) return m->output_units[io];
  for (size_t k = 0; k < sizeof gname / sizeof gname[0]; k++)
    if (!strcmp(q, gname[k])) return gunit[k];
  return "";
}

/* Simulate the three curves and write their CSVs: with [scenario NAME] sections the
 * objective scenario's own model (the stacked model has no plain y_b or a_b), whose name
 * fig 7's title gives. */
static ro_status simulate(plot_ctx *c, const ro_plot_options *opt, ro_plot_result *pr, ro_error *err)
{
  const char *figdir = pr->dir;
  const ro_problem *p = &c->p;
  ro_model *m = NULL, *ms = NULL;
  ro_status st = ro_problem_model(p, &m, err);
  if (st == RO_OK && p->nscen) st = ro_problem_scenario_model(p, p->scen_obj, &ms, err);
  ro_int io = st == RO_OK ? ro_model_output_index(m, p->objective.output) : -1;
  ro_plot_objective_label_(&p->objective, io >= 0 ? m->output_units[io] : NULL, c->objective,
                           sizeof c->objective);
  for (ro_int b = 0; st == RO_OK && b < p->nbounds; b++) c->unit[b] = quantity_unit(m, p->bounds[b].name);
  for (int j = 0; st == RO_OK && j < NCURVE; j++) {
    ro_route r = p->route;
    r.curve = c->curve[j];
    ro_sim_settings s = p->sim;
    s.ds_out = opt->ds > 0 ? opt->ds : 0.1;
    s.rtol = opt->rtol > 0 ? opt->rtol : RO_PLOT_RTOL;
    ro_sim_result res;
    st = ro_sim_run(ms ? ms : m, &r, &s, &res, err);
    if (st == RO_OK && !res.ok && !pr->sim_failed++)
      snprintf(pr->sim_message, sizeof pr->sim_message, "%s: %s", curve_name[j], res.message);
    char path[700];
    snprintf(path, sizeof path, "%s/sim_%s.csv", figdir, curve_name[j]);
    if (st == RO_OK) st = write_sim(ms ? ms : m, &res, path, err);
    ro_sim_result_clear(&res);
  }
  ro_model_free(ms);
  ro_model_free(m);
  return st;
}

static void fig6(FILE *fp, const void *ctx)
{
  const plot_ctx *c = ctx;
  fprintf(fp, "set multiplot layout 3,1 title '%s: transition curves (seed Fig. 6)' noenhanced\n", c->title);
  fprintf(fp, "unset arrow\nset xrange [0:l0]\nset key left top\nset xlabel 'l (m)'\n");
  fprintf(fp, "set ylabel 'offset y (m)'\nplot 'curves.csv' u 1:2 w l ls 1 t 'initial (standard)', "
              "'' u 1:3 w l ls 2 t 'optimum', '' u 1:4 w l ls 3 t 'parabola'\n");
  fprintf(fp, "set ylabel 'curvature k (1/km)'\nplot 'curves.csv' u 1:5 w l ls 1 t 'initial (standard)', "
              "'' u 1:6 w l ls 2 t 'optimum', '' u 1:7 w l ls 3 t 'parabola'\n");
  fprintf(fp, "set key left bottom\nset ylabel 'y - y_{parabola} (mm)'\nplot 'curves.csv' u 1:8 w l ls 1 t 'initial (standard)', "
              "'' u 1:9 w l ls 2 t 'optimum', 0 w l ls 3 t 'parabola'\n");
  fprintf(fp, "unset multiplot\nset xrange [*:*]\n");
}

static void fig7(FILE *fp, const void *ctx)
{
  const plot_ctx *c = ctx;
  if (c->p.nscen)
    fprintf(fp, "set multiplot layout 2,1 title '%s: car body of scenario %s (seed Fig. 7)' "
            "noenhanced\n", c->title, c->p.scen[c->p.scen_obj].name);
  else
    fprintf(fp, "set multiplot layout 2,1 title '%s: car body (seed Fig. 7)' noenhanced\n", c->title);
  ro_plot_ends_(fp);
  fprintf(fp, "set key left top\nset xlabel 's (m)'\nset ylabel 'lateral displacement y_b (mm)'\n"
              "plot 'sim_initial.csv' u 1:2 w l ls 1 t 'initial (standard)', 'sim_optimum.csv' u 1:2 w l ls 2 t "
              "'optimum', 'sim_parabola.csv' u 1:2 w l ls 3 t 'parabola'\n");
  fprintf(fp, "set ylabel 'lateral acceleration a_b (m/s^2)'\n"
              "plot 'sim_initial.csv' u 1:3 w l ls 1 t 'initial (standard)', 'sim_optimum.csv' u 1:3 w l ls 2 t "
              "'optimum', 'sim_parabola.csv' u 1:3 w l ls 3 t 'parabola'\n");
  fprintf(fp, "unset multiplot\nunset arrow\n");
}

static void fig8(FILE *fp, const void *ctx)
{
  const plot_ctx *c = ctx;
  fprintf(fp, "set title '%s: car body roll acceleration (seed Fig. 8)' noenhanced\n", c->title);
  ro_plot_ends_(fp);
  fprintf(fp, "set key left top\nset xlabel 's (m)'\nset ylabel 'roll acceleration (rad/s^2)'\n"
              "plot 'sim_initial.csv' u 1:4 w l ls 1 t 'initial (standard)', 'sim_optimum.csv' u 1:4 w l ls 2 t "
              "'optimum', 'sim_parabola.csv' u 1:4 w l ls 3 t 'parabola'\n");
  fprintf(fp, "unset title\nunset arrow\n");
}

static void convergence(FILE *fp, const void *ctx)
{
  const plot_ctx *c = ctx;
  fprintf(fp, "set multiplot layout 2,1 title '%s: Ipopt iterations' noenhanced\n", c->title);
  fprintf(fp, "set key right top\nset xlabel 'iteration'\nset ylabel 'objective: %s'\n"
              "plot '%s' skip 1 u 1:3 w lp ls 2 pt 7 ps 0.5 t 'objective (Ipopt)'\n", c->objective,
          c->history);
  fprintf(fp, "set logscale y\nset format y '10^{%%L}'\nset ylabel 'infeasibility, barrier'\n"
              "plot '%s' skip 1 u 1:($4 > 0 ? $4 : 1/0) w lp ls 1 pt 7 ps 0.5 t 'inf_{pr}', "
              "'' skip 1 u 1:($5 > 0 ? $5 : 1/0) w lp ls 4 pt 5 ps 0.5 t 'inf_{du}', "
              "'' skip 1 u 1:($6 > 0 ? $6 : 1/0) w l ls 3 t 'barrier {/Symbol m}'\n", c->history);
  fprintf(fp, "unset logscale y\nset format y '%%g'\nunset multiplot\n");
}

/* Copy dir/name into the figure folder (atomically), so that the folder holds
 * everything its script reads; copied[] is name, or "" when there is none. */
static ro_status copy_in(const char *dir, const char *name, const ro_plot_result *res, char *copied,
                         size_t len, ro_error *err)
{
  char from[600], to[700], buf[8192];
  snprintf(from, sizeof from, "%s/%s", dir, name);
  snprintf(to, sizeof to, "%s/%s", res->dir, name);
  copied[0] = '\0';
  FILE *in = fopen(from, "rb");
  if (!in) return RO_OK;
  ro_afile *f;
  ro_status st = ro_afile_open(to, &f, err);
  for (size_t n; st == RO_OK && (n = fread(buf, 1, sizeof buf, in)) > 0;) fwrite(buf, 1, n, f->fp);
  fclose(in);
  if (st == RO_OK) st = ro_afile_commit(f, err);
  if (st == RO_OK) snprintf(copied, len, "%s", name);
  return st;
}

static ro_status write_script(const plot_ctx *c, const ro_plot_options *opt, ro_plot_result *res,
                              ro_error *err)
{
  ro_afile *f;
  ro_status st = ro_plot_open_(res, "plot.gp", &f, err);
  if (st != RO_OK) return st;
  ro_plot_script_begin_(f->fp, c->title);
  fprintf(f->fp, "Ls = %.17g\nl0 = %.17g\n", c->p.route.Ls, c->p.route.l0);
  ro_plot_figure_(f->fp, opt, "fig6_curves", 1000, 1100, fig6, c, res);
  ro_plot_figure_(f->fp, opt, "fig7_body", 1000, 800, fig7, c, res);
  ro_plot_figure_(f->fp, opt, "fig8_roll", 1000, 500, fig8, c, res);
  ro_plot_design_ctx_ d = {&c->p, c->title, c->solution, c->unit};
  ro_plot_design_figures_(f->fp, opt, &d, res);
  if (c->history[0]) ro_plot_figure_(f->fp, opt, "convergence", 1000, 800, convergence, c, res);
  return ro_afile_commit(f, err);
}

ro_status ro_plot_solve_dir(const char *dir, const ro_plot_options *opt, ro_plot_result *res,
                            ro_error *err)
{
  memset(res, 0, sizeof *res);
  ro_plot_options o = opt ? *opt : ro_plot_options_default();
  plot_ctx *c = ro_calloc(1, sizeof *c);
  if (!c) return ro_error_set(err, RO_ERR_NOMEM, "plot: out of memory");
  ro_status st = read_solve(dir, &o, c, err);
  if (st == RO_OK) st = ro_plot_dir_(dir, &o, res, err);
  if (st == RO_OK && strchr(c->title, '\'')) c->title[strcspn(c->title, "'")] = '\0';
  if (st == RO_OK) st = copy_in(dir, "history.csv", res, c->history, sizeof c->history, err);
  if (st == RO_OK && c->p.nbounds > 0)
    st = copy_in(dir, "solution.csv", res, c->solution, sizeof c->solution, err);
  if (st == RO_OK) st = write_geometry(c, res->dir, err);
  if (st == RO_OK) st = ro_plot_design_data_(&c->p, c->curve, curve_name, NCURVE, CV_OPTIMUM, res, err);
  if (st == RO_OK) st = simulate(c, &o, res, err);
  if (st == RO_OK) st = write_script(c, &o, res, err);
  if (st == RO_OK) st = ro_plot_run_(&o, res, err);
  ro_free(c);
  return st;
}
