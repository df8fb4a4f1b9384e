/* What the plain simulation (sim.c) and the one with sensitivities (sim_sens*.c) share:
 * validation, the work arrays and the outputs by kind, failure messages, CVODES's error
 * handler and the guard against a stalled root (sim_impl.h; docs/simulation.md). */
#include "sim_impl.h"
#include "railopt/sim_sens.h"
#include "railopt/alloc.h"

#include <cvodes/cvodes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

double ro_sim_now_(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

ro_status ro_sim_check_(const ro_model *m, const ro_route *r, const ro_sim_settings *set,
                        int with_output, ro_error *err)
{
  ro_status st = ro_route_check(r, err);
  if (st != RO_OK) return st;
  if (!(set->rtol >= 1e-14 && set->rtol <= 1e-2))
    return ro_error_set(err, RO_ERR_INPUT, "simulation: rtol = %g (allowed [1e-14, 1e-2])",
                        set->rtol);
  if (!(set->atol >= 0) || (with_output && !(set->ds_out >= 0)) || set->max_steps < 1 ||
      !(set->s_end >= 0))
    return ro_error_set(err, RO_ERR_INPUT,
                        "simulation: atol, ds_out, s_end must be >= 0 and max_steps >= 1");
  if (set->max_order < 0 || set->max_order > 5)
    return ro_error_set(err, RO_ERR_INPUT, "simulation: max_order = %d (allowed 0..5, "
                        "0: the default %d)", set->max_order, RO_SIM_MAX_ORDER_DEFAULT);
  double amax = 0;
  for (ro_int j = 0; j < m->npos; j++) amax = fmax(amax, m->offsets[j]);
  if (r->Ls < amax)
    return ro_error_set(err, RO_ERR_INPUT,
                        "simulation: straight Ls = %g m is shorter than the vehicle's front "
                        "offset %g m: the rest state x = 0 is not an equilibrium at s = 0 "
                        "(allowed Ls >= %g)", r->Ls, amax, amax);
  return RO_OK;
}

/* Outputs grouped by kind (sim_kinds): a counting pass, then a stable fill. */
static ro_status kinds_setup(const ro_model *m, sim_kinds *k)
{
  ro_int count[RO_OUT_KIND_COUNT] = {0}, next[RO_OUT_KIND_COUNT];
  k->idx = ro_calloc((size_t)m->ny + 1, sizeof *k->idx);
  if (!k->idx) return RO_ERR_NOMEM;
  for (ro_int i = 0; i < m->ny; i++) {
    unsigned kind = m->output_kind ? m->output_kind[i] : RO_OUT_OTHER;
    count[kind < RO_OUT_KIND_COUNT ? kind : RO_OUT_OTHER]++;
  }
  k->first[0] = 0;
  for (int q = 0; q < RO_OUT_KIND_COUNT; q++) {
    k->first[q + 1] = k->first[q] + count[q];
    next[q] = k->first[q];
  }
  for (ro_int i = 0; i < m->ny; i++) {
    unsigned kind = m->output_kind ? m->output_kind[i] : RO_OUT_OTHER;
    k->idx[next[kind < RO_OUT_KIND_COUNT ? kind : RO_OUT_OTHER]++] = i;
  }
  return RO_OK;
}

ro_status ro_sim_ctx_alloc_(sim_ctx *c)
{
  const ro_model *m = c->m;
  size_t nx = (size_t)m->nx, ny = (size_t)m->ny, ng = (size_t)m->ng;
  c->g = ro_calloc(ng, sizeof(double));
  c->dg = ro_calloc(ng, sizeof(double));
  c->f = ro_calloc(nx, sizeof(double));
  c->y = ro_calloc(ny, sizeof(double));
  c->fx = ro_calloc(nx * nx, sizeof(double));
  c->yx = ro_calloc(ny * nx, sizeof(double));
  c->yg = ro_calloc(ny * ng, sizeof(double));
  c->yd = ro_calloc(ny, sizeof(double));
  c->cache.x = ro_calloc(nx, sizeof(double));
  c->cache.what = SIM_CACHE_NONE;
  if (!c->g || !c->dg || !c->f || !c->y || !c->fx || !c->yx || !c->yg || !c->yd ||
      !c->cache.x)
    return RO_ERR_NOMEM;
  return kinds_setup(m, &c->kinds);
}

void ro_sim_ctx_free_(sim_ctx *c)
{
  ro_free(c->g), ro_free(c->dg), ro_free(c->f), ro_free(c->y), ro_free(c->fx);
  ro_free(c->yx), ro_free(c->yg), ro_free(c->yd), ro_free(c->cache.x);
  ro_free(c->kinds.idx), ro_free(c->roots.ext), ro_free(c->roots.dir);
  ro_csc_free(c->klu);
}

void ro_sim_cv_error_(int code, const char *module, const char *fn, char *msg, void *data)
{
  sim_ctx *c = data;
  (void)module;
  snprintf(c->cv_msg, sizeof c->cv_msg, "%s (flag %d): %s", fn, code, msg);
}

/* Both results' messages have the length ro_sim_fail_ writes. */
_Static_assert(sizeof(((ro_sim_result *)0)->message) == RO_SIM_MSG_LEN, "message length");
_Static_assert(sizeof(((ro_sim_sens_result *)0)->message) == RO_SIM_MSG_LEN, "message length");

int ro_sim_fail_(const sim_outcome *o, double s, const char *fmt, const char *what)
{
  *o->ok = 0;
  *o->s_fail = s;
  snprintf(o->msg, RO_SIM_MSG_LEN, fmt, s, what);
  return 1;
}

int ro_sim_cv_failed_(const sim_outcome *o, const sim_ctx *c, double s, int flag)
{
  if (c->bad_eval)
    return ro_sim_fail_(o, c->bad_s, "non-finite model value at s = %.4f m%s",
                        ": state or output not finite, integration stopped");
  char *name = CVodeGetReturnFlagName(flag);  /* malloc'ed by SUNDIALS, failures only */
  ro_sim_fail_(o, s, "CVODES failed at s = %.4f m: %.200s",
               c->cv_msg[0] ? c->cv_msg : (name ? name : "unknown flag"));
  free(name);
  return 1;
}

void ro_sim_guard_init_(sim_root_guard *g)
{
  g->s = -HUGE_VAL;
  g->same = 0;
}

int ro_sim_guard_stalled_(sim_root_guard *g, const sim_outcome *o, double s)
{
  g->same = s == g->s ? g->same + 1 : 0;
  g->s = s;
  if (g->same <= RO_SIM_MAX_SAME_ROOT) return 0;
  return ro_sim_fail_(o, s, "root finding stalled at s = %.6f m%s",
                      ": the same root was returned repeatedly");
}

int ro_sim_needs_third_(const ro_model *m, ro_int r)
{
  for (ro_int j = 0; j < m->npos; j++)
    if (ro_csc_has(m->pat_yg, r, j * RO_GS_N + RO_GS_DDK) ||
        ro_csc_has(m->pat_yg, r, j * RO_GS_N + RO_GS_DDPHI))
      return 1;
  return 0;
}
