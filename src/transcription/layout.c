/* Layout of a transcription: mesh, evaluation points, intervals, variables and rows
 * (colloc_impl.h; docs/collocation.md, "Unknowns" and "Constraints"). */
#include "colloc_impl.h"
#include "railopt/alloc.h"

#include <math.h>
#include <string.h>

/* Node is an interior breakpoint of the OCP. */
static int node_is_break(const ro_colloc *c, ro_int node)
{
  for (ro_int k = 0; k < c->ocp->nbreak; k++)
    if (c->nodes[node] == c->ocp->breaks[k]) return 1;
  return 0;
}

static int scheme_needs_f(const scheme_table *t, int j)
{
  for (int r = 0; r < t->ndef; r++)
    if (t->beta[r][j] != 0.0) return 1;
  return 0;
}

/* Evaluation point of a node seen from one side: a node that is not a breakpoint has
 * one point serving both neighbouring intervals. */
static ro_int node_point(ro_colloc *c, ro_int *left, ro_int *right, ro_int node, int side)
{
  ro_int *slot = &left[node];
  if (node_is_break(c, node) && side > 0) slot = &right[node];
  if (*slot >= 0) return *slot;
  cpoint *p = &c->pt[c->npt];
  memset(p, 0, sizeof *p);
  p->s = c->nodes[node];
  p->side = side;
  p->xv = c->node_slot[node];
  *slot = c->npt;
  return c->npt++;
}

static ro_int interior_point(ro_colloc *c, double s, ro_int xv)
{
  cpoint *p = &c->pt[c->npt];
  memset(p, 0, sizeof *p);
  p->s = s;
  p->side = 1;
  p->xv = xv;
  return c->npt++;
}

/* Intervals, state slots and evaluation points. */
static ro_status layout_points(ro_colloc *c, ro_error *err)
{
  const scheme_table *t = c->sch;
  const ro_int np = c->ocp->np, nx = c->ocp->nx;
  c->nint = c->nnode - 1;
  c->iv = ro_calloc((size_t)c->nint, sizeof *c->iv);
  c->pt = ro_calloc((size_t)(c->nint * t->npts + 1), sizeof *c->pt);
  c->node_slot = ro_malloc(sizeof(ro_int) * (size_t)c->nnode);
  ro_int *left = ro_malloc(sizeof(ro_int) * (size_t)c->nnode);
  ro_int *right = ro_malloc(sizeof(ro_int) * (size_t)c->nnode);
  if (!c->iv || !c->pt || !c->node_slot || !left || !right) {
    ro_free(left), ro_free(right);
    return ro_error_set(err, RO_ERR_NOMEM, "collocation: out of memory (%d intervals)", c->nint);
  }
  for (ro_int k = 0; k < c->nnode; k++) {
    c->node_slot[k] = np + k * nx;
    left[k] = right[k] = -1;
  }
  ro_int slot = c->nnode;
  for (ro_int k = 0; k < c->nint; k++) {
    cinterval *I = &c->iv[k];
    I->s = c->nodes[k];
    I->h = c->nodes[k + 1] - c->nodes[k];
    for (int j = 0; j < t->npts; j++) {
      int last = j == t->npts - 1;
      if (j == 0) I->xv[j] = c->node_slot[k];
      else if (last) I->xv[j] = c->node_slot[k + 1];
      else I->xv[j] = np + (slot++) * nx;
      I->pt[j] = -1;
      int nf = scheme_needs_f(t, j);
      if (!nf && t->w[j] == 0.0 && !c->interp) continue; /* the interpolant needs all */
      ro_int q;
      if (j == 0) q = node_point(c, left, right, k, +1);
      else if (last) q = node_point(c, left, right, k + 1, -1);
      else q = interior_point(c, I->s + t->c[j] * I->h, I->xv[j]);
      I->pt[j] = q;
      c->pt[q].need_f |= nf;
      c->pt[q].w += I->h * t->w[j];
    }
  }
  c->nslot = slot;
  ro_free(left);
  ro_free(right);
  return RO_OK;
}

/* Parameter dependence of points and intervals. */
static void layout_pact(ro_colloc *c)
{
  const ro_ocp *o = c->ocp;
  for (ro_int q = 0; q < c->npt; q++)
    c->pt[q].pact = o->np > 0 && (!o->p_active || o->p_active(o->data, c->pt[q].s, c->pt[q].side));
  for (ro_int k = 0; k < c->nint; k++) {
    cinterval *I = &c->iv[k];
    I->pact = 0;
    for (int j = 0; j < c->sch->npts; j++)
      if (I->pt[j] >= 0 && scheme_needs_f(c->sch, j)) I->pact |= c->pt[I->pt[j]].pact;
  }
}

/* Per term: its slack in a point's block, its rows among a point's, its tau. */
static void layout_terms(ro_colloc *c)
{
  c->nsv = c->prow = 0;
  for (int t = 0; t < c->nterm; t++) {
    ro_objective_kind k = c->tkind[t];
    c->tsv[t] = k == RO_OBJ_MEAN_ABS ? c->nsv++ : -1;
    c->trow[t] = c->prow;
    c->trows[t] = ro_colloc_term_interp(c, t) ? 1 : k == RO_OBJ_MEAN_ABS || k == RO_OBJ_MAX_ABS ? 2 : 0;
    c->prow += c->trows[t];
  }
}

/* Controls and slacks after the state slots, then one tau per max_abs term. */
static void layout_vars(ro_colloc *c)
{
  const ro_ocp *o = c->ocp;
  ro_int v = o->np + c->nslot * o->nx;
  c->nq = 0;
  for (ro_int q = 0; q < c->npt; q++) {
    c->pt[q].uv = o->nu > 0 ? v : -1;
    v += o->nu;
  }
  layout_terms(c);
  for (ro_int q = 0; q < c->npt; q++) {
    c->pt[q].sv = -1;
    if ((c->pt[q].w <= 0.0 && !c->interp) || c->obj < 0) continue;
    c->qpt[c->nq++] = q;
    if (c->nsv) c->pt[q].sv = v, v += c->nsv; /* one per mean_abs term */
  }
  for (int t = 0; t < c->nterm; t++) c->ttau[t] = c->tkind[t] == RO_OBJ_MAX_ABS ? v++ : -1;
  c->zeta = c->worst ? v++ : -1; /* the worst case's bound (section 5.7) */
  c->nvar = v;
}

static int has_path_row(const ro_colloc *c, ro_int q, ro_int k)
{
  return !(c->ocp->linear_p[k] && !c->pt[q].pact);
}

/* Rows: defects, path bounds, objective slack rows, endpoint rows. */
static ro_status layout_rows(ro_colloc *c, ro_error *err)
{
  const ro_ocp *o = c->ocp;
  ro_int row = 0;
  for (ro_int k = 0; k < c->nint; k++) {
    c->iv[k].row = row;
    row += c->sch->ndef * o->nx;
  }
  c->n_def_rows = row;
  c->row_path = row;
  ro_int npath = 0;
  for (ro_int q = 0; q < c->npt; q++)
    for (ro_int b = 0; b < c->nbnd; b++) npath += has_path_row(c, q, c->bnd[b]);
  c->path_pt = ro_malloc(sizeof(ro_int) * (size_t)(npath + 1));
  c->path_out = ro_malloc(sizeof(ro_int) * (size_t)(npath + 1));
  if (!c->path_pt || !c->path_out)
    return ro_error_set(err, RO_ERR_NOMEM, "collocation: out of memory (path rows)");
  npath = 0;
  for (ro_int q = 0; q < c->npt; q++)
    for (ro_int b = 0; b < c->nbnd; b++)
      if (has_path_row(c, q, c->bnd[b])) {
        c->path_pt[npath] = q;
        c->path_out[npath++] = c->bnd[b];
      }
  c->n_path_rows = npath;
  c->row_slack = c->row_path + npath;
  c->n_slack_rows = c->prow * c->nq;
  c->row_end = c->row_slack + c->n_slack_rows;
  c->n_end_rows = o->nlinend;
  c->row_wc = c->row_end + c->n_end_rows;
  c->n_wc_rows = c->ncomp ? c->ncomp : c->worst ? c->nterm : 0; /* composite.c, worst.c */
  c->ncon = c->row_wc + c->n_wc_rows;
  return RO_OK;
}

/* Outputs with a finite path bound. */
static ro_status layout_bounded(ro_colloc *c, ro_error *err)
{
  const ro_ocp *o = c->ocp;
  c->bnd = ro_malloc(sizeof(ro_int) * (size_t)(o->ny + 1));
  if (!c->bnd) return ro_error_set(err, RO_ERR_NOMEM, "collocation: out of memory");
  c->nbnd = 0;
  for (ro_int k = 0; k < o->ny; k++) {
    if (o->y_lo[k] > o->y_hi[k])
      return ro_error_set(err, RO_ERR_INPUT, "bound on %s: lower %g above upper %g",
                          o->y_names ? o->y_names[k] : "output", o->y_lo[k], o->y_hi[k]);
    if (isfinite(o->y_lo[k]) || isfinite(o->y_hi[k])) c->bnd[c->nbnd++] = k;
  }
  return RO_OK;
}

/* Given nodes: strictly increasing from s0 to s1 with every breakpoint. */
static ro_status take_nodes(ro_colloc *c, ro_error *err)
{
  const ro_ocp *o = c->ocp;
  ro_int n = c->ngiven;
  if (n < 2 || c->given[0] != o->s0 || c->given[n - 1] != o->s1)
    return ro_error_set(err, RO_ERR_INPUT, "mesh: %d given nodes do not span [%g, %g]", n, o->s0, o->s1);
  for (ro_int k = 1; k < n; k++)
    if (!(c->given[k] > c->given[k - 1]))
      return ro_error_set(err, RO_ERR_INPUT, "mesh: given nodes not increasing at %g", c->given[k]);
  for (ro_int b = 0, k = 0; b < o->nbreak; b++) {
    while (k < n && c->given[k] < o->breaks[b]) k++;
    if (k == n || c->given[k] != o->breaks[b])
      return ro_error_set(err, RO_ERR_INPUT, "mesh: breakpoint %g is not a given node", o->breaks[b]);
  }
  c->nodes = ro_malloc(sizeof(double) * (size_t)n);
  if (!c->nodes) return ro_error_set(err, RO_ERR_NOMEM, "mesh: out of memory (%d nodes)", n);
  memcpy(c->nodes, c->given, sizeof(double) * (size_t)n);
  c->nnode = n;
  return RO_OK;
}

ro_status ro_colloc_layout(ro_colloc *c, ro_error *err)
{
  const ro_ocp *o = c->ocp;
  ro_status st = c->given ? take_nodes(c, err)
                          : ro_mesh_build_rest(o->s0, o->s1, o->s_rest, o->breaks, o->nbreak,
                                               &c->ms, &c->nodes, &c->nnode, err);
  if (st == RO_OK) st = layout_bounded(c, err);
  if (st == RO_OK) st = layout_points(c, err);
  if (st != RO_OK) return st;
  layout_pact(c);
  c->qpt = ro_malloc(sizeof(ro_int) * (size_t)(c->npt + 1));
  if (!c->qpt) return ro_error_set(err, RO_ERR_NOMEM, "collocation: out of memory");
  layout_vars(c);
  return layout_rows(c, err);
}
