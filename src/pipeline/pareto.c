/* Pareto fronts and parameter studies (pareto.h, ro_pareto_run; docs/collocation.md
 * section 17): one design solve per point of a range, each warm-started from the last
 * converged point's optimum, the parameter or the epsilon bound set on a copy of the
 * problem. */
#include "railopt/pareto.h"
#include "pipeline/pipeline_impl.h"
#include "railopt/alloc.h"
#include "railopt/pipeline.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int ro_pareto_npoints(const ro_pareto_spec *s)
{
  if (!isfinite(s->from) || !isfinite(s->to) || !isfinite(s->step)) return 0;
  if (s->from == s->to) return 1;
  if (s->step == 0.0 || (s->to - s->from) / s->step < 0.0) return 0;
  double n = floor((s->to - s->from) / s->step + 1e-6) + 1.0;
  return n > RO_PARETO_MAX ? 0 : (int)n;
}

/* One number of a range, ending at stop ('\0' for the last). */
static int range_number(const char **q, char stop, double *x)
{
  char *end;
  *x = strtod(*q, &end);
  if (end == *q || *end != stop || !isfinite(*x)) return 0;
  *q = stop ? end + 1 : end;
  return 1;
}

static ro_status bad_range(const char *text, const char *what, ro_error *err)
{
  return ro_error_set(err, RO_ERR_INPUT, "%s: %s (allowed NAME=FROM:TO:STEP, finite numbers, "
                      "step != 0 leading from FROM to TO, at most %d points)", text, what,
                      RO_PARETO_MAX);
}

ro_status ro_pareto_spec_parse(const char *text, ro_pareto_spec *s, ro_error *err)
{
  const char *eq = strchr(text, '=');
  if (!eq) return bad_range(text, "no '='", err);
  size_t n = (size_t)(eq - text);
  if (n == 0 || n >= sizeof s->name) return bad_range(text, "empty or too long a name", err);
  memcpy(s->name, text, n);
  s->name[n] = '\0';
  const char *q = eq + 1;
  if (!range_number(&q, ':', &s->from) || !range_number(&q, ':', &s->to) ||
      !range_number(&q, '\0', &s->step))
    return bad_range(text, "not three numbers FROM:TO:STEP", err);
  if (s->from != s->to && s->step == 0.0) return bad_range(text, "step 0", err);
  if (s->from != s->to && (s->to - s->from) / s->step < 0.0)
    return bad_range(text, "the step leads away from TO", err);
  if (ro_pareto_npoints(s) == 0) return bad_range(text, "too many points", err);
  if (s->mode == RO_PARETO_EPSILON && !(fmin(s->from, s->to) > 0.0))
    return ro_error_set(err, RO_ERR_INPUT, "%s: a bound max |%s| <= eps needs eps > 0 (allowed "
                        "FROM, TO > 0)", text, s->name);
  return RO_OK;
}

/* Point k's value of the range. */
static double point_value(const ro_pareto_spec *s, int k)
{
  int n = ro_pareto_npoints(s);
  return k == n - 1 ? s->to : s->from + k * s->step;
}

/* q: p with point value v in place: the parameter set, or the bound -v <= name <= v
 * replacing p's bound on name (appended if none). */
static ro_status point_problem(const ro_problem *p, const ro_pareto_spec *s, double v,
                               ro_problem *q, ro_error *err)
{
  *q = *p;
  if (s->mode == RO_PARETO_PARAM) return ro_problem_param_set(q, s->name, v, err);
  ro_int b = 0;
  while (b < q->nbounds && strcmp(q->bounds[b].name, s->name) != 0) b++;
  if (b == RO_MAX_BOUNDS)
    return ro_error_set(err, RO_ERR_INPUT, "%s: [constraints] has %d bounds already (allowed "
                        "%d with the epsilon bound)", p->path, RO_MAX_BOUNDS, RO_MAX_BOUNDS);
  if (b == q->nbounds) q->nbounds++, q->bounds[b].line = 0;
  snprintf(q->bounds[b].name, sizeof q->bounds[b].name, "%s", s->name);
  q->bounds[b].lo = -v, q->bounds[b].hi = v;
  return RO_OK;
}

/* max |name| over the collocation solution's points: an output, else a state. */
static double max_abs_of(const ro_colloc_traj *t, const char *name)
{
  const double *col = NULL;
  ro_int stride = 0;
  for (ro_int j = 0; j < t->ny && !col; j++)
    if (strcmp(t->y_names[j], name) == 0) col = t->y + j, stride = t->ny;
  for (ro_int j = 0; j < t->nx && !col; j++)
    if (strcmp(t->x_names[j], name) == 0) col = t->x + j, stride = t->nx;
  if (!col || t->n == 0) return NAN;
  double m = 0.0;
  for (ro_int i = 0; i < t->n; i++) m = fmax(m, fabs(col[i * stride]));
  return m;
}

/* Index of the converged point before point k, -1 if none. */
static int last_converged(const ro_pareto *f, int k)
{
  while (--k >= 0 && !(f->pt[k].error == RO_OK && f->pt[k].outcome.converged)) {}
  return k;
}

/* The secant predictor of point k's starting curve (section 17.4): the line through the
 * last two converged points' curves, at point k's value, into w->A; 0 if there are not
 * two such points. */
static int predict_curve(const ro_pareto *f, int k, ro_warm_start *w)
{
  int a = last_converged(f, k), b = a >= 0 ? last_converged(f, a) : -1;
  if (b < 0 || !f->spec.predictor || f->spec.cold) return 0;
  const ro_pareto_point *pa = &f->pt[a], *pb = &f->pt[b];
  double t = (f->pt[k].value - pa->value) / (pa->value - pb->value);
  for (ro_int i = 0; i < f->ncoef; i++) w->A[i] = pa->outcome.A[i] + t * (pa->outcome.A[i] - pb->outcome.A[i]);
  return 1;
}

/* Point k, from *warm when not NULL; a converged point's warm start replaces *warm. */
static ro_status run_point(const ro_problem *p, ro_problem *q, ro_pareto *f, int k,
                           ro_warm_start **warm)
{
  ro_pareto_point *pt = &f->pt[k];
  ro_error e;
  ro_error_clear(&e);
  double t0 = now();
  pt->value = point_value(&f->spec, k);
  ro_solve_outcome_none_(&pt->outcome);
  pt->max_abs = NAN;
  pt->warm = *warm != NULL;
  pt->error = point_problem(p, &f->spec, pt->value, q, &e);
  if (*warm) q->solver.warm_mu = RO_PARETO_WARM_MU; /* section 17.2: another problem */
  pt->l0 = q->route.l0;
  ro_design_result r;
  memset(&r, 0, sizeof r);
  /* with refinement, the neighbour's final mesh (mapped): no refinement from the first
   * mesh again; without, the problem's own mesh, the same NLP as a cold solve */
  ro_design_options opt = {.warm = *warm, .warm_mesh = q->mesh.tol > 0 ? RO_WARM_MESH_MAPPED : 0};
  ro_warm_start *from = *warm;
  double A[RO_MAX_COEF]; /* the neighbour's curve, back in *warm after a failed point */
  if (from) memcpy(A, from->A, sizeof A);
  pt->predicted = *warm && pt->error == RO_OK && predict_curve(f, k, *warm);
  if (pt->error == RO_OK) pt->error = ro_design_solve(q, &opt, NULL, NULL, &r, &e);
  if (pt->error == RO_OK) {
    ro_solve_outcome_of_(&pt->outcome, &r, f->ncoef);
    if (f->spec.mode == RO_PARETO_EPSILON) pt->max_abs = max_abs_of(&r.traj, f->spec.name);
    if (r.converged && r.warm && !f->spec.cold) ro_warm_start_free(*warm), *warm = r.warm, r.warm = NULL;
  }
  if (pt->predicted && *warm == from) memcpy(from->A, A, sizeof A);
  ro_design_result_clear(&r);
  if (pt->error != RO_OK) snprintf(pt->message, sizeof pt->message, "%s", e.msg);
  pt->wall_s = now() - t0;
  return pt->error;
}

ro_status ro_pareto_run(const ro_problem *p, const ro_pareto_spec *spec, ro_pareto_fn on_point,
                        void *ctx, ro_pareto *f, ro_error *err)
{
  memset(f, 0, sizeof *f);
  f->spec = *spec, f->ncoef = p->route.curve.ncoef;
  int n = ro_pareto_npoints(spec);
  double v;
  if (n == 0) return bad_range(spec->name, "a bad range", err);
  if (spec->mode == RO_PARETO_PARAM && ro_problem_param_get(p, spec->name, &v, err) != RO_OK)
    return err->status;
  ro_problem *q = ro_malloc(sizeof *q); /* large: not on the stack */
  if (!q) return ro_error_set(err, RO_ERR_NOMEM, "pareto: out of memory");
  ro_warm_start *warm = NULL;
  double t0 = now();
  ro_status st = RO_OK;
  for (int k = 0; k < n; k++) {
    f->npoints = k + 1;
    ro_status pst = run_point(p, q, f, k, &warm);
    if (k == 0 && pst != RO_OK) { /* bad input shows at once: no front */
      st = ro_error_set(err, pst, "%s", f->pt[0].message);
      break;
    }
    if (on_point) on_point(ctx, f, k);
    if (f->pt[k].outcome.status == RO_SOLVE_INTERRUPTED) break; /* Ctrl-C: stop the front */
  }
  ro_warm_start_free(warm);
  ro_free(q);
  f->t_total = now() - t0;
  return st;
}
