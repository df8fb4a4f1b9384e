/* Benchmark of issue 10 (docs/collocation.md section 11.5):
 *   bench_refine [--quick] [--out DIR] [CASE.ini ...]
 * 1. The default solve of the first problem (case 2): wall time, iterations, the Hessian's
 *    share, every NLP of the refinement, peak memory (in a child process), against a peer
 *    in the same run: one CVODES simulation of the starting curve.
 * 2. For every problem (default cases 2, 4, 14): the reference, the integrator-exact
 *    optimum, is the CVODES QF1 (verify_rtol 1e-10) of a shooting polish at rtol 1e-10
 *    from a collocation solve at mesh_tol 1e-5; then the wall time until within 1e-6 and
 *    within 1e-8 (relative) of it:
 *      collocation with refinement at mesh_tol 1e-3 ... 1e-6 (the loosest mesh_tol whose
 *      curve's CVODES QF1 is within: the choice a user makes in advance),
 *      gradient shooting and Nelder-Mead (first accepted iterate within; at the problem's
 *      rtol 1e-8 for 1e-6, at rtol 1e-10 for 1e-8, since a simulation at 1e-8 is itself
 *      good to ~1e-7 only, docs/simulation.md section 5),
 *    and the ratio of each to the collocation's time.  --quick: case 2 only, no
 *    Nelder-Mead.  Histories in DIR (default bench_refine_out). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "railopt/pipeline.h"
#include "railopt/problem.h"
#include "railopt/shoot.h"
#include "child.h"
#include "shootkit.h"

static const double tols[] = {1e-3, 1e-4, 1e-5, 1e-6};
enum { NTOL = 4 };

/* Figures of one collocation solve, passed back from a child process. */
typedef struct figs {
  int ok, converged, iters, nmesh, nint;
  double J, Jsim, err_est, err_true, wall, t_hess, t_cb, t_lin, t_guess;
  long rss_kb;
  ro_int nvar;
  ro_mesh_record mesh[RO_MAX_MESH_RECORDS];
} figs;

static figs collect(const ro_design_result *r)
{
  figs g;
  memset(&g, 0, sizeof g);
  g.ok = 1, g.converged = r->converged, g.iters = r->info.iterations, g.nmesh = r->nmesh;
  g.nint = r->sizes.nintervals, g.nvar = r->sizes.nvar;
  g.J = r->objective, g.Jsim = r->objective_sim, g.err_est = r->err_objective;
  g.err_true = r->objective_rel_diff, g.wall = r->t_total, g.t_hess = r->info.t_hess;
  g.t_cb = r->info.t_callbacks, g.t_lin = r->info.t_solver, g.t_guess = r->t_guess;
  g.rss_kb = r->peak_rss_kb;
  memcpy(g.mesh, r->mesh, sizeof g.mesh);
  return g;
}

static void fill_figs(const ro_design_result *r, void *out)
{
  *(figs *)out = collect(r);
}

/* Solve p in a child process (its own peak memory). */
static figs run_child(const ro_problem *p)
{
  figs f;
  bk_child_solve(p, fill_figs, &f, sizeof f);
  return f;
}

static void default_solve(const ro_problem *p)
{
  figs f = run_child(p);
  if (!f.ok) {
    printf("default solve failed\n");
    return;
  }
  printf("default solve of %s (%s, h_max %g, mesh_tol %g): %s, %d iterations, %d NLPs, %d "
         "intervals, %d variables\n", p->name, ro_scheme_name(p->mesh.scheme), p->mesh.h_max,
         p->mesh.tol, f.converged ? "converged" : "NOT converged", f.iters, f.nmesh, f.nint,
         f.nvar);
  printf("  wall %.2f s: Ipopt callbacks %.2f s (Hessian %.2f s, %.0f %% of the solve), Ipopt "
         "and linear solver %.2f s; peak %.0f MB\n", f.wall, f.t_cb, f.t_hess,
         100.0 * f.t_hess / f.wall, f.t_lin, f.rss_kb / 1024.0);
  printf("  QF1 collocation %.10f, CVODES %.10f: true error %.2e, estimated %.2e\n", f.J, f.Jsim,
         f.err_true, f.err_est);
  printf("  peer in the same run: the starting curve's CVODES simulation %.3f s; the solve = %.0f "
         "simulations\n", f.t_guess, f.wall / f.t_guess);
  printf("  | NLP | intervals | variables | |y| | iterations | objective | est. error | est. "
         "state | wall s |\n  | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  static const char *const form[] = {"slacks", "band", "exact"};
  for (int k = 0; k < f.nmesh; k++)
    printf("  | %d | %d | %d | %s | %d | %.10f | %.2e | %.2e | %.2f |\n", k + 1,
           f.mesh[k].nintervals, f.mesh[k].nvar, form[f.mesh[k].form], f.mesh[k].iterations,
           f.mesh[k].objective, f.mesh[k].err_objective, f.mesh[k].err_state, f.mesh[k].wall_s);
  printf("\n");
}

/* The integrator-exact optimum: polish at rtol 1e-10 from collocation at mesh_tol 1e-5. */
static double reference(const ro_problem *p, double *t_colloc)
{
  ro_problem q = *p;
  q.mesh.tol = 1e-5;
  ro_design_result c, pol;
  ro_error err;
  double J = NAN;
  if (ro_design_solve(&q, NULL, NULL, NULL, &c, &err) != RO_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return NAN;
  }
  *t_colloc = c.t_total;
  ro_shoot_options o = ro_shoot_options_default();
  o.rtol = 1e-10;
  if (ro_shoot_polish(&q, &c, &o, NULL, NULL, &pol, &err) == RO_OK) J = pol.objective_sim;
  else fprintf(stderr, "%s\n", err.msg);
  printf("  reference (polish at rtol 1e-10 from collocation at mesh_tol 1e-5, %.1f s + %.1f s): "
         "%.12f; the collocation's curve %.12f (%+.2e)\n", c.t_total, pol.t_total, J,
         c.objective_sim, c.objective_sim / J - 1);
  ro_design_result_clear(&c);
  ro_design_result_clear(&pol);
  return J;
}

static void print_time(double t, double base)
{
  if (isfinite(t)) printf(" %.2f s (%.1fx) |", t, t / base);
  else printf(" never |");
}

/* Collocation at every mesh_tol: the time of the loosest one within rel of Jref. */
static void colloc_rows(const ro_problem *p, double Jref, double *t6, double *t8)
{
  *t6 = *t8 = NAN;
  for (int k = 0; k < NTOL; k++) {
    ro_problem q = *p;
    q.mesh.tol = tols[k];
    figs f = run_child(&q);
    double dev = f.ok ? f.Jsim / Jref - 1 : NAN;
    printf("  | collocation mesh_tol %g | %d NLPs, %d intervals, %d iterations | %.2f s | "
           "%.12f | %+.2e | est. %.2e, true %.2e |\n", tols[k], f.nmesh, f.nint, f.iters,
           f.wall, f.Jsim, dev, f.err_est, f.err_true);
    if (fabs(dev) <= 1e-6 && !isfinite(*t6)) *t6 = f.wall;
    if (fabs(dev) <= 1e-8 && !isfinite(*t8)) *t8 = f.wall;
  }
}

static void bench_problem(const char *file, int quick, const char *dir, int first)
{
  static ro_problem p;
  ro_error err;
  if (ro_problem_load(file, &p, &err) != RO_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return;
  }
  p.solver.progress = 0;
  if (first) default_solve(&p);
  printf("%s:\n", p.name);
  double tc, Jref = reference(&p, &tc), t6, t8;
  colloc_rows(&p, Jref, &t6, &t8);
  double base6 = t6, base8 = t8;
  printf("\n  | %s | method | within 1e-6 (ratio to collocation) | within 1e-8 |\n  | --- | --- "
         "| --- | --- |\n  | | collocation |", p.name);
  print_time(t6, base6), print_time(t8, base8), printf("\n");
  const ro_shoot_method ms[] = {RO_SHOOT_GRADIENT, RO_SHOOT_NELDER_MEAD};
  for (int m = 0; m < (quick ? 1 : 2); m++) {
    ro_shoot_options o = ro_shoot_options_default();
    o.method = ms[m];
    run *a = bk_copy(bk_shoot(&p, o, m ? "nelder-mead-1e-8" : "gradient-1e-8", dir, Jref, 1e-6));
    o.rtol = 1e-10;
    run *b = bk_copy(bk_shoot(&p, o, m ? "nelder-mead-1e-10" : "gradient-1e-10", dir, Jref, 1e-8));
    printf("  | | %s |", ro_shoot_method_name(ms[m]));
    print_time(fmin(bk_reach(a, Jref, 1e-6), bk_reach(b, Jref, 1e-6)), base6);
    print_time(bk_reach(b, Jref, 1e-8), base8);
    printf(" (runs: rtol 1e-8 %.1f s to %+.2e, rtol 1e-10 %.1f s to %+.2e)\n", a->wall,
           a->J / Jref - 1, b->wall, b->J / Jref - 1);
    free(a), free(b);
  }
  printf("\n");
}

int main(int argc, char **argv)
{
  const char *files[16], *dir = "bench_refine_out";
  int nf = 0, quick = 0;
  for (int k = 1; k < argc; k++) {
    if (strcmp(argv[k], "--quick") == 0) quick = 1;
    else if (strcmp(argv[k], "--out") == 0 && k + 1 < argc) dir = argv[++k];
    else if (nf < 16) files[nf++] = argv[k];
  }
  if (nf == 0) {
    files[nf++] = "problems/zboinski2021/case02.ini";
    if (!quick) files[nf++] = "problems/zboinski2021/case04.ini";
    if (!quick) files[nf++] = "problems/zboinski2021/case14.ini";
  }
  mkdir(dir, 0755);
  for (int k = 0; k < nf; k++) bench_problem(files[k], quick, dir, k == 0);
  return 0;
}
