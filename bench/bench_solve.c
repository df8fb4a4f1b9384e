/* Benchmark of `railopt solve` on the seed's case 2 (docs/collocation.md, "Cost"):
 *   bench_solve [CASE.ini]            default mesh and tolerance: wall time, Ipopt
 *                                     iterations, time in our callbacks vs Ipopt and its
 *                                     linear solver, peak memory, NLP size; then the same
 *                                     at h = 1, 0.5, 0.25 m for the growth of the cost
 *   bench_solve --schemes [CASE.ini]  accuracy per cost of every scheme and mesh: QF1 by
 *                                     collocation and by CVODES at the optimum
 *   bench_solve --hessian [CASE.ini]  exact, differences, forward and limited-memory
 *                                     Hessians (exact falls back to differences for a
 *                                     model without second derivatives)
 * The meshes of the second table and of --schemes are uniform, without refinement;
 * bench_refine measures the default solve with refinement and its error estimates.
 * Each solve runs in a fresh child process so that peak memory is the solve's own. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "railopt/pipeline.h"
#include "railopt/railopt.h"
#include "child.h"

typedef struct figures {
  int ok, converged, iters;
  double qf1, qf1_sim, wall, t_cb, t_hess, t_lin, t_guess;
  long rss_kb;
  ro_int nvar, ncon, nnzj, nnzh;
} figures;

static void fill_figures(const ro_design_result *r, void *out)
{
  figures *g = out;
  g->ok = 1, g->converged = r->converged, g->iters = r->info.iterations;
  g->qf1 = r->objective, g->qf1_sim = r->objective_sim, g->wall = r->t_total;
  g->t_cb = r->info.t_callbacks, g->t_hess = r->info.t_hess, g->t_lin = r->info.t_solver;
  g->rss_kb = r->peak_rss_kb, g->t_guess = r->t_guess;
  g->nvar = r->sizes.nvar, g->ncon = r->sizes.ncon, g->nnzj = r->sizes.nnz_jac;
  g->nnzh = r->sizes.nnz_hess;
}

/* Solve p in a child process; the figures come back through a pipe. */
static figures run(const ro_problem *p)
{
  figures f;
  bk_child_solve(p, fill_figures, &f, sizeof f);
  return f;
}

static void header(void)
{
  printf("| scheme | h_max m | hessian | vars | cons | jac nnz | hess nnz | status | iters | "
         "QF1 collocation | QF1 CVODES | rel. diff | wall s | callbacks s | of which Hessian s | "
         "Ipopt + linear solver s | peak MB |\n");
  printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | "
         "--- | --- | --- |\n");
}

static void row(const ro_problem *p, const figures *f)
{
  if (!f->ok) {
    printf("| %s | %g | %s | failed |\n", ro_scheme_name(p->mesh.scheme), p->mesh.h_max,
           ro_hessian_name(p->solver.hessian));
    return;
  }
  printf("| %s | %g | %s | %d | %d | %d | %d | %s | %d | %.9f | %.9f | %.2e | %.2f | %.2f | "
         "%.2f | %.2f | %.0f |\n",
         ro_scheme_name(p->mesh.scheme), p->mesh.h_max, ro_hessian_name(p->solver.hessian), f->nvar,
         f->ncon, f->nnzj, f->nnzh, f->converged ? "converged" : "NOT converged", f->iters,
         f->qf1, f->qf1_sim, fabs(f->qf1 - f->qf1_sim) / f->qf1_sim, f->wall, f->t_cb,
         f->t_hess, f->t_lin, f->rss_kb / 1024.0);
  fflush(stdout);
}

/* One uniform mesh of scheme s and width h, no refinement (the schemes' accuracy per
 * cost; the default solve, with refinement, is bench_refine's first table). */
static void with_mesh(ro_problem *q, const ro_problem *p, ro_scheme s, double h)
{
  *q = *p;
  q->mesh.scheme = s;
  q->mesh.h_max = q->mesh.h_min = h;
  q->mesh.tol = 0.0;
}

int main(int argc, char **argv)
{
  const char *file = "problems/zboinski2021/case02.ini";
  int schemes = 0, hess = 0;
  for (int k = 1; k < argc; k++) {
    if (strcmp(argv[k], "--schemes") == 0) schemes = 1;
    else if (strcmp(argv[k], "--hessian") == 0) hess = 1;
    else file = argv[k];
  }
  static ro_problem p, q;
  ro_error err;
  if (ro_problem_load(file, &p, &err) != RO_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return 2;
  }
  p.solver.progress = 0;
  printf("%s: %s\n\n", file, p.name);
  header();
  if (schemes) {
    const double hs[RO_SCHEME_COUNT][3] = {{1.0, 0.5, 0.25}, {2.0, 1.0, 0.5}, {2.0, 1.0, 0.5}};
    for (int s = 0; s < RO_SCHEME_COUNT; s++)
      for (int k = 0; k < 3; k++) {
        with_mesh(&q, &p, (ro_scheme)s, hs[s][k]);
        figures f = run(&q);
        row(&q, &f);
      }
    return 0;
  }
  if (hess) {
    const ro_hessian hv[] = {RO_HESSIAN_EXACT, RO_HESSIAN_DIFFERENCES, RO_HESSIAN_FORWARD,
                             RO_HESSIAN_LIMITED_MEMORY};
    for (int k = 0; k < 4; k++) {
      q = p;
      q.solver.hessian = hv[k];
      figures f = run(&q);
      row(&q, &f);
    }
    return 0;
  }
  figures f = run(&p);
  row(&p, &f);
  if (f.ok && f.t_guess > 0)  /* a peer measured in the same run: machine-independent ratio */
    printf("\npeer in the same process: the CVODES simulation of the starting curve (rtol %g, "
           "with trajectory) took %.3f s; the whole solve = %.0f such simulations\n",
           p.sim.rtol, f.t_guess, f.wall / f.t_guess);
  printf("\ncost against mesh size (default scheme):\n\n");
  header();
  const double hs[] = {1.0, 0.5, 0.25};
  for (int k = 0; k < 3; k++) {
    with_mesh(&q, &p, p.mesh.scheme, hs[k]);
    figures g = run(&q);
    row(&q, &g);
  }
  return 0;
}
