/* Accuracy and cost of the sensitivity gradient (docs/shooting.md sections 2-3):
 *   bench_sens [--gram] [CASE.ini]        (default: the seed's case 2)
 * First the conditioning of the parameters: the eigenvalues of the Gram matrix
 * G = int_0^1 phi_k phi_l dx of the curvature shapes phi_k = sum_q N_qk q(q-1) x^(q-2)
 * of the null-space directions (in z, |dz| = 1 can change f = R k by sqrt(lambda_min)
 * or sqrt(lambda_max) in L2(0, 1); in the optimizers' w all directions are alike,
 * docs/shooting.md section 4); --gram stops there.
 * At three curves of the problem (its starting curve, the mix 0.5 start + 0.5 parabola,
 * the collocation optimum) it computes the reference gradient dJ/dz (sensitivities in
 * the error test, rtol 1e-11) and checks it against one-sided differences of the plain
 * simulation (ro_sim_run, rtol 1e-11) with steps 1e-4, 1e-5 and 1e-6: where QF1 is
 * smooth forward and backward differences agree to O(h); where it has a kink they
 * differ by a constant.  Then, for rtol 1e-6, 1e-8 and 1e-10 and the sensitivities
 * outside and inside the error test, the gradient's error max_k |g_k - g_ref,k| /
 * max_k |g_ref,k|, the value's relative error against the value at rtol 1e-11, the
 * steps and the wall time of one run, and the wall time of a run without the gradient. */
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_matrix.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "railopt/bc.h"
#include "railopt/model.h"
#include "railopt/pipeline.h"
#include "railopt/problem.h"
#include "railopt/sim.h"
#include "railopt/sim_sens.h"

#define RTOL_REF 1e-11

typedef struct bench {
  const ro_problem *p;
  ro_model *m;
  ro_bc *bc;
  ro_route r;  /* the starting curve's route; coefficients replaced */
  ro_int out;
} bench;

/* One sensitivity run at rtol, errcon; 0 on success. */
static int sens_run(const bench *b, const double *A, double rtol, int errcon, int grad,
                    ro_sim_sens_result *res)
{
  ro_sim_settings s = b->p->sim;
  s.rtol = rtol, s.ds_out = 0;
  ro_sim_sens_spec sp = ro_sim_sens_spec_default(b->m);
  sp.out = b->out, sp.np = b->bc->nfree, sp.T = b->bc->N, sp.errcon = errcon;
  sp.square = b->p->objective.kind == RO_OBJ_MEAN_SQUARE;
  ro_sim_sens *S = NULL;
  ro_error err;
  if (ro_sim_sens_create(b->m, &b->r, &s, &sp, &S, &err) != RO_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  int rc = ro_sim_sens_run(S, A, grad, res, &err) != RO_OK || !res->ok;
  if (rc) fprintf(stderr, "sensitivity run failed: %s\n", res->message);
  ro_sim_sens_free(S);
  return rc;
}

/* The objective by the plain simulation at z. */
static double plain_J(const bench *b, const double *z)
{
  ro_route r = b->r;
  ro_bc_coeffs(b->bc, z, r.curve.A);
  ro_sim_settings s = b->p->sim;
  s.rtol = RTOL_REF, s.ds_out = 0;
  ro_sim_result res;
  ro_error err;
  if (ro_sim_run(b->m, &r, &s, &res, &err) != RO_OK || !res.ok) return NAN;
  double J = ro_sim_objective(&res, &b->p->objective);
  ro_sim_result_clear(&res);
  return J;
}

static double rel_err(const double *g, const double *ref, ro_int n)
{
  double e = 0, s = 0;
  for (ro_int k = 0; k < n; k++) e = fmax(e, fabs(g[k] - ref[k])), s = fmax(s, fabs(ref[k]));
  return e / s;
}

/* Forward and backward differences of the plain simulation against g_ref. */
static void differences(const bench *b, const char *name, const double *z,
                        const ro_sim_sens_result *ref)
{
  static const double hs[3] = {1e-4, 1e-5, 1e-6};
  double J0 = plain_J(b, z), gmax = 0;
  ro_int nz = b->bc->nfree;
  for (ro_int k = 0; k < nz; k++) gmax = fmax(gmax, fabs(ref->grad[k]));
  for (ro_int k = 0; k < nz; k++)
    for (int i = 0; i < 3; i++) {
      double zz[RO_MAX_COEF];
      memcpy(zz, z, sizeof zz);
      zz[k] = z[k] + hs[i];
      double fw = (plain_J(b, zz) - J0) / hs[i];
      zz[k] = z[k] - hs[i];
      double bw = (J0 - plain_J(b, zz)) / hs[i];
      printf("| %s | z_%d | %.0e | %+.8e | %+.8e | %+.8e | %.2e | %.2e |\n", name, (int)k, hs[i],
             ref->grad[k], fw, bw, fabs(fw - bw) / gmax,
             fabs(0.5 * (fw + bw) - ref->grad[k]) / gmax);
    }
}

static void accuracy(const bench *b, const char *name, const double *A,
                     const ro_sim_sens_result *ref)
{
  static const double rt[3] = {1e-6, 1e-8, 1e-10};
  for (int t = 0; t < 3; t++) {
    ro_sim_sens_result v, g[2];
    if (sens_run(b, A, rt[t], 0, 0, &v)) return;
    for (int e = 0; e < 2; e++)
      if (sens_run(b, A, rt[t], e, 1, &g[e])) return;
    for (int e = 0; e < 2; e++)
      printf("| %s | %.0e | %s | %.2e | %.2e | %ld | %.3f | %.3f | %.2f |\n", name, rt[t],
             e ? "inside" : "outside", rel_err(g[e].grad, ref->grad, b->bc->nfree),
             fabs(g[e].value / ref->value - 1), g[e].steps, g[e].wall_s, v.wall_s,
             g[e].wall_s / v.wall_s);
  }
}

/* Eigenvalues of the Gram matrix of the curvature shapes (shoot_metric.c computes the
 * same matrix for its metric). */
static void gram(const ro_bc *bc)
{
  ro_int p = bc->ncoef, nz = bc->nfree;
  gsl_matrix *G = gsl_matrix_alloc((size_t)nz, (size_t)nz);
  gsl_vector *ev = gsl_vector_alloc((size_t)nz);
  gsl_eigen_symm_workspace *w = gsl_eigen_symm_alloc((size_t)nz);
  if (!G || !ev || !w) return;
  for (ro_int k = 0; k < nz; k++)
    for (ro_int l = 0; l < nz; l++) {
      double s = 0.0;
      for (ro_int i = 0; i < p; i++)
        for (ro_int j = 0; j < p; j++) {
          double qi = i + 3.0, qj = j + 3.0;
          s += bc->N[i + p * k] * bc->N[j + p * l] * qi * (qi - 1) * qj * (qj - 1) / (qi + qj - 3);
        }
      gsl_matrix_set(G, (size_t)k, (size_t)l, s);
    }
  gsl_eigen_symm(G, ev, w);
  double lo = gsl_vector_min(ev), hi = gsl_vector_max(ev);
  printf("degree %d, %d free parameters: eigenvalues of the Gram matrix from %.3e to %.3e, "
         "condition %.3e\n\n", bc->degree, (int)nz, lo, hi, hi / lo);
  gsl_eigen_symm_free(w);
  gsl_vector_free(ev);
  gsl_matrix_free(G);
}

/* The reference gradient at A; 0 on success. */
static int reference(const bench *b, const double *A, ro_sim_sens_result *ref)
{
  return sens_run(b, A, RTOL_REF, 1, 1, ref);
}

/* The three curves: start, mix with the parabola, collocation optimum. */
static int curves(const ro_problem *p, const bench *b, double A[3][RO_MAX_COEF])
{
  ro_curve par;
  ro_error err;
  ro_design_result d;
  ro_int n = b->r.curve.ncoef;
  if (ro_curve_parabola(p->route.curve.degree, &par, &err) != RO_OK) return 1;
  double z[RO_MAX_COEF];
  ro_bc_project(b->bc, b->r.curve.A, z);
  ro_bc_coeffs(b->bc, z, A[0]);
  for (ro_int i = 0; i < n; i++) A[1][i] = 0.5 * (A[0][i] + par.A[i]);
  ro_bc_project(b->bc, A[1], z);
  ro_bc_coeffs(b->bc, z, A[1]);
  ro_problem q = *p;
  q.solver.progress = 0;
  if (ro_design_solve(&q, NULL, NULL, NULL, &d, &err) != RO_OK) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  memcpy(A[2], d.A, sizeof(double) * (size_t)n);
  ro_design_result_clear(&d);
  return 0;
}

static int setup(const ro_problem *p, bench *b)
{
  ro_error err;
  b->p = p;
  b->r = p->route;
  int n = p->route.curve.degree;
  if (p->initial == RO_INIT_STANDARD && ro_curve_standard(n, &b->r.curve, &err) != RO_OK) return 1;
  if (p->initial == RO_INIT_PARABOLA && ro_curve_parabola(n, &b->r.curve, &err) != RO_OK) return 1;
  if (ro_model_create(p->model, p->vehicle_file[0] ? p->vehicle_file : NULL, p->v, &b->m, &err) ||
      ro_bc_setup(p->bc, p->nbc, n, p->route.R, p->route.l0, &b->bc, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  b->out = ro_model_output_index(b->m, p->objective.output);
  return b->out < 0;
}

int main(int argc, char **argv)
{
  static ro_problem p;
  ro_error err;
  const char *file = "problems/zboinski2021/case02.ini";
  int only_gram = 0;
  for (int k = 1; k < argc; k++) {
    if (strcmp(argv[k], "--gram") == 0) only_gram = 1;
    else file = argv[k];
  }
  if (ro_problem_load(file, &p, &err) != RO_OK) return fprintf(stderr, "%s\n", err.msg), 1;
  bench b;
  memset(&b, 0, sizeof b);
  double A[3][RO_MAX_COEF];
  if (setup(&p, &b)) return 1;
  printf("%s: ", p.name);
  gram(b.bc);
  if (only_gram || curves(&p, &b, A)) {
    ro_bc_free(b.bc);
    ro_model_free(b.m);
    return !only_gram;
  }
  static const char *const names[3] = {"start", "mix 0.5", "collocation optimum"};
  printf("reference dJ/dz by sensitivities in the error test at rtol %g; one-sided "
         "differences of ro_sim_run at rtol %g\n\n", RTOL_REF, RTOL_REF);
  printf("| curve | parameter | h | sensitivity | forward | backward | |fw - bw| / max|g| | "
         "|(fw + bw)/2 - g| / max|g| |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n");
  ro_sim_sens_result ref[3];
  for (int k = 0; k < 3; k++) {
    double z[RO_MAX_COEF];
    if (reference(&b, A[k], &ref[k])) return 1;
    ro_bc_project(b.bc, A[k], z);
    differences(&b, names[k], z, &ref[k]);
  }
  printf("\n| curve | rtol | sensitivities in the error test | gradient error | value error | "
         "steps | wall s (gradient) | wall s (value only) | cost ratio |\n"
         "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (int k = 0; k < 3; k++) accuracy(&b, names[k], A[k], &ref[k]);
  ro_bc_free(b.bc);
  ro_model_free(b.m);
  return 0;
}
