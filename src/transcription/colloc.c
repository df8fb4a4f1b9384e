/* Creation of a transcription and its NLP view, sizes, guesses and accessors
 * (transcription.h). */
#include "colloc_impl.h"
#include "polyabs.h"
#include "railopt/alloc.h"

#include <math.h>
#include <string.h>

static size_t buf_len(const ro_ocp *o)
{
  return (size_t)(o->nx + o->ny + o->nx * (o->nx + o->nu + o->np) + o->ny * (o->nx + o->nu + o->np));
}

/* One block for all point buffers, carved per point. */
static ro_status alloc_buffers(ro_colloc *c, ro_error *err)
{
  const ro_ocp *o = c->ocp;
  size_t per = buf_len(o);
  c->buf = ro_calloc((size_t)c->npt + 1, sizeof *c->buf);
  double *blk = ro_calloc(per * (size_t)c->npt + 1, sizeof(double));
  c->vcache = ro_malloc(sizeof(double) * (size_t)(c->nvar + 1));
  c->wf = ro_malloc(sizeof(double) * (size_t)(c->npt * o->nx + 1));
  c->wy = ro_malloc(sizeof(double) * (size_t)(c->npt * o->ny + 1));
  c->hwork = ro_calloc(per + ro_colloc_hess_scratch(o) + 1, sizeof(double));
  c->twork = ro_calloc(ro_colloc_term_scratch(o) + 1, sizeof(double));
  if (!c->buf || !blk || !c->vcache || !c->wf || !c->wy || !c->hwork || !c->twork) {
    ro_free(blk);
    return ro_error_set(err, RO_ERR_NOMEM, "collocation: out of memory (%d points)", c->npt);
  }
  for (ro_int q = 0; q < c->npt; q++) {
    cbuf *B = &c->buf[q];
    double *w = blk + per * (size_t)q;
    B->f = w, w += o->nx;
    B->y = w, w += o->ny;
    B->fx = w, w += o->nx * o->nx;
    B->fu = w, w += o->nx * o->nu;
    B->fp = w, w += o->nx * o->np;
    B->yx = w, w += o->ny * o->nx;
    B->yu = w, w += o->ny * o->nu;
    B->yp = w;
  }
  for (ro_int k = 0; k < c->nvar; k++) c->vcache[k] = NAN;
  return RO_OK;
}

static void fill_nlp(ro_colloc *c)
{
  ro_nlp *n = &c->nlp;
  n->n = c->nvar;
  n->m = c->ncon;
  n->nnz_jac = c->nnz_jac;
  n->nnz_hess = c->nnz_hess;
  n->bounds = ro_colloc_bounds_cb;
  n->eval_f = ro_colloc_f_cb;
  n->eval_grad_f = ro_colloc_grad_cb;
  n->eval_g = ro_colloc_g_cb;
  n->jac_structure = ro_colloc_jacs_cb;
  n->eval_jac = ro_colloc_jac_cb;
  n->hess_structure = ro_colloc_hesss_cb;
  n->eval_hess = ro_colloc_hess_cb;
  n->scaling = ro_colloc_scaling_cb;
  n->data = c;
}

static ro_status check_terms(const ro_ocp *o, ro_objective_kind kind, ro_int obj, ro_error *err);

static ro_status check_args(const ro_ocp *ocp, const ro_mesh_settings *ms,
                            ro_objective_kind kind, ro_int obj, ro_error *err)
{
  if (!ocp || !ocp->eval) return ro_error_set(err, RO_ERR_INPUT, "collocation: no problem");
  if (!ro_scheme_table(ms->scheme))
    return ro_error_set(err, RO_ERR_INPUT, "collocation: unknown scheme %d", (int)ms->scheme);
  if (kind < 0 || kind >= RO_OBJ_COUNT)
    return ro_error_set(err, RO_ERR_INPUT, "collocation: unknown objective kind %d", (int)kind);
  if (obj < -1 || obj >= ocp->ny)
    return ro_error_set(err, RO_ERR_INPUT, "collocation: objective output %d not in [0, %d)",
                        obj, ocp->ny);
  if (obj >= 0 && ocp->linear_p[obj] && kind != RO_OBJ_INTEGRAL)
    return ro_error_set(err, RO_ERR_UNSUPPORTED, "collocation: objective on a geometry output");
  ro_status st = obj >= 0 ? check_terms(ocp, kind, obj, err) : RO_OK;
  return st == RO_OK ? ro_colloc_term_check(ocp, err) : st;
}

/* Term t's kind: its own (ocp.h obj_kind) or the transcription's. */
static int term_kind(const ro_ocp *o, ro_objective_kind kind, ro_int t)
{
  return o->obj_kind[t] > 0 ? o->obj_kind[t] - 1 : (int)kind;
}

/* The weighted terms (ocp.h obj_nterm): outputs of the OCP, first = obj, weights > 0,
 * known kinds; every kind but integral on an output that depends on the states. */
static ro_status check_terms(const ro_ocp *o, ro_objective_kind kind, ro_int obj, ro_error *err)
{
  if (o->obj_nterm == 0) return RO_OK;
  if (o->obj_nterm < 0 || o->obj_nterm > RO_OCP_MAX_OBJ_TERMS || o->obj_out[0] != obj)
    return ro_error_set(err, RO_ERR_INPUT, "collocation: %d objective terms, the first on output "
                        "%d (allowed: 1 to %d, the first the objective output %d)",
                        (int)o->obj_nterm, (int)o->obj_out[0], RO_OCP_MAX_OBJ_TERMS, (int)obj);
  for (ro_int t = 0; t < o->obj_nterm; t++) {
    int k = term_kind(o, kind, t);
    int w0 = o->obj_ncomp > 0 && !o->obj_worst && k == RO_OBJ_MAX_ABS; /* weight 0 allowed */
    if (o->obj_out[t] < 0 || o->obj_out[t] >= o->ny || !(o->obj_weight[t] > 0 || (w0 && o->obj_weight[t] == 0)) || k < 0 ||
        k >= RO_OBJ_COUNT || (o->linear_p[o->obj_out[t]] && k != RO_OBJ_INTEGRAL))
      return ro_error_set(err, RO_ERR_INPUT, "collocation: objective term %d: output %d, weight "
                          "%g, kind %d (allowed: a state-dependent output in [0, %d), weight > "
                          "0, a kind in [0, %d))", (int)t, (int)o->obj_out[t],
                          o->obj_weight[t], k, (int)o->ny, RO_OBJ_COUNT);
  }
  return ro_colloc_comp_check(o, err);
}

/* c->nterm, tout, tkind, tw, tl from the OCP's terms or the one output obj. */
static void set_terms(ro_colloc *c, ro_objective_kind kind, ro_int obj)
{
  const ro_ocp *o = c->ocp;
  c->nterm = obj < 0 ? 0 : o->obj_nterm > 0 ? (int)o->obj_nterm : 1;
  c->tout[0] = obj, c->tw[0] = 1.0, c->tkind[0] = kind;
  for (int t = 0; o->obj_nterm > 0 && t < c->nterm; t++)
    c->tout[t] = o->obj_out[t], c->tw[t] = o->obj_weight[t],
    c->tkind[t] = (ro_objective_kind)term_kind(o, kind, t);
  for (int t = 0; t < c->nterm; t++) {
    int mean = c->tkind[t] == RO_OBJ_MEAN_ABS || c->tkind[t] == RO_OBJ_MEAN_SQUARE;
    c->tl[t] = c->tw[t] / (mean ? o->s1 - o->s0 : 1.0);
    c->interp |= c->tkind[t] == RO_OBJ_MEAN_ABS;
  }
}

ro_status ro_colloc_create(const ro_ocp *ocp, const ro_mesh_settings *ms,
                           ro_objective_kind kind, ro_int obj, ro_colloc **out,
                           ro_error *err)
{
  return ro_colloc_create_on_nodes(ocp, ms, NULL, 0, kind, obj, out, err);
}

ro_status ro_colloc_create_on_nodes(const ro_ocp *ocp, const ro_mesh_settings *ms,
                                    const double *nodes, ro_int nnodes,
                                    ro_objective_kind kind, ro_int obj, ro_colloc **out,
                                    ro_error *err)
{
  *out = NULL;
  ro_status st = check_args(ocp, ms, kind, obj, err);
  if (st != RO_OK) return st;
  ro_colloc *c = ro_calloc(1, sizeof *c);
  if (!c) return ro_error_set(err, RO_ERR_NOMEM, "collocation: out of memory");
  c->ocp = ocp;
  c->ms = *ms;
  c->scheme = ms->scheme;
  c->sch = ro_scheme_table(ms->scheme);
  c->obj = obj;
  set_terms(c, kind, obj);
  c->worst = obj >= 0 && ocp->obj_worst;
  c->ncomp = obj >= 0 && ocp->obj_nterm > 0 ? ocp->obj_ncomp : 0;
  c->L = ocp->s1 - ocp->s0;
  c->given = nodes, c->ngiven = nnodes;
  c->hess_central = 1;
  c->hess_how = RO_COLLOC_HESS_EXACT;
  c->hess_ocp = ocp->hess && ocp->pat_hess && !ocp->hess_by_differences;
  c->interp &= ro_abs_quad_resolve(ms->abs_quad, ms->scheme) == RO_ABS_INTERPOLANT;
  ro_poly_lagrange(c->sch->c, c->sch->npts, c->lagM);
  ro_colloc_interp_setup(c);
  st = ro_colloc_layout(c, err);
  if (st == RO_OK) st = ro_colloc_patterns(c, err);
  if (st == RO_OK) st = alloc_buffers(c, err);
  if (st == RO_OK) st = ro_colloc_obj_setup(c, err);
  if (st != RO_OK) {
    ro_colloc_free(c);
    return st;
  }
  c->given = NULL;
  fill_nlp(c);
  *out = c;
  return RO_OK;
}

void ro_colloc_free(ro_colloc *c)
{
  if (!c) return;
  ro_free(c->nodes), ro_free(c->iv), ro_free(c->pt), ro_free(c->node_slot);
  ro_free(c->bnd), ro_free(c->path_pt), ro_free(c->path_out), ro_free(c->qpt);
  for (int t = 0; t < 4; t++) ro_free(c->dpat[t].row), ro_free(c->dpat[t].col);
  csr *rows[] = {&c->yx_rows, &c->yu_rows, &c->yp_rows};
  for (int k = 0; k < 3; k++) ro_free(rows[k]->ptr), ro_free(rows[k]->col);
  ro_free(c->jrow), ro_free(c->jcol);
  ro_colloc_hess_pattern_free(c);
  if (c->buf) ro_free(c->buf[0].f);
  ro_free(c->buf), ro_free(c->vcache), ro_free(c->wf), ro_free(c->wy), ro_free(c->hwork);
  ro_free(c->twork), ro_free(c->wc_ptr), ro_free(c->wc_col), ro_free(c->wc_g);
  ro_free(c);
}

const ro_nlp *ro_colloc_nlp(const ro_colloc *c) { return &c->nlp; }

ro_status ro_colloc_set_hessian(ro_colloc *c, ro_colloc_hessian how, ro_error *err)
{
  const ro_ocp *o = c->ocp;
  int has = o->hess && o->pat_hess;
  if (how < RO_COLLOC_HESS_EXACT || how > RO_COLLOC_HESS_FORWARD)
    return ro_error_set(err, RO_ERR_INPUT, "collocation: unknown Hessian method %d", (int)how);
  if (how == RO_COLLOC_HESS_OCP && !has)
    return ro_error_set(err, RO_ERR_INPUT, "collocation: %s has no second-order callback (hess)",
                        o->name);
  int use = how == RO_COLLOC_HESS_OCP ||
            (how == RO_COLLOC_HESS_EXACT && has && !o->hess_by_differences);
  c->hess_how = how;
  c->hess_central = how != RO_COLLOC_HESS_FORWARD;
  if (use == c->hess_ocp) return RO_OK;
  c->hess_ocp = use;
  return ro_colloc_hess_pattern(c, err);
}

ro_colloc_hessian ro_colloc_hessian_for(ro_hessian h)
{
  if (h == RO_HESSIAN_DIFFERENCES) return RO_COLLOC_HESS_CENTRAL;
  return h == RO_HESSIAN_FORWARD ? RO_COLLOC_HESS_FORWARD : RO_COLLOC_HESS_EXACT;
}

const char *ro_colloc_hessian_method(const ro_colloc *c)
{
  if (c->hess_ocp) return c->ocp->hess_by_differences ? "model-differences" : "exact";
  return c->hess_central ? "differences" : "forward";
}

void ro_colloc_get_sizes(const ro_colloc *c, ro_colloc_sizes *sz)
{
  sz->nintervals = c->nint;
  sz->nnodes = c->nnode;
  sz->npoints = c->npt;
  sz->nvar = c->nvar;
  sz->ncon = c->ncon;
  sz->nnz_jac = c->nnz_jac;
  sz->nnz_hess = c->nnz_hess;
}

const double *ro_colloc_nodes(const ro_colloc *c) { return c->nodes; }

void ro_colloc_get_params(const ro_colloc *c, const double *v, double *p)
{
  memcpy(p, v, sizeof(double) * (size_t)c->ocp->np);
}

int ro_colloc_get_point(ro_colloc *c, const double *v, ro_int k, double *s, int *side,
                        double *x, double *u, double *y)
{
  const ro_ocp *o = c->ocp;
  const cpoint *P = &c->pt[k];
  *s = P->s;
  *side = P->side;
  memcpy(x, v + P->xv, sizeof(double) * (size_t)o->nx);
  if (u && o->nu) memcpy(u, v + P->uv, sizeof(double) * (size_t)o->nu);
  if (!y) return 0;
  return o->eval(o->data, P->s, P->side, v + P->xv, o->nu ? v + P->uv : NULL, v,
                 c->hwork, y, NULL, NULL, NULL, NULL, NULL, NULL);
}
