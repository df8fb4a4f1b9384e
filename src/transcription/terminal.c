/* The terminal (Mayer) cost phi(x(s1), p) of an OCP in the transcription
 * (docs/collocation.md section 5.5).  x(s1) is the state slot of the last mesh node, p
 * the first np variables, so phi adds to the objective, its gradient enters those
 * nx + np entries, and its Hessian (obj_factor times the OCP's terminal Hessian over
 * W = (x1, p)) is appended after the objective's own triplets: its (x1, x1) entries
 * repeat triplets of the last point's block and its (p, p) entries those of the shared
 * p block, which the solver sums (Ipopt adds repeated triplets). */
#include "colloc_impl.h"
#include "railopt/alloc.h"

#include <string.h>

/* NLP variable of entry k of W = (x1, p). */
static ro_int w_var(const ro_colloc *c, ro_int k)
{
  const ro_ocp *o = c->ocp;
  return k < o->nx ? c->node_slot[c->nnode - 1] + k : k - o->nx;
}

ro_status ro_colloc_term_check(const ro_ocp *o, ro_error *err)
{
  if (!o->terminal) return RO_OK;
  ro_int nw = o->nx + o->np;
  const ro_csc *H = o->pat_terminal;
  if (!H || H->m != nw || H->n != nw)
    return ro_error_set(err, RO_ERR_INPUT, "collocation: the terminal cost needs its %d x %d "
                        "Hessian pattern pat_terminal", nw, nw);
  for (ro_int j = 0; j < nw; j++)
    for (ro_int e = H->p[j]; e < H->p[j + 1]; e++)
      if (H->i[e] < j || H->i[e] >= nw)
        return ro_error_set(err, RO_ERR_INPUT, "collocation: pat_terminal entry (%d, %d) is "
                            "not in the lower triangle", H->i[e], j);
  return RO_OK;
}

size_t ro_colloc_term_scratch(const ro_ocp *o)
{
  return o->terminal ? (size_t)(o->nx + o->np + o->pat_terminal->p[o->nx + o->np]) : 0;
}

static int term_eval(ro_colloc *c, const double *v, double *phi, double *gx, double *gp,
                     double *H)
{
  const ro_ocp *o = c->ocp;
  int r = o->terminal(o->terminal_data, v + c->node_slot[c->nnode - 1], v, phi, gx, gp, H);
  if (r) c->eval_error = r;
  return r;
}

int ro_colloc_term_value(ro_colloc *c, const double *v, double *phi)
{
  *phi = 0.0;
  return c->ocp->terminal ? term_eval(c, v, phi, NULL, NULL, NULL) : 0;
}

int ro_colloc_term_grad(ro_colloc *c, const double *v, double *g)
{
  const ro_ocp *o = c->ocp;
  if (!o->terminal) return 0;
  double phi, *gw = c->twork;
  if (term_eval(c, v, &phi, gw, gw + o->nx, NULL)) return 1;
  for (ro_int k = 0; k < o->nx + o->np; k++) g[w_var(c, k)] += gw[k];
  return 0;
}

ro_int ro_colloc_term_hess_walk(ro_colloc *c, ro_int n)
{
  const ro_ocp *o = c->ocp;
  c->hess_term = n;
  if (!o->terminal) return n;
  const ro_csc *H = o->pat_terminal;
  for (ro_int j = 0; j < H->n; j++)
    for (ro_int e = H->p[j]; e < H->p[j + 1]; e++, n++) {
      ro_int a = w_var(c, H->i[e]), b = w_var(c, j);
      if (c->hrow) c->hrow[n] = a > b ? a : b, c->hcol[n] = a > b ? b : a;
    }
  return n;
}

int ro_colloc_term_hess(ro_colloc *c, const double *v, double obj_factor, double *val)
{
  const ro_ocp *o = c->ocp;
  if (!o->terminal) return 0;
  ro_int nw = o->nx + o->np, nh = o->pat_terminal->p[nw];
  double phi, *H = c->twork + nw;
  if (term_eval(c, v, &phi, NULL, NULL, H)) return 1;
  for (ro_int e = 0; e < nh; e++) val[c->hess_term + e] = obj_factor * H[e];
  return 0;
}
