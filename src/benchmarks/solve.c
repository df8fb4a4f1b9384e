/* Solving a validation problem by collocation from its starting guess (benchmarks.h). */
#include "bench_impl.h"
#include "railopt/alloc.h"

#include <string.h>

enum { NGUESS = 201 }; /* samples of the starting guess */

ro_status ro_benchmark_guess(ro_colloc *c, const ro_ocp *o, const ro_benchmark *b, double *v,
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

static ro_status solve_on(ro_colloc *c, const ro_ocp *o, const ro_benchmark *b,
                          const ro_solver_settings *set, int check, ro_benchmark_run *out,
                          ro_error *err)
{
  const ro_nlp *nlp = ro_colloc_nlp(c);
  double *v = ro_malloc(sizeof(double) * (size_t)(nlp->n + 1));
  if (!v) return ro_error_set(err, RO_ERR_NOMEM, "benchmark: out of memory");
  ro_status st = ro_benchmark_guess(c, o, b, v, err);
  if (st == RO_OK && check) {
    out->deriv_checked = 1;
    st = ro_nlp_check_derivatives(nlp, v, NULL, 1e-9, &out->deriv, err);
  }
  ro_solver_settings s = set ? *set : ro_solver_settings_default();
  s.progress = 0;
  ro_solve_info info;
  ro_colloc_check chk;
  memset(&info, 0, sizeof info);
  if (st == RO_OK) st = ro_solver_solve(nlp, &s, v, NULL, NULL, NULL, NULL, NULL, &info, err);
  if (st == RO_OK) st = ro_colloc_verify(c, v, &chk, err);
  if (st == RO_OK) {
    out->status = info.status, out->iterations = info.iterations;
    out->objective = chk.objective, out->defect = chk.defect_max, out->kkt = info.kkt_error;
    out->p0 = o->np ? v[0] : 0.0;
    out->error = b->has_p_ref ? out->p0 - b->p_ref : out->objective - b->J_ref;
    out->nvar = nlp->n, out->wall_s = info.t_total;
  }
  ro_solve_info_clear(&info);
  ro_free(v);
  return st;
}

ro_status ro_benchmark_solve(const char *name, ro_scheme sch, double h,
                             const ro_solver_settings *set, int check, ro_benchmark_run *out,
                             ro_error *err)
{
  memset(out, 0, sizeof *out);
  ro_ocp *o = NULL;
  ro_benchmark b;
  ro_colloc *c = NULL;
  ro_status st = ro_benchmark_create(name, &o, &b, err);
  ro_mesh_settings ms = ro_mesh_settings_default();
  ms.scheme = sch, ms.h_max = ms.h_min = h;
  if (st == RO_OK) st = ro_colloc_create(o, &ms, b.kind, b.obj_output, &c, err);
  if (st == RO_OK && set) st = ro_colloc_set_hessian(c, ro_colloc_hessian_for(set->hessian), err);
  if (st == RO_OK) st = solve_on(c, o, &b, set, check, out, err);
  ro_colloc_free(c);
  ro_ocp_free(o);
  return st;
}
