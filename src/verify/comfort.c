/* EN 12299's P_CT from sampled signals and from a simulated trajectory (comfort.h;
 * docs/comfort.md). */
#include "railopt/comfort.h"
#include "railopt/alloc.h"
#include "verify/sim_impl.h"

#include <math.h>
#include <string.h>

ro_pct_consts ro_pct_standing(void)
{
  return (ro_pct_consts){28.54, 20.69, 11.1, 0.185, 2.283};
}

ro_pct_consts ro_pct_seated(void)
{
  return (ro_pct_consts){8.97, 9.68, 5.9, 0.120, 1.626};
}

double ro_pct_value(const ro_pct_consts *c, double acc, double jerk, double roll)
{
  return fmax(0.0, c->A * acc + c->B * jerk - c->C) + c->D * pow(roll, c->E);
}

ro_pct_settings ro_pct_settings_default(void)
{
  return (ro_pct_settings){0.3, 1.0, 1.0, 1.6};
}

ro_pct ro_pct_none(void)
{
  return (ro_pct){NAN, NAN, NAN, NAN, NAN};
}

/* 2nd-order Butterworth low-pass x1'' + sqrt2 w x1' + w^2 x1 = w^2 u, state (x1, x1'),
 * one trapezoidal step of length h with u linear from u0 to u1 (docs/comfort.md 2). */
static void butter_step(double w, double h, double u0, double u1, double *x)
{
  double z = sqrt(2.0) * w, a = 0.5 * h;
  /* (I - a M) x+ = (I + a M) x + a b (u0 + u1), M = [0 1; -w^2 -z], b = (0, w^2) */
  double r1 = x[0] + a * x[1];
  double r2 = x[1] + a * (-w * w * x[0] - z * x[1]) + a * w * w * (u0 + u1);
  /* [1 -a; a w^2  1 + a z] x+ = r */
  double det = (1.0 + a * z) + a * a * w * w;
  x[0] = ((1.0 + a * z) * r1 + a * r2) / det;
  x[1] = (r2 - a * w * w * r1) / det;
}

/* Filtered copy f[n] of u[n] at times t[n], cut-off fc Hz, starting at rest at u[0]. */
static void lowpass(const double *t, const double *u, ro_int n, double fc, double *f)
{
  double w = 2.0 * RO_PI * fc, x[2] = {u[0], 0.0};
  f[0] = u[0];
  for (ro_int k = 1; k < n; k++) {
    butter_step(w, t[k] - t[k - 1], u[k - 1], u[k], x);
    f[k] = x[0];
  }
}

/* f at time tau by linear interpolation, searching back from index k (t[k] >= tau). */
static double at_time(const double *t, const double *f, ro_int k, double tau)
{
  while (k > 0 && t[k - 1] > tau) k--;
  if (k == 0) return f[0];
  double h = t[k] - t[k - 1];
  return h > 0 ? f[k - 1] + (f[k] - f[k - 1]) * (tau - t[k - 1]) / h : f[k];
}

static ro_status check_input(const double *t, ro_int n, const ro_pct_settings *s,
                             ro_error *err)
{
  if (n < 2) return ro_error_set(err, RO_ERR_INPUT, "P_CT: %d samples (allowed >= 2)", (int)n);
  for (ro_int k = 1; k < n; k++)
    if (!(t[k] >= t[k - 1]))
      return ro_error_set(err, RO_ERR_INPUT, "P_CT: time %g s after %g s (allowed: "
                          "non-decreasing)", t[k], t[k - 1]);
  if (!(s->fc_acc > 0) || !(s->fc_roll > 0) || !(s->window > 0) || !(s->t_after >= 0))
    return ro_error_set(err, RO_ERR_INPUT, "P_CT: settings fc_acc %g, fc_roll %g Hz, window "
                        "%g s, t_after %g s (allowed > 0, > 0, > 0, >= 0)", s->fc_acc,
                        s->fc_roll, s->window, s->t_after);
  return RO_OK;
}

/* The maxima over [t0, t1] of the filtered signals fa (acceleration) and fr (roll). */
static void maxima(const double *t, const double *fa, const double *fr, ro_int n, double t0,
                   double t1, double T, ro_pct *o)
{
  o->acc_max = o->jerk_max = o->roll_max = 0.0;
  for (ro_int k = 0; k < n; k++) {
    if (t[k] < t0 || t[k] > t1) continue;
    o->acc_max = fmax(o->acc_max, fabs(fa[k]));
    o->roll_max = fmax(o->roll_max, fabs(fr[k]) * 180.0 / RO_PI);
    if (t[k] - T >= t[0])
      o->jerk_max = fmax(o->jerk_max, fabs(fa[k] - at_time(t, fa, k, t[k] - T)) / T);
  }
}

/* The settings (the defaults when *set is NULL, kept in *dflt), *out cleared, the input
 * checked. */
static ro_status prepare(const ro_pct_settings **set, ro_pct_settings *dflt, const double *t,
                         ro_int n, ro_pct *out, ro_error *err)
{
  *dflt = ro_pct_settings_default();
  if (!*set) *set = dflt;
  *out = ro_pct_none();
  return check_input(t, n, *set, err);
}

ro_status ro_pct_signals(const double *t, const double *ay, const double *droll, ro_int n,
                         double t0, double t1, const ro_pct_settings *set, ro_pct *out,
                         ro_error *err)
{
  ro_pct_settings dflt;
  ro_status st = prepare(&set, &dflt, t, n, out, err);
  if (st != RO_OK) return st;
  double *fa = ro_malloc(sizeof(double) * 2 * (size_t)n);
  if (!fa) return ro_error_set(err, RO_ERR_NOMEM, "P_CT: out of memory");
  double *fr = fa + n;
  lowpass(t, ay, n, set->fc_acc, fa);
  lowpass(t, droll, n, set->fc_roll, fr);
  st = ro_pct_filtered(t, fa, fr, n, t0, t1, set, out, err);
  ro_free(fa);
  return st;
}

ro_status ro_pct_filtered(const double *t, const double *fa, const double *fr, ro_int n,
                          double t0, double t1, const ro_pct_settings *set, ro_pct *out,
                          ro_error *err)
{
  ro_pct_settings dflt;
  ro_status st = prepare(&set, &dflt, t, n, out, err);
  if (st != RO_OK) return st;
  maxima(t, fa, fr, n, t0, t1, set->window, out);
  ro_pct_consts cs = ro_pct_standing(), ce = ro_pct_seated();
  out->standing = ro_pct_value(&cs, out->acc_max, out->jerk_max, out->roll_max);
  out->seated = ro_pct_value(&ce, out->acc_max, out->jerk_max, out->roll_max);
  return RO_OK;
}

void ro_pct_interval(const ro_route *r, double v, const ro_pct_settings *set, double *s0,
                     double *s1)
{
  ro_pct_settings dflt = ro_pct_settings_default();
  if (!set) set = &dflt;
  *s0 = r->Ls;
  *s1 = r->Ls + r->l0 + v * set->t_after;
}

ro_status ro_sim_pct_(const ro_model *m, const ro_route *r, const ro_traj *tr, ro_pct *out,
                      ro_error *err)
{
  *out = ro_pct_none();
  ro_int ia = ro_model_output_index(m, "a_p"), ir = ro_model_output_index(m, "roll_rate_b");
  if (ia < 0 || ir < 0 || tr->n < 2) return RO_OK;
  double *w = ro_malloc(sizeof(double) * 3 * (size_t)tr->n);
  if (!w) return ro_error_set(err, RO_ERR_NOMEM, "P_CT: out of memory");
  double *t = w, *ay = w + tr->n, *dr = w + 2 * tr->n, v = m->speed;
  for (ro_int k = 0; k < tr->n; k++) {
    t[k] = tr->s[k] / v;
    ay[k] = tr->y[(size_t)k * tr->ny + ia];
    dr[k] = tr->y[(size_t)k * tr->ny + ir];
  }
  ro_pct_settings set = ro_pct_settings_default();
  double s0, s1;
  ro_pct_interval(r, v, &set, &s0, &s1);
  double t0 = s0 / v, t1 = s1 / v;
  ro_status st = ro_pct_signals(t, ay, dr, tr->n, t0, t1, &set, out, err);
  ro_free(w);
  return st;
}
