/* bench_vehicle: cost of one evaluation of the vehicle models (wagon2 and the
 * element-based wagon2c, coach4-soft-cone, coach4-stiff-cone, coach4-soft) at a generic
 * state on a canted transition, f only, f + df/dx, f + y + all four Jacobians, the
 * Hessian callback and the dyds callback (f, y and dy/ds in one tangent pass), with
 * ratios to wagon2 measured in the same run; then the CVODES simulation of case 2
 * (problems/zboinski2021/case02.ini, the vehicle replaced) for each vehicle.
 * Times are process CPU times, best of 5 rounds; the load average is printed with them
 * (the machine's cores are shared: compare ratios, and counts from callgrind).
 *
 * Usage (from the source root):
 *   build/bench/bench_vehicle                        the table and the simulations
 *   build/bench/bench_vehicle count VEHICLE WHAT N   N evaluations of one kind only
 *     VEHICLE: wagon2, wagon2c, coach4-soft-cone, coach4-stiff-cone, coach4-soft (the
 *     profile contact), coach4-stiff; WHAT: f, fx, all, hess, dyds
 *     (dyds: the optional callback of model.h, along f; wagon2 has none)
 *   build/bench/bench_vehicle sim VEHICLE [nodyds]   one simulation of case 2 (its
 *     evaluations by kind, e.g. for callgrind; nodyds: the model's dyds callback
 *     removed, dy/ds by the Jacobians' chain rule)
 *
 * Instructions per evaluation (deterministic, unlike times): run the count mode under
 * callgrind with N evaluations and with 0, subtract the totals and divide by N:
 *   valgrind --tool=callgrind --callgrind-out-file=/dev/null \
 *     build/bench/bench_vehicle count wagon2c all 2000   2>&1 | grep Collected
 *   (the same with 0), or bench/callgrind_vehicle.sh [N] for every vehicle and kind.
 * docs/vehicle-model.md section 14 quotes both outputs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "railopt/geometry.h"
#include "railopt/model.h"
#include "railopt/problem.h"
#include "railopt/sim.h"
#include "railopt/vehicle.h"

#define NVEH 5
#define NKIND 5
#define MAXV 512
static const char *const veh_name[NVEH] = {"wagon2", "wagon2c", "coach4-soft-cone",
                                           "coach4-stiff-cone", "coach4-soft"};
static const char *const kind_name[NKIND] = {"f", "fx", "all", "hess", "dyds"};
static const char *const kind_label[NKIND] = {"f only", "f + df/dx", "f, y, all Jacobians",
                                              "Hessian", "f, y, dy/ds (dyds)"};
static const char *const problem_file = "problems/zboinski2021/case02.ini";

/* A model and its evaluation point, weights and buffers. */
typedef struct bench {
  ro_model *m;
  double x[MAXV], g[MAXV], dg[MAXV], f[MAXV], y[MAXV], yd[MAXV], wf[MAXV], wy[MAXV];
  double *fx, *fg, *yx, *yg, *H;
} bench;

static double cpu_now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void print_load(const char *when)
{
  double l[3] = {0, 0, 0};
  FILE *f = fopen("/proc/loadavg", "r");
  if (f && fscanf(f, "%lf %lf %lf", &l[0], &l[1], &l[2]) != 3) l[0] = l[1] = l[2] = NAN;
  if (f) fclose(f);
  printf("load average %s: %.2f %.2f %.2f\n", when, l[0], l[1], l[2]);
}

static ro_status create(const char *name, double v, ro_model **m, ro_error *err)
{
  char path[256];
  if (strcmp(name, "wagon2") == 0) return ro_model_create("wagon2", NULL, v, m, err);
  snprintf(path, sizeof path, "problems/vehicles/%s.ini", name);
  return ro_model_create("vehicle", path, v, m, err);
}

/* Samples of a canted transition of R 600 m, H 150 mm at 60 % of its length: curvature,
 * cant and their rates all nonzero (a local cubic at every position); their
 * s-derivatives into dg. */
static void transition_point(const ro_model *m, double *g, double *dg)
{
  const double L = 142.0, k = 0.6 / 600.0, dk = 1.0 / (600.0 * L), ph = 0.06, dph = 0.1 / L;
  for (int j = 0; j < m->npos; j++) {
    double o = m->offsets[j], *q = g + j * RO_GS_N, *d = dg + j * RO_GS_N;
    q[RO_GS_K] = k + o * dk, q[RO_GS_DK] = dk, q[RO_GS_DDK] = 0.0;
    q[RO_GS_PSI] = 0.02 + o * k + o * o * dk / 2;
    q[RO_GS_Y] = 0.5 + o * 0.02 + o * o * k / 2 + o * o * o * dk / 6;
    q[RO_GS_PHI] = ph + o * dph, q[RO_GS_DPHI] = dph, q[RO_GS_DDPHI] = 0.0;
    d[RO_GS_K] = dk, d[RO_GS_DK] = d[RO_GS_DDK] = 0.0;
    d[RO_GS_PSI] = q[RO_GS_K], d[RO_GS_Y] = q[RO_GS_PSI];
    d[RO_GS_PHI] = dph, d[RO_GS_DPHI] = d[RO_GS_DDPHI] = 0.0;
  }
}

/* A physical state: the quasi-static equilibrium at the samples, perturbed by 5 % of
 * every state's scale (signs and sizes from a fixed sequence). */
static void state_point(bench *b)
{
  const ro_model *m = b->m;
  ro_error err;
  memset(b->x, 0, sizeof b->x);
  if (ro_model_equilibrium(m, 0.0, b->g, b->x, 1e-12, 50, &err) != RO_OK)
    memset(b->x, 0, sizeof b->x);
  for (int i = 0; i < m->nx; i++) {
    double r = 0.5 + 0.5 * fabs(sin(1.0 + 7.3 * i));
    b->x[i] += 0.05 * m->state_scale[i] * r * (i % 3 ? 1.0 : -1.0);
  }
  for (int i = 0; i < m->nx; i++) b->wf[i] = cos(0.7 * i) / m->state_scale[i];
  for (int i = 0; i < m->ny; i++) b->wy[i] = 0.3 + 0.7 * fabs(cos(1.3 * i));
}

static int setup(bench *b, const char *name, ro_error *err)
{
  memset(b, 0, sizeof *b);
  if (create(name, 24.26, &b->m, err) != RO_OK) return 1;
  const ro_model *m = b->m;
  size_t nx = (size_t)m->nx, ny = (size_t)m->ny, ng = (size_t)m->ng;
  b->fx = malloc(sizeof(double) * nx * nx), b->fg = malloc(sizeof(double) * nx * ng);
  b->yx = malloc(sizeof(double) * ny * nx), b->yg = malloc(sizeof(double) * ny * ng);
  b->H = malloc(sizeof(double) * (size_t)(m->pat_hess ? m->pat_hess->p[nx + ng] : 1));
  if (!b->fx || !b->fg || !b->yx || !b->yg || !b->H || nx + ng > MAXV || ny > MAXV) return 1;
  transition_point(m, b->g, b->dg);
  state_point(b);
  return 0;
}

static void teardown(bench *b)
{
  free(b->fx), free(b->fg), free(b->yx), free(b->yg), free(b->H);
  ro_model_free(b->m);
}

/* One evaluation of the given kind; the model's return code. */
static int eval_one(bench *b, int kind)
{
  ro_model *m = b->m;
  if (kind == 0) return m->eval(m->data, 0, b->x, b->g, b->f, NULL, NULL, NULL, NULL, NULL);
  if (kind == 1) return m->eval(m->data, 0, b->x, b->g, b->f, NULL, b->fx, NULL, NULL, NULL);
  if (kind == 2) return m->eval(m->data, 0, b->x, b->g, b->f, b->y, b->fx, b->fg, b->yx, b->yg);
  if (kind == 4)  /* along f; NULL: the model has no dyds callback (wagon2) */
    return m->dyds ? m->dyds(m->data, 0, b->x, b->g, b->dg, NULL, b->f, b->y, b->yd) : -1;
  return m->hess(m->data, 0, b->x, b->g, b->wf, b->wy, b->H);
}

/* n evaluations; nonzero if one failed. */
static int run_n(bench *b, int kind, long n)
{
  for (long k = 0; k < n; k++) {
    b->x[0] += 1e-15 * b->m->state_scale[0];  /* a new point each time */
    if (eval_one(b, kind)) return 1;
  }
  return 0;
}

/* CPU time per evaluation, best of 5 rounds of about 50 ms each; NaN on failure. */
static double time_kind(bench *b, int kind)
{
  long n = 1;
  double t = 0.0, best = HUGE_VAL;
  while (t < 0.05 && n < (1L << 26)) {
    double t0 = cpu_now();
    if (run_n(b, kind, n)) return NAN;
    t = cpu_now() - t0;
    if (t < 0.05) n *= 2;
  }
  for (int r = 0; r < 5; r++) {
    double t0 = cpu_now();
    if (run_n(b, kind, n)) return NAN;
    best = fmin(best, (cpu_now() - t0) / (double)n);
  }
  return best;
}

static void eval_table(void)
{
  static bench b[NVEH];
  double t[NVEH][NKIND];
  ro_error err;
  for (int v = 0; v < NVEH; v++) {
    if (setup(&b[v], veh_name[v], &err)) {
      printf("%s: setup failed: %s\n", veh_name[v], err.msg);
      exit(1);
    }
    for (int k = 0; k < NKIND; k++) t[v][k] = time_kind(&b[v], k);
  }
  printf("\nevaluation CPU time per call, us (ratio to wagon2; the dyds row: to the same "
         "vehicle's all-Jacobians call, wagon2 has no dyds); best of 5 rounds\n");
  printf("| %-20s |", "kind");
  for (int v = 0; v < NVEH; v++) printf(" %-19s |", veh_name[v]);
  printf("\n| --- |%s\n", " --- | --- | --- | --- | --- |");
  for (int k = 0; k < NKIND; k++) {
    printf("| %-20s |", kind_label[k]);
    for (int v = 0; v < NVEH; v++)
      printf(" %8.2f (%6.2fx)   |", 1e6 * t[v][k], t[v][k] / (k == 4 ? t[v][2] : t[0][k]));
    printf("\n");
  }
  printf("| %-20s |", "states, Hessian nnz");
  for (int v = 0; v < NVEH; v++)
    printf(" nx %2d, nnz %5d     |", b[v].m->nx, b[v].m->pat_hess->p[b[v].m->nx + b[v].m->ng]);
  printf("\n");
  for (int v = 0; v < NVEH; v++) teardown(&b[v]);
}

/* The model's evaluation callback, counting the calls by what they ask for. */
static ro_model_eval_fn counted_eval;
static long eval_calls[3]; /* f or y only; with the output Jacobians; with df/dx only */
static int counting_eval(void *d, double s, const double *x, const double *g, double *f,
                         double *y, double *fx, double *fg, double *yx, double *yg)
{
  eval_calls[yx || yg ? 1 : fx ? 2 : 0]++;
  return counted_eval(d, s, x, g, f, y, fx, fg, yx, yg);
}

/* The model's dyds callback, counting its calls by whether f was given. */
static ro_model_dyds_fn counted_dyds;
static long dyds_calls[2]; /* f computed by the callback; f given */
static int counting_dyds(void *d, double s, const double *x, const double *g, const double *dg,
                         const double *xd, double *f, double *y, double *yd)
{
  dyds_calls[xd != NULL]++;
  return counted_dyds(d, s, x, g, dg, xd, f, y, yd);
}

/* `sim VEHICLE [nodyds]`: one simulation of case 2, the evaluations counted by kind
 * (nodyds: without the model's dyds callback, as for a model that has none). */
static int sim_mode(const char *name, int nodyds)
{
  ro_problem p;
  ro_error err;
  ro_model *m = NULL;
  ro_sim_result r;
  if (ro_problem_load(problem_file, &p, &err) != RO_OK ||
      create(name, p.v, &m, &err) != RO_OK) {
    printf("%s\n", err.msg);
    return 1;
  }
  counted_eval = m->eval, m->eval = counting_eval;
  counted_dyds = nodyds ? NULL : m->dyds, m->dyds = counted_dyds ? counting_dyds : NULL;
  ro_status st = ro_sim_run(m, &p.route, &p.sim, &r, &err);
  printf("%s: %s, %ld steps; evaluations: %ld values only, %ld with the output Jacobians, "
         "%ld with df/dx\n", name, st == RO_OK && r.ok ? "ok" : "failed", r.steps,
         eval_calls[0], eval_calls[1], eval_calls[2]);
  printf("  dyds: %ld with f computed, %ld with f given\n", dyds_calls[0], dyds_calls[1]);
  printf("  qf1 %.15g, qf1_at %.15g, ms_ab %.15g, n_zero_ab %ld\n"
         "  max_abs_ab %.15g, max_abs_at %.15g, max_abs_jerk %.15g\n"
         "  max_abs_u %.15g, min_wheel_load %.15g, max_yq %.15g\n",
         r.qf1, r.qf1_at, r.ms_ab, (long)r.n_zero_ab, r.max_abs_ab, r.max_abs_at,
         r.max_abs_jerk, r.max_abs_u, r.min_wheel_load, r.max_yq);
  ro_sim_result_clear(&r);
  ro_model_free(m);
  return st == RO_OK && r.ok ? 0 : 1;
}

/* Case 2 with each vehicle: CPU and wall time (best of 3), steps, evaluations, QF1. */
static void sim_table(void)
{
  ro_problem p;
  ro_error err;
  if (ro_problem_load(problem_file, &p, &err) != RO_OK) {
    printf("%s\n", err.msg);
    exit(1);
  }
  printf("\nCVODES simulation of %s (rtol %g, ds_out %g m), the vehicle replaced; "
         "best of 3\n", problem_file, p.sim.rtol, p.sim.ds_out);
  printf("| vehicle | CPU s | wall s | ratio | steps | rhs | jac | QF1 m/s^2 |\n");
  printf("| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  double t0 = NAN;
  for (int v = 0; v < NVEH; v++) {
    ro_model *m = NULL;
    ro_sim_result r;
    double best = HUGE_VAL, wall = HUGE_VAL;
    if (create(veh_name[v], p.v, &m, &err) != RO_OK) {
      printf("%s: %s\n", veh_name[v], err.msg);
      continue;
    }
    for (int k = 0; k < 3; k++) {
      double c0 = cpu_now();
      if (ro_sim_run(m, &p.route, &p.sim, &r, &err) != RO_OK) break;
      best = fmin(best, cpu_now() - c0), wall = fmin(wall, r.wall_s);
      if (k < 2) ro_sim_result_clear(&r);
    }
    if (v == 0) t0 = best;
    printf("| %s | %.3f | %.3f | %.2f | %ld | %ld | %ld | %.12f%s |\n", veh_name[v], best,
           wall, best / t0, r.steps, r.nrhs, r.njac, r.qf1, r.ok ? "" : " (failed)");
    ro_sim_result_clear(&r);
    ro_model_free(m);
  }
}

/* `count VEHICLE WHAT N`: N evaluations only (for callgrind). */
static int count_mode(const char *name, const char *what, long n)
{
  static bench b;
  ro_error err;
  int kind = -1;
  for (int k = 0; k < NKIND; k++)
    if (strcmp(what, kind_name[k]) == 0) kind = k;
  if (kind < 0) {
    printf("WHAT: f, fx, all, hess or dyds (got '%s')\n", what);
    return 2;
  }
  if (setup(&b, name, &err)) {
    printf("%s: setup failed: %s\n", name, err.msg);
    return 1;
  }
  int rc = run_n(&b, kind, n);
  printf("%s %s: %ld evaluations%s\n", name, what, n, rc ? " (one failed)" : "");
  teardown(&b);
  return rc;
}

int main(int argc, char **argv)
{
  if (argc == 5 && strcmp(argv[1], "count") == 0)
    return count_mode(argv[2], argv[3], atol(argv[4]));
  if ((argc == 3 || (argc == 4 && strcmp(argv[3], "nodyds") == 0)) && strcmp(argv[1], "sim") == 0)
    return sim_mode(argv[2], argc == 4);
  if (argc != 1) {
    printf("usage: bench_vehicle | bench_vehicle count VEHICLE WHAT N | bench_vehicle sim "
           "VEHICLE [nodyds]\n");
    return 2;
  }
  print_load("at start");
  eval_table();
  sim_table();
  print_load("at end");
  return 0;
}
