/* The optimizers' variables: w with z = M w, M = L^-T, L L^T = the Gram matrix of the
 * curvature shapes of the null-space directions in L2(0, 1), so that |dw| is the L2
 * norm of the change of the normalised curvature f = R k (docs/shooting.md section 4).
 * The monomials x^(i-2) are nearly dependent on [0, 1]: in z, some unit directions
 * barely change the curve and quasi-Newton steps run away along them. */
#include "shoot_impl.h"

#include <math.h>
#include <string.h>

/* G_kl = int_0^1 f_k f_l dx with f_k = sum_i N_ik q(q-1) x^(q-2), q = i + 3
 * (seed eq. 4-7; docs/geometry.md). */
static void gram(const ro_bc *bc, double *G)
{
  ro_int p = bc->ncoef, nz = bc->nfree;
  for (ro_int k = 0; k < nz; k++)
    for (ro_int l = 0; l <= k; l++) {
      double s = 0.0;
      for (ro_int i = 0; i < p; i++)
        for (ro_int j = 0; j < p; j++) {
          double qi = (double)i + 3, qj = (double)j + 3;
          s += bc->N[i + p * k] * bc->N[j + p * l] * qi * (qi - 1) * qj * (qj - 1) /
               (qi + qj - 3.0);  /* int x^(qi-2) x^(qj-2) = 1/(qi+qj-3) */
        }
      G[k + nz * l] = G[l + nz * k] = s;
    }
}

/* Lower Cholesky factor in place (column-major); 1 if G is not positive definite. */
static int cholesky(double *G, ro_int n)
{
  for (ro_int j = 0; j < n; j++) {
    double d = G[j + n * j];
    for (ro_int k = 0; k < j; k++) d -= G[j + n * k] * G[j + n * k];
    if (!(d > 0)) return 1;
    d = sqrt(d);
    G[j + n * j] = d;
    for (ro_int i = j + 1; i < n; i++) {
      double s = G[i + n * j];
      for (ro_int k = 0; k < j; k++) s -= G[i + n * k] * G[j + n * k];
      G[i + n * j] = s / d;
    }
    for (ro_int i = 0; i < j; i++) G[i + n * j] = 0.0;
  }
  return 0;
}

/* M = L^-T by back substitution: L^T M = I, column by column. */
static void inv_transpose(const double *L, ro_int n, double *M)
{
  for (ro_int c = 0; c < n; c++)
    for (ro_int r = n - 1; r >= 0; r--) {
      double s = (r == c) ? 1.0 : 0.0;
      for (ro_int k = r + 1; k < n; k++) s -= L[k + n * r] * M[k + n * c];
      M[r + n * c] = s / L[r + n * r];
    }
}

int ro_shoot_metric(shoot_ctx *c)
{
  ro_int n = c->nz;
  gram(c->bc, c->L);
  if (cholesky(c->L, n)) return 1;
  inv_transpose(c->L, n, c->M);
  return 0;
}

void ro_shoot_z_of_w(const shoot_ctx *c, const double *w, double *z)
{
  for (ro_int r = 0; r < c->nz; r++) {
    double s = 0.0;
    for (ro_int k = 0; k < c->nz; k++) s += c->M[r + c->nz * k] * w[k];
    z[r] = s;
  }
}

void ro_shoot_w_of_z(const shoot_ctx *c, const double *z, double *w)
{
  for (ro_int r = 0; r < c->nz; r++) {  /* w = L^T z */
    double s = 0.0;
    for (ro_int k = r; k < c->nz; k++) s += c->L[k + c->nz * r] * z[k];
    w[r] = s;
  }
}

void ro_shoot_grad_w(const shoot_ctx *c, const double *gz, double *gw)
{
  for (ro_int r = 0; r < c->nz; r++) {  /* dJ/dw = M^T dJ/dz */
    double s = 0.0;
    for (ro_int k = 0; k < c->nz; k++) s += c->M[k + c->nz * r] * gz[k];
    gw[r] = s;
  }
}
