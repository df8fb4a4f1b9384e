/* Solving a validation problem by collocation from its starting guess (benchmarks.h). */
#include "bench_impl.h"
#include "railopt/alloc.h"
#include "railopt/pipeline.h"

#include <string.h>

enum { NGUESS = 201 }; /* samples of the starting guess */

/* Starting guess sampled on [s0, s1], interpolated onto the mesh into v. */
static ro_status guess(ro_colloc *c, const ro_ocp *o, const ro_benchmark *b, double *v,
                       ro_error *err)
{
  double s[NGUESS], x[NGUESS * 4], u[NGUESS * 2], p[4] = {0};
  if (o->nx > 4 || o->nu > 2) return ro_error_set(err, RO_ERR_UNSUPPORTED, "benchmark: too many states");
  for (int k = 0; k < NGUESS; k++) {
    s[k] = o->s0 + (o->s1 - o->s0) * k / (NGUESS - 1.0);
    b->guess(s[k], x + k * o->nx, u + k * (o->nu ? o->nu : 1), p);
  }
  return ro_colloc_guess(c, p, NGUESS, s, x, o->nu ? u : NULL, v, err);
}

/* The starting guess, and the derivative check there when asked (ro_ocp_solve's init). */
typedef struct init_ctx {
  const ro_ocp *o;
  const ro_benchmark *b;
  int check;
  ro_benchmark_run *out;
} init_ctx;

static ro_status init(void *ctx, ro_colloc *c, double *v, ro_error *err)
{
  init_ctx *ic = ctx;
  ro_status st = guess(c, ic->o, ic->b, v, err);
  if (st != RO_OK || !ic->check) return st;
  ic->out->deriv_checked = 1;
  return ro_nlp_check_derivatives(ro_colloc_nlp(c), v, NULL, 1e-9, &ic->out->deriv, err);
}

ro_status ro_benchmark_solve_mesh(const char *name, const ro_mesh_settings *ms,
                                  const ro_solver_settings *set, int check,
                                  ro_benchmark_run *out, ro_error *err)
{
  memset(out, 0, sizeof *out);
  ro_ocp *o = NULL;
  ro_benchmark b;
  ro_design_result r;
  memset(&r, 0, sizeof r);
  ro_status st = ro_benchmark_create(name, &o, &b, err);
  ro_solver_settings s = set ? *set : ro_solver_settings_default();
  s.progress = 0;
  init_ctx ic = {o, &b, check, out};
  if (st == RO_OK) st = ro_ocp_solve(o, ms, &s, b.kind, b.obj_output, init, &ic, &r, err);
  if (st == RO_OK) {
    out->status = r.info.status, out->iterations = r.info.iterations;
    out->objective = r.check.objective, out->defect = r.check.defect_max, out->kkt = r.info.kkt_error;
    out->p0 = o->np ? r.z[0] : 0.0;
    out->error = b.has_p_ref ? out->p0 - b.p_ref : out->objective - b.J_ref;
    out->estimate = r.estimate.error;
    out->nvar = r.sizes.nvar, out->wall_s = r.info.t_total;
    out->nintervals = r.sizes.nintervals, out->nlps = r.nmesh;
  }
  ro_design_result_clear(&r);
  ro_ocp_free(o);
  return st;
}

ro_status ro_benchmark_solve(const char *name, ro_scheme sch, double h,
                             const ro_solver_settings *set, int check, ro_benchmark_run *out,
                             ro_error *err)
{
  ro_mesh_settings ms = ro_mesh_settings_default();
  ms.scheme = sch, ms.h_max = ms.h_min = h;
  ms.tol = 0.0; /* one uniform mesh */
  return ro_benchmark_solve_mesh(name, &ms, set, check, out, err);
}
