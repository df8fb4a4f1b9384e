/* Names of a transcription's variables and rows (transcription.h): what a derivative
 * check reports (docs/collocation.md, "Unknowns", "Constraints" and section 6). */
#include "colloc_impl.h"

#include <math.h>
#include <stdio.h>

/* Name k of names (NULL: prefix and index). */
static const char *nm(const char *const *names, ro_int k, const char *prefix, char *buf,
                      size_t len)
{
  if (names && names[k]) return names[k];
  snprintf(buf, len, "%s%d", prefix, (int)k + 1);
  return buf;
}

/* Position of a state slot: a node, or an interior scheme point of an interval. */
static double slot_s(const ro_colloc *c, ro_int slot)
{
  if (slot < c->nnode) return c->nodes[slot];
  ro_int v = c->ocp->np + slot * c->ocp->nx;
  for (ro_int k = 0; k < c->nint; k++)
    for (int j = 1; j + 1 < c->sch->npts; j++)
      if (c->iv[k].xv[j] == v) return c->iv[k].s + c->sch->c[j] * c->iv[k].h;
  return NAN;
}

/* The evaluation point whose control or slack variable is j (-1 if none). */
static ro_int point_of(const ro_colloc *c, ro_int j, int slack)
{
  for (ro_int q = 0; q < c->npt; q++) {
    const cpoint *p = &c->pt[q];
    if (slack ? p->sv >= 0 && j >= p->sv && j < p->sv + c->nsv : (p->uv >= 0 && j >= p->uv && j < p->uv + c->ocp->nu)) return q;
  }
  return -1;
}

/* A max_abs term's bound tau, or a variable of no kind. */
static void max_abs_name(const ro_colloc *c, ro_int j, char *buf, size_t len)
{
  for (int t = 0; t < c->nterm; t++)
    if (c->ttau[t] == j) {
      snprintf(buf, len, "max-abs bound tau of term %d", t + 1);
      return;
    }
  if (j == c->zeta) snprintf(buf, len, "worst-case bound zeta");
  else snprintf(buf, len, "variable %d", (int)j);
}

void ro_colloc_var_name(const ro_colloc *c, ro_int j, char *buf, size_t len)
{
  const ro_ocp *o = c->ocp;
  char t[24];
  ro_int nst = o->np + c->nslot * o->nx;
  ro_int q = j >= nst ? point_of(c, j, 0) : -1, qs = j >= nst ? point_of(c, j, 1) : -1;
  if (j < 0 || j >= c->nvar) snprintf(buf, len, "variable %d (none)", (int)j);
  else if (j < o->np) snprintf(buf, len, "parameter %s", nm(o->p_names, j, "p", t, sizeof t));
  else if (j < nst)
    snprintf(buf, len, "state %s at s = %.6g m",
             nm(o->x_names, (j - o->np) % o->nx, "x", t, sizeof t), slot_s(c, (j - o->np) / o->nx));
  else if (q >= 0)
    snprintf(buf, len, "control %s at s = %.6g m",
             nm(o->u_names, j - c->pt[q].uv, "u", t, sizeof t), c->pt[q].s);
  else if (qs >= 0) snprintf(buf, len, "objective slack at s = %.6g m", c->pt[qs].s);
  else if (j >= nst) max_abs_name(c, j, buf, len);
  else snprintf(buf, len, "variable %d", (int)j);
}

void ro_colloc_con_name(const ro_colloc *c, ro_int i, char *buf, size_t len)
{
  const ro_ocp *o = c->ocp;
  char t[24];
  if (i >= 0 && i < c->n_def_rows) {
    ro_int k = 0;
    while (k + 1 < c->nint && c->iv[k + 1].row <= i) k++;
    const cinterval *I = &c->iv[k];
    ro_int r = i - I->row;
    snprintf(buf, len, "defect %d of state %s on [%.6g, %.6g] m", (int)(r / o->nx) + 1,
             nm(o->x_names, r % o->nx, "x", t, sizeof t), I->s, I->s + I->h);
  } else if (i >= c->row_path && i < c->row_slack) {
    ro_int r = i - c->row_path;
    snprintf(buf, len, "path bound on %s at s = %.6g m",
             nm(o->y_names, c->path_out[r], "y", t, sizeof t), c->pt[c->path_pt[r]].s);
  } else if (i >= c->row_slack && i < c->row_end) {
    int r, t = ro_colloc_obj_row_term(c, i, &r);
    snprintf(buf, len, "objective row %d of term %d at s = %.6g m", r + 1, t + 1,
             c->pt[c->qpt[(i - c->row_slack) / c->prow]].s);
  } else if (i >= c->row_end && i < c->row_wc)
    snprintf(buf, len, "endpoint condition %d", (int)(i - c->row_end) + 1);
  else if (i >= c->row_wc && i < c->ncon)
    snprintf(buf, len, "worst-case row of term %d", (int)(i - c->row_wc) + 1);
  else snprintf(buf, len, "row %d (none)", (int)i);
}

ro_int ro_colloc_row_output(const ro_colloc *c, ro_int i)
{
  return i >= c->row_path && i < c->row_slack ? c->path_out[i - c->row_path] : -1;
}
