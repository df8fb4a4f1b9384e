/* Any OCP (a validation problem) through the same sequence of NLPs as a design solve:
 * slacks first, the interpolant of |y|, refinement to mesh_tol with warm starts
 * (pipeline.h; docs/collocation.md section 13). */
#include "solve_impl.h"
#include "railopt/alloc.h"
#include "railopt/benchmarks.h"

#include <math.h>
#include <string.h>

static ro_status first_nlp(solve_ctx *c, const ro_mesh_settings *ms, ro_ocp_init_fn init,
                           void *init_ctx, ro_error *err)
{
  c->ms = ro_solve_first_mesh(ms);
  c->ms.abs_quad = ro_solve_first_abs(NULL);
  ro_status st = ro_colloc_create(c->ocp, &c->ms, c->kind, c->obj, &c->col, err);
  if (st == RO_OK) st = ro_solve_set_hessian(c, err);
  if (st == RO_OK) st = ro_solve_alloc_point(c, err);
  if (st == RO_OK) st = init(init_ctx, c->col, c->v, err);
  return st;
}

ro_status ro_ocp_solve(ro_ocp *ocp, const ro_mesh_settings *ms, const ro_solver_settings *set,
                       ro_objective_kind kind, ro_int obj, ro_ocp_init_fn init, void *init_ctx,
                       ro_design_result *res, ro_error *err)
{
  solve_ctx c;
  memset(&c, 0, sizeof c);
  memset(res, 0, sizeof *res);
  res->objective_sim = res->objective_rel_diff = NAN;
  c.ocp = ocp, c.mesh = ms, c.solver = set, c.kind = kind, c.obj = obj;
  ro_status st = first_nlp(&c, ms, init, init_ctx, err);
  if (st == RO_OK) st = ro_solve_mesh(&c, 0, res, err);
  if (st == RO_OK) st = ro_colloc_verify(c.col, c.v, &res->check, err);
  if (st == RO_OK) {
    res->converged = res->info.status == RO_SOLVE_CONVERGED;
    res->objective = res->check.objective;
    res->nz = ocp->np < RO_MAX_COEF ? ocp->np : RO_MAX_COEF;
    memcpy(res->z, c.v, sizeof(double) * (size_t)res->nz);
  }
  ro_free(c.v);
  ro_colloc_free(c.col);
  return st;
}

/* The starting guess of validation problem b on the first mesh (ro_ocp_solve's init). */
static ro_status bench_guess(void *ctx, ro_colloc *c, double *v, ro_error *err)
{
  const ro_benchmark *b = ((const void *const *)ctx)[0];
  const ro_ocp *o = ((const void *const *)ctx)[1];
  return ro_benchmark_guess(c, o, b, v, err);
}

static void bench_result(const ro_design_result *r, const ro_ocp *o, const ro_benchmark *b,
                         ro_benchmark_run *out)
{
  out->status = r->info.status, out->iterations = r->info.iterations;
  out->objective = r->check.objective, out->defect = r->check.defect_max;
  out->kkt = r->info.kkt_error, out->p0 = o->np ? r->z[0] : 0.0;
  out->error = b->has_p_ref ? out->p0 - b->p_ref : out->objective - b->J_ref;
  out->estimate = r->estimate.error, out->nvar = r->sizes.nvar, out->wall_s = r->info.t_total;
  out->nintervals = r->sizes.nintervals, out->nlps = r->nmesh;
  out->nestimates = r->nestimates;
}

ro_status ro_benchmark_solve_refined(const char *name, const ro_mesh_settings *ms,
                                     const ro_solver_settings *set, ro_benchmark_run *out,
                                     ro_error *err)
{
  memset(out, 0, sizeof *out);
  ro_ocp *o = NULL;
  ro_benchmark b;
  ro_design_result r;
  memset(&r, 0, sizeof r);
  ro_status st = ro_benchmark_create(name, &o, &b, err);
  ro_solver_settings s = set ? *set : ro_solver_settings_default();
  s.progress = 0;
  const void *ctx[2] = {&b, o};
  if (st == RO_OK) st = ro_ocp_solve(o, ms, &s, b.kind, b.obj_output, bench_guess, ctx, &r, err);
  if (st == RO_OK) bench_result(&r, o, &b, out);
  ro_design_result_clear(&r);
  ro_ocp_free(o);
  return st;
}
