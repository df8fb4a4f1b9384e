/* Polynomials on [0, 1] in monomial form and the exact integral of their magnitude
 * (docs/collocation.md section 5.2): the objective (1/L) int |y| ds at the scheme's
 * order integrates |p| of each interval's interpolating polynomial between its real
 * roots.  p(t) = sum_d a[d] t^d with n coefficients (degree n - 1). */
#ifndef RAILOPT_POLYABS_H
#define RAILOPT_POLYABS_H

/* Largest number of interpolation nodes (coefficients) of one polynomial. */
#define RO_POLY_MAXN 12

/* An end value of p below this fraction of the largest node value is a root there. */
#define RO_POLY_END_ROOT 1e-10

/* Monomial coefficients of the Lagrange basis on the distinct nodes c[n]:
 * l_j(t) = sum_d M[j * n + d] t^d, l_j(c_i) = delta_ij. */
void ro_poly_lagrange(const double *c, int n, double *M);

/* p(t). */
double ro_poly_eval(const double *a, int n, double t);

/* Integral of p over [u, v]. */
double ro_poly_integral(const double *a, int n, double u, double v);

/* The points in (0, 1) where p changes sign, ascending, to rounding (bisection on the
 * pieces where p is monotone, found recursively from p'); returns how many (< n). */
int ro_poly_sign_roots(const double *a, int n, double *r);

/* A(y) = int_0^1 |p(t)| dt with p = sum_j y_j l_j (M from ro_poly_lagrange).  When
 * grad is not NULL, grad[n] = dA/dy_j = int sign(p) l_j; when H is not NULL, the n x n
 * Hessian (symmetric, both triangles) sum over the sign changes r of
 * 2 l(r) l(r)^T / |p'(r)|.  A is C1 in y; H is its second derivative wherever the
 * number of sign changes is locally constant.  Where p vanishes at an end of [0, 1] to
 * rounding (|p| <= RO_POLY_END_ROOT max |y_j|, e.g. an output that is structurally 0 at
 * a breakpoint), A has one-sided second derivatives; H then holds their mean (the root
 * term with weight 1 instead of 2). */
double ro_poly_abs_integral(const double *M, int n, const double *y, double *grad,
                            double *H);

/* The same for the Huber function phi(p) = p^2 / (2 delta) + delta / 2 for |p| <= delta,
 * |p| otherwise (docs/collocation.md section 5.3): C1 in p, so its integral is C2 in y
 * with the Hessian int_{|p| <= delta} l l^T / delta, continuous in y; it exceeds
 * int |p| by at most delta / 2, by about delta^2 / (3 |p'|) per sign change.
 * delta <= 0: ro_poly_abs_integral.  n <= RO_POLY_MAXN / 2 + 1. */
double ro_poly_huber_integral(const double *M, int n, const double *y, double delta,
                              double *grad, double *H);

#endif
