/* Tests of the route geometry (geometry.h): the families and their generated standard
 * curves, Psi and Y against adaptive quadrature, derivatives in s and in the
 * coefficients, the side convention, breakpoints, validation and the length rule. */
#include "testkit.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railopt/geometry.h"

/* ---- the curves every route test runs on ---- */

enum { NCURVE = 14 };
static ro_curve curves[NCURVE];
static const char *labels[NCURVE];

/* Table 3 of the seed, case 2 (9th degree), printed A_9 ... A_3. */
static const double seed_case2[7] = {-0.09942, 0.44678, -0.71504, 0.41706, 0.00002, 0.00638,
                                     0.09687};

static int setup_curves(void)
{
  int n = 0, bad = 0;
  bad |= ro_curve_init(&curves[n], RO_FAM_PARABOLA, 0, 0, NULL), labels[n++] = "parabola";
  bad |= ro_curve_init(&curves[n], RO_FAM_BLOSS, 0, 0, NULL), labels[n++] = "bloss";
  bad |= ro_curve_init(&curves[n], RO_FAM_COSINE, 0, 0, NULL), labels[n++] = "cosine";
  bad |= ro_curve_init(&curves[n], RO_FAM_SINE, 0, 0, NULL), labels[n++] = "sine";
  bad |= ro_curve_init(&curves[n], RO_FAM_HELMERT, 0, 0, NULL), labels[n++] = "helmert";
  bad |= ro_curve_init(&curves[n], RO_FAM_VIENNESE, 0, 1.5, NULL), labels[n++] = "viennese";
  bad |= ro_curve_init(&curves[n], RO_FAM_STANDARD, 5, 0, NULL), labels[n++] = "standard 5";
  bad |= ro_curve_init(&curves[n], RO_FAM_STANDARD, 9, 0, NULL), labels[n++] = "standard 9";
  bad |= ro_curve_init(&curves[n], RO_FAM_STANDARD, 11, 0, NULL), labels[n++] = "standard 11";
  bad |= ro_curve_standard(9, &curves[n], NULL), labels[n++] = "poly standard 9";
  bad |= ro_curve_standard(11, &curves[n], NULL), labels[n++] = "poly standard 11";
  bad |= ro_curve_parabola(11, &curves[n], NULL), labels[n++] = "poly parabola 11";
  bad |= ro_curve_parabola(9, &curves[n], NULL);
  for (int i = 0; i < 7; i++) curves[n].A[6 - i] = seed_case2[i];
  labels[n++] = "seed case 2";
  bad |= ro_curve_standard(15, &curves[n], NULL);
  tk_seed(15);
  for (int i = 0; i < 13; i++) curves[n].A[i] += tk_rand(-0.02, 0.02) / ((i + 3) * (i + 2));
  labels[n++] = "random 15";
  return bad != 0 || n != NCURVE;
}

static ro_route route_of(int i) { return ro_route_make(600.0, 0.15, 142.15, curves[i]); }

/* ---- standard curves ---- */

static void test_standard_eqs_9_10(void)
{
  /* seed eqs. 9 and 10, A_3 first */
  const double a9[7] = {0, 0, 0, 7.0 / 6.0, -2.0, 5.0 / 4.0, -5.0 / 18.0};
  const double a11[9] = {0, 0, 0, 0, 3.0, -15.0 / 2.0, 15.0 / 2.0, -7.0 / 2.0, 7.0 / 11.0};
  ro_curve c9, c11;
  CU_ASSERT_EQUAL_FATAL(ro_curve_standard(9, &c9, NULL), RO_OK);
  CU_ASSERT_EQUAL_FATAL(ro_curve_standard(11, &c11, NULL), RO_OK);
  CU_ASSERT_EQUAL(c9.ncoef, 7);
  CU_ASSERT_EQUAL(c11.ncoef, 9);
  for (int i = 0; i < 7; i++) CU_ASSERT(fabs(c9.A[i] - a9[i]) <= 1e-15 * fabs(a9[i]));
  for (int i = 0; i < 9; i++) CU_ASSERT(fabs(c11.A[i] - a11[i]) <= 1e-15 * fabs(a11[i]));
  ro_curve c3;
  CU_ASSERT_EQUAL(ro_curve_standard(3, &c3, NULL), RO_OK);
  CU_ASSERT_DOUBLE_EQUAL(c3.A[0], 1.0 / 6.0, 1e-17);
  CU_ASSERT_EQUAL(ro_curve_standard(8, &c3, NULL), RO_ERR_INPUT);
  CU_ASSERT_EQUAL(ro_curve_standard(17, &c3, NULL), RO_ERR_INPUT);
}

/* f^(j)(x) = sum_q q!/(q-2-j)! A_q x^(q-2-j) in long double, with the sum of the
 * magnitudes of its terms in *mag. */
static long double deriv(const ro_curve *c, int j, long double x, long double *mag)
{
  long double s = 0, m = 0;
  for (int q = j + 2 > 3 ? j + 2 : 3; q < c->ncoef + 3; q++) {
    long double w = 1;
    for (int t = 0; t < j + 2; t++) w *= q - t;
    long double term = w * c->A[q - 3] * powl(x, q - 2 - j);
    s += term, m += fabsl(term);
  }
  *mag = m;
  return s;
}

static void test_standard_end_orders(void)
{
  for (int n = 3; n <= RO_MAX_DEGREE; n += 2) {
    ro_curve c;
    CU_ASSERT_EQUAL_FATAL(ro_curve_standard(n, &c, NULL), RO_OK);
    int m = (n - 3) / 2;
    long double mag, cm = 1; /* f' = cm x^m (1-x)^m, cm = (2m+1)!/(m!)^2 */
    for (int t = m + 1; t <= 2 * m + 1; t++) cm *= t;
    for (int t = 1; t <= m; t++) cm /= t;
    long double f1 = deriv(&c, 0, 1.0L, &mag);
    CU_ASSERT(fabsl(f1 - 1.0L) <= 1e-15L * mag);
    for (int j = 1; j <= m; j++) { /* demanded to vanish */
      long double d0 = deriv(&c, j, 0.0L, &mag);
      CU_ASSERT(d0 == 0.0L);
      long double d1 = deriv(&c, j, 1.0L, &mag);
      CU_ASSERT(fabsl(d1) <= 1e-14L * mag);
    }
    /* the next order does not vanish: f^(m+1)(0) = cm m!, f^(m+1)(1) = (-1)^m cm m! */
    long double fm = cm;
    for (int t = 1; t <= m; t++) fm *= t;
    long double d0 = deriv(&c, m + 1, 0.0L, &mag);
    CU_ASSERT(fabsl(d0 - fm) <= 1e-14L * fm);
    long double d1 = deriv(&c, m + 1, 1.0L, &mag);
    CU_ASSERT(fabsl(d1 - (m % 2 ? -fm : fm)) <= 1e-14L * mag);
  }
}

/* Independent closed form: the standard curve of degree 2m+3 has f'(x) =
 * (2m+1)!/(m!)^2 x^m (1-x)^m (the regularised incomplete beta function's density). */
static void test_standard_closed_form(void)
{
  tk_seed(3);
  for (int n = 3; n <= RO_MAX_DEGREE; n += 2) {
    ro_curve c;
    CU_ASSERT_EQUAL_FATAL(ro_curve_standard(n, &c, NULL), RO_OK);
    int m = (n - 3) / 2;
    double cm = 1;
    for (int t = m + 1; t <= 2 * m + 1; t++) cm *= t;
    for (int t = 1; t <= m; t++) cm /= t;
    for (int k = 0; k < 50; k++) {
      double x = tk_rand(0, 1);
      ro_shape sh;
      ro_curve_shape(&c, x, 1, &sh);
      double ref = cm * pow(x * (1 - x), m);
      CU_ASSERT(fabs(sh.df - ref) <= 1e-13 * cm);
    }
  }
}

static void test_parabola_linear(void)
{
  int idx[2] = {0, 11}; /* the parabola family and the polynomial A_3 = 1/6 of degree 11 */
  tk_seed(4);
  for (int t = 0; t < 2; t++) {
    ro_route r = route_of(idx[t]);
    for (int k = 0; k < 100; k++) {
      double s = tk_rand(r.Ls, r.Ls + r.l0);
      ro_geom g;
      ro_route_eval(&r, s, 1, &g);
      double x = (s - r.Ls) / r.l0;
      CU_ASSERT(fabs(g.k - x / r.R) <= 1e-15 / r.R);
      CU_ASSERT(fabs(g.dk - 1 / (r.R * r.l0)) <= 1e-15 / (r.R * r.l0));
      CU_ASSERT(fabs(g.ddk) <= 1e-15 / (r.R * r.l0 * r.l0));
      CU_ASSERT(fabs(g.y - r.l0 * r.l0 / r.R * x * x * x / 6) <= 1e-14 * fabs(g.y) + 1e-300);
    }
  }
}

static void test_viennese_base(void)
{
  /* the Viennese base shape (IFC 4.3) is the standard curve of degree 9 */
  ro_curve v, s9;
  CU_ASSERT_EQUAL(ro_curve_init(&v, RO_FAM_VIENNESE, 0, 0.0, NULL), RO_OK);
  CU_ASSERT_EQUAL(ro_curve_standard(9, &s9, NULL), RO_OK);
  for (int k = 0; k <= 20; k++) {
    double x = k / 20.0;
    ro_shape a, b;
    ro_curve_shape(&v, x, 1, &a);
    ro_curve_shape(&s9, x, 1, &b);
    CU_ASSERT(fabs(a.f - b.f) <= 1e-14 && fabs(a.df - b.df) <= 1e-13);
    CU_ASSERT(fabs(a.F1 - b.F1) <= 1e-15 && fabs(a.F2 - b.F2) <= 1e-15);
  }
}

/* Viennese bend: the centre-of-gravity line Y + h_cg phi_t follows the base curve,
 * (l0^2/R) F2(x) (docs: Viennese bend), with k(0) = 0 and k(l0) = 1/R. */
static void test_viennese_cg_line(void)
{
  ro_route r = route_of(5);
  ro_curve s9;
  ro_curve_standard(9, &s9, NULL);
  tk_seed(5);
  for (int k = 0; k < 100; k++) {
    double s = tk_rand(r.Ls, r.Ls + r.l0), x = (s - r.Ls) / r.l0;
    ro_geom g;
    ro_shape sh;
    ro_route_eval(&r, s, 1, &g);
    ro_curve_shape(&s9, x, 1, &sh);
    double ycg = g.y + r.curve.h_cg * g.phi, ref = r.l0 * r.l0 / r.R * sh.F2;
    CU_ASSERT(fabs(ycg - ref) <= 1e-12 * (r.l0 * r.l0 / r.R));
    CU_ASSERT(fabs(g.h - 2 * r.b0 * sin(g.phi)) <= 1e-16);
  }
  ro_geom a, b;
  ro_route_eval(&r, r.Ls, 1, &a);
  ro_route_eval(&r, r.Ls + r.l0, -1, &b);
  CU_ASSERT_DOUBLE_EQUAL(a.k, 0.0, 1e-18);
  CU_ASSERT(fabs(b.k * r.R - 1) <= 1e-14);
  CU_ASSERT(fabs(b.phi - asin(r.H / (2 * r.b0))) <= 1e-16);
  CU_ASSERT(fabs(b.h - r.H) <= 1e-16);
}

static void test_peak_slope(void)
{
  CU_ASSERT(fabs(ro_standard_peak_slope(3) - 1.0) <= 1e-15);
  CU_ASSERT(fabs(ro_standard_peak_slope(9) - 35.0 / 16.0) <= 1e-14);
  CU_ASSERT(fabs(ro_standard_peak_slope(11) - 315.0 / 128.0) <= 1e-14);
  CU_ASSERT(isnan(ro_standard_peak_slope(10)));
  const double ref[6] = {1.0, 1.5, RO_PI / 2, 2.0, 2.0, 35.0 / 16.0};
  for (int i = 0; i < 6; i++)
    CU_ASSERT(fabs(ro_curve_peak_slope(&curves[i]) - ref[i]) <= 1e-13 * ref[i]);
  for (int i = 0; i < NCURVE; i++) { /* no grid point exceeds the reported peak */
    double c = ro_curve_peak_slope(&curves[i]), worst = -INFINITY;
    for (int k = 0; k <= 10000; k++) {
      ro_shape sh;
      ro_curve_shape(&curves[i], k / 10000.0, 1, &sh);
      worst = fmax(worst, sh.df);
    }
    CU_ASSERT(worst <= c * (1 + 1e-15) && worst >= c * (1 - 1e-6));
  }
}

/* Derivatives and integrals of every shape against central differences. */
static void test_shape_consistency(void)
{
  const double h = 1e-5;
  tk_seed(6);
  for (int i = 0; i < NCURVE; i++)
    for (int k = 0; k < 40; k++) {
      double x = tk_rand(0.01, 0.99);
      if (fabs(x - 0.5) < 0.01) continue;
      ro_shape p, m, c;
      ro_curve_shape(&curves[i], x + h, 1, &p);
      ro_curve_shape(&curves[i], x - h, 1, &m);
      ro_curve_shape(&curves[i], x, 1, &c);
      double d[5] = {(p.F2 - m.F2) / (2 * h) - c.F1, (p.F1 - m.F1) / (2 * h) - c.f,
                     (p.f - m.f) / (2 * h) - c.df, (p.df - m.df) / (2 * h) - c.ddf,
                     (p.ddf - m.ddf) / (2 * h) - c.dddf};
      double sc = 1 + fabs(c.dddf) + fabs(c.ddf);
      int ok = 1;
      for (int t = 0; t < 5; t++) ok &= fabs(d[t]) <= 1e-6 * sc;
      if (!ok) printf("  shape %s at x = %g: differences %g %g %g %g %g\n", labels[i], x, d[0],
                      d[1], d[2], d[3], d[4]);
      CU_ASSERT(ok);
    }
}

/* ---- Psi and Y against adaptive quadrature of k ---- */

typedef struct qctx {
  const ro_route *r;
  double s;
} qctx;

static double k_fn(double t, void *p)
{
  ro_geom g;
  ro_route_eval(((qctx *)p)->r, t, 1, &g);
  return g.k;
}

/* Y(s) = int_0^s (s - t) k(t) dt (Cauchy's formula for the repeated integral). */
static double yk_fn(double t, void *p)
{
  return (((qctx *)p)->s - t) * k_fn(t, p);
}

static double quad(double (*fn)(double, void *), qctx *c, gsl_integration_workspace *w)
{
  double J[RO_MAX_JUNCTIONS], pts[RO_MAX_JUNCTIONS + 2];
  ro_int nj = ro_route_junctions(c->r, J), np = 0;
  double lo = fmin(0.0, c->s), hi = fmax(0.0, c->s), sum = 0.0;
  pts[np++] = lo;
  for (ro_int j = 0; j < nj; j++)
    if (J[j] > lo && J[j] < hi) pts[np++] = J[j];
  pts[np++] = hi;
  gsl_function F = {fn, c};
  for (ro_int j = 0; j + 1 < np; j++) {
    double res, abserr;
    int st = gsl_integration_qag(&F, pts[j], pts[j + 1], 0.0, 1e-13, 1000, GSL_INTEG_GAUSS61,
                                 w, &res, &abserr);
    /* GSL_EROUND may come with an error estimate above the 1e-13 asked for: accept it
     * while it is below half the tolerance of the comparison */
    if (st != 0 && abserr > 5e-13 * fabs(res))
      printf("  qag status %d on [%g, %g]: %.3e +- %.1e\n", st, pts[j], pts[j + 1], res, abserr);
    CU_ASSERT(st == 0 || abserr <= 5e-13 * fabs(res));
    sum += res;
  }
  return c->s >= 0 ? sum : -sum;
}

static double worst_quad_psi = 0, worst_quad_y = 0;

static void check_quad(const ro_route *r, double s, double psi_end, double y_end,
                       gsl_integration_workspace *w, const char *label)
{
  qctx c = {r, s};
  ro_geom g;
  ro_route_eval(r, s, 1, &g);
  double qp = quad(k_fn, &c, w), qy = quad(yk_fn, &c, w);
  double ep = fabs(g.psi - qp) / fmax(fabs(qp), 1e-3 * psi_end);
  double ey = fabs(g.y - qy) / fmax(fabs(qy), 1e-3 * y_end);
  worst_quad_psi = fmax(worst_quad_psi, ep);
  worst_quad_y = fmax(worst_quad_y, ey);
  if (ep > 1e-12 || ey > 1e-12)
    printf("  %s at s = %.6f: psi %.16e vs %.16e, y %.16e vs %.16e\n", label, s, g.psi, qp,
           g.y, qy);
  CU_ASSERT(ep <= 1e-12);
  CU_ASSERT(ey <= 1e-12);
}

static void test_quadrature(void)
{
  gsl_set_error_handler_off();
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
  CU_ASSERT_PTR_NOT_NULL_FATAL(w);
  tk_seed(7);
  for (int i = 0; i < NCURVE; i++) {
    ro_route r = route_of(i);
    ro_geom e;
    ro_route_eval(&r, r.Ls + r.l0, -1, &e);
    double Lc = ro_route_length(&r);
    for (int k = 0; k < 60; k++) /* the whole route and beyond both ends */
      check_quad(&r, tk_rand(-20.0, Lc + 30.0), fabs(e.psi), fabs(e.y), w, labels[i]);
    for (int k = 0; k < 30; k++) /* the transition, and close to its start */
      check_quad(&r, tk_rand(r.Ls, r.Ls + r.l0), fabs(e.psi), fabs(e.y), w, labels[i]);
    for (int k = 0; k < 10; k++)
      check_quad(&r, r.Ls + r.l0 * pow(10.0, -tk_rand(1.0, 4.0)), fabs(e.psi), fabs(e.y), w,
                 labels[i]);
  }
  printf("\n  worst relative error of Psi %.2e, of Y %.2e against GSL qag\n", worst_quad_psi,
         worst_quad_y);
  gsl_integration_workspace_free(w);
}

/* ---- derivatives in s ---- */

/* Compare analytic a with central difference d: |a - d| <= 1e-6 max(|a|, scale). */
static int near(double a, double d, double scale) { return fabs(a - d) <= 1e-6 * fmax(fabs(a), scale); }

static void check_s_derivatives(const ro_route *r, double s, const char *label)
{
  const double h = 1e-3;
  ro_geom p, m, g;
  ro_route_eval(r, s + h, 1, &p);
  ro_route_eval(r, s - h, 1, &m);
  ro_route_eval(r, s, 1, &g);
  double R = r->R, l0 = r->l0, ph = r->H / (2 * r->b0);
  int ok = near(g.dk, (p.k - m.k) / (2 * h), 1 / (R * l0)) &&
           near(g.ddk, (p.dk - m.dk) / (2 * h), 1 / (R * l0 * l0)) &&
           near(g.k, (p.psi - m.psi) / (2 * h), 1 / R) &&
           near(g.psi, (p.y - m.y) / (2 * h), l0 / R) &&
           near(g.dh, (p.h - m.h) / (2 * h), r->H / l0) &&
           near(g.dphi, (p.phi - m.phi) / (2 * h), ph / l0) &&
           near(g.ddphi, (p.dphi - m.dphi) / (2 * h), ph / (l0 * l0)) &&
           fabs(g.phi - asin(g.h / (2 * r->b0))) <= 1e-15;
  if (r->curve.family != RO_FAM_VIENNESE) ok = ok && fabs(g.h - r->H * R * g.k) <= 1e-15;
  if (!ok)
    printf("  %s: derivative in s fails at s = %g: dk %g %g ddk %g %g dphi %g %g ddphi %g %g\n",
           label, s, g.dk, (p.k - m.k) / (2 * h), g.ddk, (p.dk - m.dk) / (2 * h), g.dphi,
           (p.phi - m.phi) / (2 * h), g.ddphi, (p.dphi - m.dphi) / (2 * h));
  CU_ASSERT(ok);
}

static void test_s_derivatives(void)
{
  tk_seed(8);
  for (int i = 0; i < NCURVE; i++) {
    ro_route r = route_of(i);
    double J[RO_MAX_JUNCTIONS];
    ro_int nj = ro_route_junctions(&r, J);
    for (int k = 0; k < 100; k++) {
      double s = tk_rand(-10.0, ro_route_length(&r) + 10.0);
      int close = 0;
      for (ro_int j = 0; j < nj; j++) close |= fabs(s - J[j]) < 0.01;
      if (!close) check_s_derivatives(&r, s, labels[i]);
    }
  }
}

/* ---- derivatives with respect to the coefficients ---- */

enum { NOUT = 10 };

typedef struct dctx {
  ro_route r;
  double s;
  int side;
} dctx;

/* The ro_geom fields, each divided by its natural scale. */
static void scaled(const ro_route *r, const ro_geom *g, double *out)
{
  double R = r->R, l0 = r->l0, ph = r->H / (2 * r->b0);
  out[0] = g->k * R, out[1] = g->dk * R * l0, out[2] = g->ddk * R * l0 * l0;
  out[3] = g->psi * R / l0, out[4] = g->y * R / (l0 * l0);
  out[5] = g->h / r->H, out[6] = g->dh * l0 / r->H;
  out[7] = g->phi / ph, out[8] = g->dphi * l0 / ph, out[9] = g->ddphi * l0 * l0 / ph;
}

static int geom_of_A(void *p, const double *A, double *out)
{
  dctx *c = p;
  memcpy(c->r.curve.A, A, sizeof(double) * (size_t)c->r.curve.ncoef);
  ro_geom g;
  ro_route_eval(&c->r, c->s, c->side, &g);
  scaled(&c->r, &g, out);
  return 0;
}

static int check_dA_at(dctx *c, double *worst)
{
  ro_int p = c->r.curve.ncoef;
  ro_geom dg[RO_MAX_COEF];
  double J[NOUT * RO_MAX_COEF], A[RO_MAX_COEF];
  ro_route_eval_dA(&c->r, c->s, c->side, dg);
  for (ro_int i = 0; i < p; i++) scaled(&c->r, &dg[i], J + NOUT * i);
  memcpy(A, c->r.curve.A, sizeof(double) * (size_t)p);
  int nf = tk_check_jacobian(geom_of_A, c, NOUT, p, A, J, NULL, 1e-6, 1e-6, 1e-8, worst,
                             "d geom / dA");
  memcpy(c->r.curve.A, A, sizeof(double) * (size_t)p);
  return nf;
}

static void test_dA(void)
{
  tk_seed(9);
  double worst_all = 0;
  for (int n = 3; n <= RO_MAX_DEGREE; n++) {
    dctx c;
    ro_curve cv;
    ro_curve_parabola(n, &cv, NULL);
    for (int i = 0; i < n - 2; i++) cv.A[i] += tk_rand(-0.2, 0.2) / (i + 1);
    c.r = ro_route_make(600.0, 0.15, 142.15, cv);
    double Jn[RO_MAX_JUNCTIONS];
    ro_int nj = ro_route_junctions(&c.r, Jn);
    for (int k = 0; k < 20 + 2 * nj; k++) {
      if (k < 20)
        c.s = tk_rand(-10.0, ro_route_length(&c.r) + 20.0), c.side = 1;
      else
        c.s = Jn[(k - 20) / 2], c.side = (k % 2) ? 1 : -1;
      double worst;
      CU_ASSERT_EQUAL(check_dA_at(&c, &worst), 0);
      worst_all = fmax(worst_all, worst);
    }
  }
  printf("\n  worst relative difference of d geom/dA %.2e\n", worst_all);
  /* the spline family (docs/geometry.md, "Spline"): 4, 8, 12 uniform and 7 non-uniform
   * knots, random points and every knot from both sides */
  static const double kn[] = {0.0, 0.07, 0.2, 0.45, 0.5, 0.81, 1.0};
  worst_all = 0.0;
  for (int t = 0; t < 4; t++) {
    dctx c;
    ro_curve cv;
    CU_ASSERT_EQUAL_FATAL(ro_curve_spline(t < 3 ? 4 * (t + 1) : 7, t < 3 ? NULL : kn, &cv, NULL), RO_OK);
    for (ro_int i = 0; i < cv.ncoef; i++) cv.A[i] += tk_rand(-0.1, 0.1);
    c.r = ro_route_make(600.0, 0.15, 142.15, cv);
    for (int k = 0; k < 30 + 2 * (int)cv.nknot; k++) {
      if (k < 30)
        c.s = tk_rand(-10.0, ro_route_length(&c.r) + 20.0), c.side = 1;
      else
        c.s = c.r.Ls + c.r.l0 * cv.knot[(k - 30) / 2], c.side = k % 2 ? 1 : -1;
      double worst;
      CU_ASSERT_EQUAL(check_dA_at(&c, &worst), 0);
      worst_all = fmax(worst_all, worst);
    }
  }
  printf("  spline: worst relative difference of d geom/dA %.2e\n", worst_all);
  /* families without coefficients: nothing is written */
  ro_route r = route_of(1);
  ro_geom dg[1];
  dg[0].k = 42;
  ro_route_eval_dA(&r, 100.0, 1, dg);
  CU_ASSERT_EQUAL(dg[0].k, 42);
}

/* ---- side convention and breakpoints ---- */

static int same_geom(const ro_geom *a, const ro_geom *b) { return memcmp(a, b, sizeof *a) == 0; }

static void test_side_parabola(void)
{
  ro_route r = route_of(0);
  double R = r.R, l0 = r.l0, Le = r.Ls + r.l0;
  ro_geom g;
  ro_route_eval(&r, r.Ls, -1, &g);
  CU_ASSERT(g.piece == 0 && g.dk == 0.0);
  ro_route_eval(&r, r.Ls, 1, &g);
  CU_ASSERT(g.piece == 1 && fabs(g.dk - 1 / (R * l0)) <= 1e-20);
  ro_route_eval(&r, Le, -1, &g);
  CU_ASSERT(g.piece == 1 && fabs(g.dk - 1 / (R * l0)) <= 1e-20);
  ro_route_eval(&r, Le, 1, &g);
  CU_ASSERT(g.piece == 2 && g.dk == 0.0);
  /* Helmert: k'' jumps from 4/(R l0^2) to -4/(R l0^2) at the middle joint */
  ro_route h = route_of(4);
  ro_route_eval(&h, h.Ls + 0.5 * h.l0, -1, &g);
  CU_ASSERT(fabs(g.ddk - 4 / (R * l0 * l0)) <= 1e-22);
  ro_route_eval(&h, h.Ls + 0.5 * h.l0, 1, &g);
  CU_ASSERT(fabs(g.ddk + 4 / (R * l0 * l0)) <= 1e-22);
}

/* At every junction of every family: side -1 and +1 are the one-sided limits; points
 * within the snap distance and (J - a) + a give exactly the junction's values. */
static void test_side_every_junction(void)
{
  const double a[3] = {4.5, 1.0 / 3.0, 7.123456789};
  for (int i = 0; i < NCURVE; i++) {
    ro_route r = route_of(i);
    double J[RO_MAX_JUNCTIONS];
    ro_int nj = ro_route_junctions(&r, J);
    for (ro_int j = 0; j < nj; j++)
      for (int side = -1; side <= 1; side += 2) {
        ro_geom g, lim, t;
        ro_route_eval(&r, J[j], side, &g);
        ro_route_eval(&r, J[j] + side * 1e-6, side, &lim); /* the limit, 1 um away */
        /* within 1 um the pieces vary by < 1e-6 of their scale; a wrong piece would
         * show the jump of k' (parabola: 1/(R l0)) or k'' (e.g. Bloss: 6/(R l0^2)) */
        double rl = r.R * r.l0;
        if (fabs(g.k - lim.k) > 1e-6 / r.R)
          printf("  %s at J = %g side %d: k %g vs %g\n", labels[i], J[j], side, g.k, lim.k);
        CU_ASSERT(fabs(g.k - lim.k) <= 1e-6 / r.R);
        CU_ASSERT(fabs(g.dk - lim.dk) <= 1e-3 / rl);
        CU_ASSERT(fabs(g.ddk - lim.ddk) <= 1e-3 / (rl * r.l0));
        ro_route_eval(&r, J[j] + 0.5e-9, side, &t);
        CU_ASSERT(same_geom(&g, &t));
        ro_route_eval(&r, J[j] - 0.5e-9, side, &t);
        CU_ASSERT(same_geom(&g, &t));
        for (int q = 0; q < 3; q++) {
          volatile double sa = J[j] - a[q];
          ro_route_eval(&r, sa + a[q], side, &t);
          CU_ASSERT(same_geom(&g, &t));
        }
        /* continuity of Psi and Y across every junction, and of k and h for the curves
         * that meet the arc (not the seed's rounded case 2 and the random curve) */
        ro_geom o;
        ro_route_eval(&r, J[j], -side, &o);
        CU_ASSERT(fabs(g.psi - o.psi) <= 1e-15 * fabs(g.psi));
        CU_ASSERT(fabs(g.y - o.y) <= 1e-15 * fabs(g.y));
        if (i < 12) CU_ASSERT(fabs(g.k - o.k) <= 1e-14 / r.R && fabs(g.h - o.h) <= 1e-14);
      }
  }
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static void test_breakpoints(void)
{
  ro_route r = route_of(7);
  const double off[3] = {4.5, 0.0, -4.5};
  double bp[16], Lc = ro_route_length(&r);
  /* the two wheelsets of a 2-axle vehicle (body centre at s, axles at s +- 4.5 m) */
  ro_int n = ro_route_breakpoints(&r, off, 3, 0.0, Lc, bp, 16);
  double ref[6] = {50 - 4.5, 50, 50 + 4.5, 192.15 - 4.5, 192.15, 192.15 + 4.5};
  CU_ASSERT_EQUAL_FATAL(n, 6);
  for (int k = 0; k < 6; k++) CU_ASSERT_DOUBLE_EQUAL(bp[k], ref[k], 1e-12);
  /* room for two only: the count is still 6, the two smallest are written */
  double few[2] = {-1, -1};
  CU_ASSERT_EQUAL(ro_route_breakpoints(&r, off, 3, 0.0, Lc, few, 2), 6);
  CU_ASSERT(few[0] == bp[0] && few[1] == bp[1]);
  /* strictly inside (s_lo, s_hi) */
  CU_ASSERT_EQUAL(ro_route_breakpoints(&r, off, 3, 50.0, 192.15, bp, 16), 2);
  CU_ASSERT_DOUBLE_EQUAL(bp[0], 54.5, 1e-12);
  CU_ASSERT_DOUBLE_EQUAL(bp[1], 187.65, 1e-12);
  /* coincident breakpoints are merged: l0 = 2a makes Ls + a = Ls + l0 - a */
  r.l0 = 9.0;
  n = ro_route_breakpoints(&r, off + 0, 1, 0.0, 1000.0, bp, 16);
  CU_ASSERT_EQUAL(n, 2);
  const double two[2] = {4.5, -4.5};
  n = ro_route_breakpoints(&r, two, 2, 0.0, 1000.0, bp, 16);
  CU_ASSERT_EQUAL(n, 3);
  /* Helmert adds its middle joint; the result is sorted and matches a plain listing */
  ro_route h = route_of(4);
  double J[RO_MAX_JUNCTIONS], list[16];
  ro_int nj = ro_route_junctions(&h, J), nl = 0;
  CU_ASSERT_EQUAL(nj, 3);
  for (ro_int a = 0; a < nj; a++)
    for (int b = 0; b < 2; b++) list[nl++] = J[a] - two[b];
  qsort(list, (size_t)nl, sizeof(double), cmp_double);
  n = ro_route_breakpoints(&h, two, 2, -100.0, 1000.0, bp, 16);
  CU_ASSERT_EQUAL_FATAL(n, nl);
  for (ro_int k = 0; k < n; k++) CU_ASSERT(bp[k] == list[k]);
}

/* ---- validation and names ---- */

static void test_check(void)
{
  ro_error err;
  ro_route r = route_of(9);
  CU_ASSERT_EQUAL(ro_route_check(&r, &err), RO_OK);
  r.R = -5;
  CU_ASSERT_EQUAL(ro_route_check(&r, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "R: -5 is out of range (allowed (0, inf) m)"));
  r = route_of(9), r.H = 0.3;
  CU_ASSERT_EQUAL(ro_route_check(&r, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "H: 0.3 is out of range"));
  r = route_of(9), r.l0 = 0;
  CU_ASSERT_EQUAL(ro_route_check(&r, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "l0: 0 is out of range"));
  r = route_of(9), r.curve.ncoef = 5;
  CU_ASSERT_EQUAL(ro_route_check(&r, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "curve.ncoef"));
  r = route_of(9), r.curve.A[2] = NAN;
  CU_ASSERT_EQUAL(ro_route_check(&r, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "curve.A5"));
  r = route_of(7), r.curve.A[4] += 1e-6; /* a STANDARD curve with foreign coefficients */
  CU_ASSERT_EQUAL(ro_route_check(&r, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "curve.A7"));
  ro_curve c;
  CU_ASSERT_EQUAL(ro_curve_init(&c, RO_FAM_VIENNESE, 0, -1, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "curve.h_cg: -1 is out of range"));
  CU_ASSERT_EQUAL(ro_curve_init(&c, RO_FAM_STANDARD, 10, 0, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "curve.degree: 10 is out of range (allowed odd 3..15)"));
  CU_ASSERT_EQUAL(ro_curve_init(&c, RO_FAM_POLY, 16, 0, &err), RO_ERR_INPUT);
  for (int f = 0; f < RO_FAM_COUNT; f++)
    CU_ASSERT_EQUAL(ro_family_from_name(ro_family_name((ro_family)f)), f);
  CU_ASSERT_EQUAL(ro_family_from_name("clothoid"), -1);
  CU_ASSERT_PTR_NULL(ro_family_name(RO_FAM_COUNT));
  for (int i = 0; i < NCURVE; i++) {
    r = route_of(i);
    CU_ASSERT_EQUAL(ro_route_check(&r, &err), RO_OK);
  }
}

/* ---- the seed's tables ---- */

/* Table 3 of the seed (optimum coefficients A_n ... A_3) with k(l0) R = sum i(i-1) A_i
 * as derived in PAPER.md: 0.9997, 1.0000, 1.3026 (misprint), 0.9997. */
static void test_table3_end_curvature(void)
{
  const double c4[7] = {-0.22052, 0.99234, -1.58774, 0.92617, 0, 0, 0.03439};
  const double c14[9] = {0.16689, -0.91748, 1.96613, -1.96607, 0.78582,
                         -0.00059, 0.00090, 0.01193, 0.15142};
  const double c16[9] = {0.52781, -2.90298, 6.22068, -6.22068, 2.48827,
                         0, 0.00013, 0.00163, 0.02473};
  const double *cs[4] = {seed_case2, c4, c14, c16};
  const int deg[4] = {9, 9, 11, 11};
  const double ref[4] = {0.9997, 1.0000, 1.3026, 0.9997};
  for (int t = 0; t < 4; t++) {
    ro_curve c;
    ro_curve_parabola(deg[t], &c, NULL);
    for (int i = 0; i < deg[t] - 2; i++) c.A[deg[t] - 3 - i] = cs[t][i];
    ro_route r = ro_route_make(600.0, 0.15, 150.0, c);
    ro_geom g;
    ro_route_eval(&r, r.Ls + r.l0, -1, &g);
    CU_ASSERT(fabs(g.k * r.R - ref[t]) <= 5e-5);
  }
}

/* Table 1 of the seed (Zboinski & Woznica 2021, Energies 14, 3995), as in
 * shared/PAPER.md: case, degree, R (m), H (mm), printed l0 (m), v (m/s). */
static const struct {
  int no, n;
  double R, H_mm, l0, v;
} table1[24] = {
    {1, 9, 600, 150, 118.35, 20.20},   {2, 9, 600, 150, 142.15, 24.26},
    {3, 9, 600, 150, 162.36, 27.71},   {4, 9, 600, 150, 180.46, 30.79},
    {5, 9, 1200, 150, 167.40, 28.57},  {6, 9, 1200, 75, 71.07, 24.26},
    {7, 9, 1200, 70, 82.41, 30.14},    {8, 9, 1200, 75, 105.98, 36.17},
    {9, 9, 2000, 115, 134.99, 30.05},  {10, 9, 2000, 45, 42.64, 24.26},
    {11, 9, 2000, 50, 60.29, 30.87},   {12, 9, 2000, 45, 60.60, 34.47},
    {13, 11, 600, 150, 133.10, 20.20}, {14, 11, 600, 150, 159.86, 24.26},
    {15, 11, 600, 150, 182.58, 27.71}, {16, 11, 600, 150, 202.94, 30.79},
    {17, 11, 1200, 150, 188.25, 28.57},{18, 11, 1200, 75, 79.93, 24.26},
    {19, 11, 1200, 70, 82.41, 30.14},  {20, 11, 1200, 75, 119.18, 36.17},
    {21, 11, 2000, 115, 151.80, 30.05},{22, 11, 2000, 45, 47.95, 24.26},
    {23, 11, 2000, 50, 67.80, 30.87},  {24, 11, 2000, 45, 68.15, 34.47},
};

/* The rule l0 = c_n H v / f_adm against the printed lengths.  The printed inputs bound
 * the agreement: v is printed to 0.01 m/s (rounded or cut: |dv| < 0.01), l0 to 0.01 m
 * (0.005), and the 11th-degree lengths were computed with c_11 rounded to 2.46 (the
 * implied c = l0 f_adm / (H v) of cases 13-24 lies in 2.4597..2.4607, c_11 = 2.46094):
 * a relative allowance 1 - 2.46/c_11 in c.  Case 19 repeats case 7's length
 * (docs/geometry.md). */
static void test_table1_lengths(void)
{
  double worst = 0;
  printf("\n  case  n   printed     rule    diff\n");
  for (int t = 0; t < 24; t++) {
    double H = table1[t].H_mm / 1000.0, v = table1[t].v, l0p = table1[t].l0;
    double L = ro_length_rule(table1[t].n, H, v, RO_F_ADM_DEFAULT);
    double dc = table1[t].n == 11 ? 1.0 - 2.46 / ro_standard_peak_slope(11) : 0.0;
    double tol = L * (0.01 / v + dc) + 0.005;
    printf("  %4d %2d %9.2f %9.3f %+7.3f\n", table1[t].no, table1[t].n, l0p, L, L - l0p);
    if (table1[t].no == 19) {
      CU_ASSERT(fabs(L - l0p) > 0.05);
      CU_ASSERT(fabs(L - 92.7) < 0.05);
      continue;
    }
    worst = fmax(worst, fabs(L - l0p));
    CU_ASSERT(fabs(L - l0p) <= tol);
  }
  printf("  worst |rule - printed| without case 19: %.4f m\n", worst);
  CU_ASSERT(isnan(ro_length_rule(9, 0.15, 20, 0.0)));
}

int main(void)
{
  CU_TestInfo family_tests[] = {
      {"standard curves reproduce seed eqs. 9 and 10", test_standard_eqs_9_10},
      {"standard curves: end orders vanish as demanded", test_standard_end_orders},
      {"standard curves: closed form of f'", test_standard_closed_form},
      {"parabola: linear curvature", test_parabola_linear},
      {"viennese base is the standard 9th", test_viennese_base},
      {"viennese: centre-of-gravity line", test_viennese_cg_line},
      {"peak slopes", test_peak_slope},
      {"shape derivatives and integrals", test_shape_consistency},
      CU_TEST_INFO_NULL};
  CU_TestInfo route_tests[] = {
      {"Psi and Y against adaptive quadrature", test_quadrature},
      {"derivatives in s", test_s_derivatives},
      {"derivatives in A against central differences", test_dA},
      {"side convention: parabola and Helmert", test_side_parabola},
      {"side convention and snapping at every junction", test_side_every_junction},
      {"breakpoints of a 2-axle vehicle", test_breakpoints},
      {"validation and names", test_check},
      CU_TEST_INFO_NULL};
  CU_TestInfo seed_tests[] = {
      {"table 3: end curvature of the printed optima", test_table3_end_curvature},
      {"table 1: length rule", test_table1_lengths},
      CU_TEST_INFO_NULL};
  CU_SuiteInfo suites[] = {{"families", setup_curves, NULL, NULL, NULL, family_tests},
                           {"route", setup_curves, NULL, NULL, NULL, route_tests},
                           {"seed", setup_curves, NULL, NULL, NULL, seed_tests},
                           CU_SUITE_INFO_NULL};
  return tk_run(suites);
}
