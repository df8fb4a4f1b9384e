/* Multi-start (pipeline.h, ro_design_multistart; docs/collocation.md section 16): one
 * solve from each starting curve, the best converged optimum kept in full, the converged
 * optima clustered into distinct local optima. */
#include "pipeline/pipeline_impl.h"
#include "railopt/alloc.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int ro_multistart_same(double Ja, const double *A, double Jb, const double *B, ro_int n)
{
  if (!(fabs(Ja - Jb) <= RO_MULTISTART_OBJ_RTOL * fmax(fabs(Ja), fabs(Jb)))) return 0;
  double d = 0.0, size = 1.0;
  for (ro_int i = 0; i < n; i++) d = fmax(d, fabs(A[i] - B[i])), size = fmax(size, fabs(B[i]));
  return d <= RO_MULTISTART_COEF_RTOL * size;
}

/* Keep r as ms->result if it is the first result or better than the kept one (a
 * converged start over an unconverged one, then the lower objective); else free it. */
static void keep_best(ro_multistart *ms, int k, int have, ro_design_result *r)
{
  const ro_solve_outcome *o = &ms->start[k].outcome;
  int better = !have || (o->converged && (ms->best < 0 ||
                                          o->objective < ms->start[ms->best].outcome.objective));
  if (!better) {
    ro_design_result_clear(r);
    return;
  }
  if (have) ro_design_result_clear(&ms->result);
  ms->result = *r;
  if (o->converged) ms->best = k;
}

/* Start k: its curve, its solve (q: room for the problem of the start).  *have:
 * ms->result holds a result. */
static void run_start(const ro_problem *p, ro_problem *q, int k, unsigned long long *rng,
                      ro_multistart *ms, ro_progress_fn progress, void *ctx, int *have)
{
  ro_multistart_start *st = &ms->start[k];
  ro_error e;
  ro_error_clear(&e);
  double t0 = now();
  ro_solve_outcome_none_(&st->outcome);
  st->error = ro_multistart_draw_(p, k, rng, st, &e);
  if (st->error == RO_OK) {
    *q = *p;
    q->initial = RO_INIT_COEFFICIENTS;
    memcpy(q->route.curve.A, st->A0, sizeof(double) * (size_t)q->route.curve.ncoef);
    ro_design_result r;
    st->error = ro_design_solve(q, NULL, progress, ctx, &r, &e);
    if (st->error == RO_OK) ro_solve_outcome_of_(&st->outcome, &r, ms->ncoef);
    if (st->error == RO_OK) keep_best(ms, k, *have, &r);
    else ro_design_result_clear(&r);
    *have |= st->error == RO_OK;
  }
  if (st->error != RO_OK) snprintf(st->message, sizeof st->message, "%s", e.msg);
  st->wall_s = now() - t0;
}

/* Clusters of the converged starts: each joins the first cluster whose first member
 * it matches (ro_multistart_same), then the clusters are numbered 1, 2, ... by
 * ascending objective of their first member. */
static void cluster(ro_multistart *ms)
{
  int first[RO_MULTISTART_MAX], nc = 0;
  for (int k = 0; k < ms->nstarts; k++) {
    ro_multistart_start *s = &ms->start[k];
    const ro_solve_outcome *o = &s->outcome;
    s->cluster = 0;
    if (!o->converged) continue;
    for (int c = 0; c < nc && !s->cluster; c++) {
      const ro_solve_outcome *f = &ms->start[first[c]].outcome;
      if (ro_multistart_same(o->objective, o->A, f->objective, f->A, ms->ncoef)) s->cluster = c + 1;
    }
    if (!s->cluster) first[nc] = k, s->cluster = ++nc;
  }
  int rank[RO_MULTISTART_MAX + 1];
  for (int c = 0; c < nc; c++) {
    double Jc = ms->start[first[c]].outcome.objective;
    rank[c + 1] = 1;
    for (int d = 0; d < nc; d++) {
      double Jd = ms->start[first[d]].outcome.objective;
      rank[c + 1] += Jd < Jc || (Jd == Jc && d < c);
    }
  }
  for (int k = 0; k < ms->nstarts; k++)
    if (ms->start[k].cluster) ms->start[k].cluster = rank[ms->start[k].cluster];
  ms->nclusters = nc;
}

ro_status ro_design_multistart(const ro_problem *p, int nstarts, unsigned long long seed,
                               ro_progress_fn progress, void *progress_ctx,
                               ro_multistart_fn on_start, void *start_ctx,
                               ro_multistart *ms, ro_error *err)
{
  memset(ms, 0, sizeof *ms);
  ms->best = -1;
  if (nstarts < 1 || nstarts > RO_MULTISTART_MAX)
    return ro_error_set(err, RO_ERR_INPUT, "multi-start: %d starts (allowed 1 .. %d)",
                        nstarts, RO_MULTISTART_MAX);
  if (p->length_free)
    return ro_error_set(err, RO_ERR_UNSUPPORTED, "%s: [route] length = free: multi-start is "
                        "not supported with a free length (allowed: a number or rule)", p->path);
  if (p->route.curve.family != RO_FAM_POLY)
    return ro_error_set(err, RO_ERR_INPUT, "%s: [curve] family = %s: multi-start needs "
                        "family = polynomial (allowed: polynomial)", p->path,
                        ro_family_name(p->route.curve.family));
  ro_problem *q = ro_malloc(sizeof *q); /* large: not on the stack */
  if (!q) return ro_error_set(err, RO_ERR_NOMEM, "multi-start: out of memory");
  ms->seed = seed, ms->ncoef = p->route.curve.ncoef;
  unsigned long long rng = seed;
  double t0 = now();
  int have = 0;
  for (int k = 0; k < nstarts; k++) {
    ms->nstarts = k + 1;
    run_start(p, q, k, &rng, ms, progress, progress_ctx, &have);
    if (on_start) on_start(start_ctx, ms, k);
    if (ms->start[k].outcome.status == RO_SOLVE_INTERRUPTED) break; /* Ctrl-C: stop all */
  }
  ro_free(q);
  cluster(ms);
  ms->t_total = now() - t0;
  if (!have)
    return ro_error_set(err, ms->start[0].error, "%s", ms->start[0].message);
  return RO_OK;
}

void ro_multistart_clear(ro_multistart *ms)
{
  if (ms) ro_design_result_clear(&ms->result);
}
