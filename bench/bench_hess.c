/* Benchmark of the Hessian of the Lagrangian on a design problem (docs/collocation.md
 * section 7.7):
 *   bench_hess [CASE.ini] [--reps N] [--solve]
 * One NLP Hessian evaluation at the problem's initial point (the simulated starting
 * curve) with multipliers pseudo-random in [-1, 1], on the problem's mesh, by
 *   - differences: central differences of the Jacobian, point by point
 *     (`hessian = differences`, the fallback of `exact` for wagon2 today);
 *   - the exact path: the design OCP's chain rule (design_hess.c) over the model's
 *     second-order callback, here ro_model_hess_diff presented as if it were analytic
 *     (wagon2 has none yet), so the time splits into the model's Hessian calls, the model
 *     evaluations of the cant-curvature term, and the plumbing (samples, chain rule,
 *     scatter), reported per evaluation point and in units of one model evaluation with
 *     Jacobians measured in the same run.
 * The median of N (default 5) alternating repetitions of each.  --solve also solves the
 * NLP with both Hessians (iterations, time, objective).
 *   bench_hess [CASE.ini] --kkt [--reps N]
 * instead: solve the NLP (exact Hessian path) and time MUMPS's analysis and
 * factorisation of the KKT matrix at its optimum, in railopt's layout and with
 * per-interval copies of the parameters (bench/kkt_layout.c, docs/collocation.md
 * section 9.3); RO_KKT_MUMPS="icntl6=5,cntl1=1e-8;icntl7=6" measures railopt's layout
 * under other MUMPS controls instead. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "railopt/railopt.h"
#include "railopt/design.h"
#include "kkt_layout.h"

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The model seen through timers: wagon2's evaluation, and ro_model_hess_diff as its
 * second-order callback. */
typedef struct timed {
  const ro_model *inner;
  ro_model_hdiff *hd;
  int on;
  long n_eval, n_hess;
  double t_eval, t_hess;
} timed;

static timed T;

static int timed_eval(void *d, double s, const double *x, const double *g, double *f,
                      double *y, double *fx, double *fg, double *yx, double *yg)
{
  (void)d;
  double t0 = T.on ? now() : 0.0;
  int r = T.inner->eval(T.inner->data, s, x, g, f, y, fx, fg, yx, yg);
  if (T.on) T.t_eval += now() - t0, T.n_eval++;
  return r;
}

static int timed_hess(void *d, double s, const double *x, const double *g, const double *wf,
                      const double *wy, double *H)
{
  (void)d;
  double t0 = T.on ? now() : 0.0;
  int r = ro_model_hess_diff(T.hd, s, x, g, wf, wy, H);
  if (T.on) T.t_hess += now() - t0, T.n_hess++;
  return r;
}

typedef struct setup {
  ro_problem p;
  ro_model *m;
  ro_model W;         /* the timed wrapper */
  ro_bc *bc;
  ro_route route;
  ro_ocp *o;
  ro_colloc *c;
  ro_sim_result sim;
  double z[RO_MAX_COEF];
  double *v, *lam, *val, *work;
  int own_model;      /* 1: the OCP on the model itself, not on the timed wrapper */
} setup;

static int fail(const ro_error *err)
{
  fprintf(stderr, "%s\n", err->msg);
  return 2;
}

static ro_status start_curve(setup *S, ro_error *err)
{
  int n = S->route.curve.degree;
  ro_status st = S->p.initial == RO_INIT_PARABOLA ? ro_curve_parabola(n, &S->route.curve, err)
                                                  : ro_curve_standard(n, &S->route.curve, err);
  if (st == RO_OK) st = ro_bc_setup(S->p.bc, S->p.nbc, n, S->route.R, S->route.l0, &S->bc, err);
  if (st != RO_OK) return st;
  ro_bc_project(S->bc, S->route.curve.A, S->z);
  ro_bc_coeffs(S->bc, S->z, S->route.curve.A);
  return RO_OK;
}

/* Output scales of the OCP: the largest |y| along the starting simulation, evaluated
 * through the OCP itself (as railopt solve scales them). */
static void output_scales(setup *S)
{
  ro_ocp *o = S->o;
  const ro_traj *t = &S->sim.traj;
  double y[128];
  for (ro_int k = 0; k < o->ny; k++) o->y_scale[k] = 0.0;
  for (ro_int i = 0; i < t->n && o->ny <= 128; i++) {
    if (o->eval(o->data, t->s[i], 1, t->x + i * t->nx, NULL, S->z, S->work, y, NULL, NULL,
                NULL, NULL, NULL, NULL))
      continue;
    for (ro_int k = 0; k < o->ny; k++) o->y_scale[k] = fmax(o->y_scale[k], fabs(y[k]));
  }
  for (ro_int k = 0; k < o->ny; k++)
    if (!(o->y_scale[k] > 0)) o->y_scale[k] = 1.0;
}

static ro_status build(setup *S, const char *file, ro_error *err)
{
  ro_status st = ro_problem_load(file, &S->p, err);
  if (st == RO_OK) st = ro_model_create(S->p.model, S->p.vehicle_file[0] ? S->p.vehicle_file : NULL,
                                        S->p.v, &S->m, err);
  if (st != RO_OK) return st;
  S->route = S->p.route;
  if ((st = start_curve(S, err)) != RO_OK) return st;
  T.inner = S->m;
  if ((st = ro_model_hdiff_create(S->m, &T.hd, err)) != RO_OK) return st;
  S->W = *S->m;
  S->W.eval = timed_eval, S->W.hess = timed_hess, S->W.data = &T, S->W.destroy = NULL;
  S->W.pat_hess = ro_model_hdiff_pattern(T.hd);
  ro_sim_settings ss = S->p.sim;
  ss.ds_out = fmin(ss.ds_out > 0 ? ss.ds_out : 0.1, 0.25 * S->p.mesh.h_min);
  if ((st = ro_sim_run(S->m, &S->route, &ss, &S->sim, err)) != RO_OK) return st;
  /* --kkt: the model itself, with its own second-order callback, as railopt solve runs it */
  const ro_model *m = S->own_model ? S->m : &S->W;
  if ((st = ro_design_ocp_create(&S->route, m, S->bc, &S->o, err)) != RO_OK) return st;
  S->work = malloc(sizeof(double) * 4096);
  output_scales(S);
  ro_int obj = ro_ocp_output_index(S->o, S->p.objective.output);
  return ro_colloc_create(S->o, &S->p.mesh, S->p.objective.kind, obj, &S->c, err);
}

static ro_status point(setup *S, ro_error *err)
{
  const ro_nlp *nlp = ro_colloc_nlp(S->c);
  S->v = malloc(sizeof(double) * (size_t)nlp->n);
  S->lam = malloc(sizeof(double) * (size_t)nlp->m);
  S->val = malloc(sizeof(double) * (size_t)(nlp->nnz_hess + nlp->nnz_jac));
  if (!S->v || !S->lam || !S->val) return RO_ERR_NOMEM;
  unsigned long long r = 12345;
  for (ro_int i = 0; i < nlp->m; i++) {
    r = r * 6364136223846793005ull + 1442695040888963407ull;
    S->lam[i] = 2.0 * (double)(r >> 11) / 9007199254740992.0 - 1.0;
  }
  const ro_traj *t = &S->sim.traj;
  return ro_colloc_guess(S->c, S->z, t->n, t->s, t->x, NULL, S->v, err);
}

/* One timed NLP Hessian evaluation (the Jacobian evaluated before, as Ipopt does). */
static double hess_once(setup *S)
{
  const ro_nlp *nlp = ro_colloc_nlp(S->c);
  nlp->eval_jac(nlp->data, S->v, 1, S->val);
  T.on = 1;
  double t0 = now();
  int r = nlp->eval_hess(nlp->data, S->v, 0, 1.0, S->lam, 1, S->val);
  double t = now() - t0;
  T.on = 0;
  return r ? NAN : t;
}

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *a, int n)
{
  qsort(a, (size_t)n, sizeof *a, cmp);
  return a[n / 2];
}

/* Time of one model evaluation with every Jacobian at a point of the trajectory. */
static double eval_unit(setup *S)
{
  const ro_model *m = S->m;
  const ro_traj *t = &S->sim.traj;
  double g[RO_MODEL_MAX_POS * RO_GS_N] = {0}, *w = S->work;
  ro_int n = 400, i = t->n / 2;
  double t0 = now();
  for (ro_int k = 0; k < n; k++)
    m->eval(m->data, t->s[i], t->x + i * t->nx, g, w, w + m->nx, w + 64, w + 64 + m->nx * m->nx,
            w + 1024, w + 1024 + m->ny * m->nx);
  return (now() - t0) / (double)n;
}

typedef struct split {
  double total, model_hess, model_eval;
  long n_hess, n_eval;
} split;

/* One NLP Hessian with method how, split into the model's Hessian calls and
 * evaluations. */
static split time_mode(setup *S, ro_colloc_hessian how, ro_error *err)
{
  split sp = {NAN, 0, 0, 0, 0};
  if (ro_colloc_set_hessian(S->c, how, err) != RO_OK) return sp;
  T.t_eval = T.t_hess = 0.0, T.n_eval = T.n_hess = 0;
  sp.total = hess_once(S);
  sp.model_hess = T.t_hess, sp.model_eval = T.t_eval;
  sp.n_hess = T.n_hess, sp.n_eval = T.n_eval;
  return sp;
}

/* Medians of reps splits, field by field. */
static split median_split(split *a, int reps)
{
  double t[3][64];
  for (int k = 0; k < reps; k++)
    t[0][k] = a[k].total, t[1][k] = a[k].model_hess, t[2][k] = a[k].model_eval;
  split m = a[0];
  m.total = median(t[0], reps), m.model_hess = median(t[1], reps), m.model_eval = median(t[2], reps);
  return m;
}

static void report(setup *S, const split *d, const split *e, double unit)
{
  ro_colloc_sizes sz;
  ro_colloc_get_sizes(S->c, &sz);
  double np = (double)sz.npoints, plumb = e->total - e->model_hess - e->model_eval;
  printf("%s: %d evaluation points, %d Hessian nonzeros, one wagon2 evaluation with "
         "Jacobians %.2f us\n\n", S->p.name, sz.npoints, sz.nnz_hess, 1e6 * unit);
  printf("| Hessian | ms per NLP Hessian | model evaluations | model Hessian calls | in model "
         "Hessian ms | in model evaluations ms | plumbing ms | plumbing us per point | "
         "plumbing per point, model evaluations |\n");
  printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  printf("| differences | %.1f | %ld | 0 | - | %.1f | %.1f | %.2f | %.2f |\n", 1e3 * d->total,
         d->n_eval, 1e3 * d->model_eval, 1e3 * (d->total - d->model_eval),
         1e6 * (d->total - d->model_eval) / np, (d->total - d->model_eval) / np / unit);
  printf("| exact path (model by ro_model_hess_diff) | %.1f | %ld | %ld | %.1f | %.1f | %.1f | "
         "%.2f | %.2f |\n", 1e3 * e->total, e->n_eval, e->n_hess, 1e3 * e->model_hess,
         1e3 * e->model_eval, 1e3 * plumb, 1e6 * plumb / np, plumb / np / unit);
  printf("\nratio exact path / differences: %.2f; exact path without the model's Hessian "
         "calls / differences: %.3f\n", e->total / d->total, (e->total - e->model_hess) / d->total);
}

static void solve(setup *S, ro_colloc_hessian how, const char *label)
{
  ro_error err;
  const ro_nlp *nlp = ro_colloc_nlp(S->c);
  double *v = malloc(sizeof(double) * (size_t)nlp->n);
  ro_solve_info info;
  ro_colloc_check chk;
  memset(&info, 0, sizeof info);
  if (!v || ro_colloc_set_hessian(S->c, how, &err) != RO_OK) return;
  memcpy(v, S->v, sizeof(double) * (size_t)nlp->n);
  ro_solver_settings set = S->p.solver;
  set.progress = 0;
  if (ro_solver_solve(nlp, &set, v, NULL, NULL, NULL, NULL, NULL, &info, &err) == RO_OK &&
      ro_colloc_verify(S->c, v, &chk, &err) == RO_OK)
    printf("| %s | %s | %d | %.12f | %.2f | %.2f |\n", label, ro_solve_status_name(info.status),
           info.iterations, chk.objective, info.t_total, info.t_hess);
  ro_solve_info_clear(&info);
  free(v);
}

/* Solve the NLP (its default Hessian), then time the KKT layouts at its optimum. */
static int kkt_at_optimum(setup *S, int reps)
{
  ro_error err;
  const ro_nlp *nlp = ro_colloc_nlp(S->c);
  ro_int n = nlp->n, m = nlp->m;
  double *w = malloc(sizeof(double) * (size_t)(3 * n + m));
  ro_solve_info info;
  memset(&info, 0, sizeof info);
  if (!w) return 1;
  memcpy(w, S->v, sizeof(double) * (size_t)n);
  ro_solver_settings set = S->p.solver;
  set.progress = 0;
  bench_kkt_point P = {w, w + 3 * n, w + n, w + 2 * n, 1.0};
  int bad = ro_solver_solve(nlp, &set, w, w + 3 * n, w + n, w + 2 * n, NULL, NULL, &info, &err) != RO_OK;
  if (!bad) {
    printf("%s: NLP %s in %d iterations\n", S->p.name, ro_solve_status_name(info.status),
           info.iterations);
    P.obj_scaling = info.obj_scaling;
    bad = bench_kkt_layouts(S->c, S->o->np, &P, reps);
  }
  ro_solve_info_clear(&info);
  free(w);
  return bad;
}

int main(int argc, char **argv)
{
  const char *file = "problems/zboinski2021/case02.ini";
  int reps = 5, do_solve = 0, do_kkt = 0;
  for (int k = 1; k < argc; k++) {
    if (strcmp(argv[k], "--reps") == 0 && k + 1 < argc) reps = atoi(argv[++k]);
    else if (strcmp(argv[k], "--solve") == 0) do_solve = 1;
    else if (strcmp(argv[k], "--kkt") == 0) do_kkt = 1;
    else file = argv[k];
  }
  if (reps < 1 || reps > 64) reps = 5;
  static setup S;
  ro_error err;
  S.own_model = do_kkt;
  if (build(&S, file, &err) != RO_OK || point(&S, &err) != RO_OK) return fail(&err);
  if (do_kkt) return kkt_at_optimum(&S, reps);
  double unit = eval_unit(&S);
  split a[64], b[64];
  for (int k = 0; k < reps; k++) { /* alternate, so that load changes hit both */
    a[k] = time_mode(&S, RO_COLLOC_HESS_CENTRAL, &err);
    b[k] = time_mode(&S, RO_COLLOC_HESS_OCP, &err);
  }
  split d = median_split(a, reps), e = median_split(b, reps);
  report(&S, &d, &e, unit);
  if (do_solve) {
    printf("\n| Hessian | status | iterations | objective | wall s | of which Hessian s |\n");
    printf("| --- | --- | --- | --- | --- | --- |\n");
    solve(&S, RO_COLLOC_HESS_CENTRAL, "differences");
    solve(&S, RO_COLLOC_HESS_OCP, "exact path (model by ro_model_hess_diff)");
  }
  return 0;
}
