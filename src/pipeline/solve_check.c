/* The derivative check of a design solve (pipeline.h, ro_design_options; docs/collocation.md
 * section 6): every column of the NLP, or the parameters' columns and a fixed-seed random
 * sample of the others, each differenced in full; the worst entries named. */
#include "solve_impl.h"
#include "railopt/alloc.h"

/* Columns to difference into cols (at least np + want of them allocated): the np
 * parameter columns, then want others drawn without replacement by a partial
 * Fisher-Yates shuffle with a fixed seed (RO_DERIV_SEED), sorted. */
static ro_int sample_columns(ro_int n, ro_int np, ro_int want, ro_int *cols, ro_int *pool)
{
  ro_int rest = n - np, k = 0;
  unsigned long long r = RO_DERIV_SEED;
  for (ro_int j = 0; j < np; j++) cols[k++] = j;
  for (ro_int j = 0; j < rest; j++) pool[j] = np + j;
  for (ro_int t = 0; t < want && t < rest; t++) {
    r = r * 6364136223846793005ull + 1442695040888963407ull;
    ro_int u = t + (ro_int)((r >> 33) % (unsigned long long)(rest - t)), tmp = pool[t];
    pool[t] = pool[u], pool[u] = tmp;
  }
  for (ro_int t = 0; t < want && t < rest; t++) cols[k++] = pool[t];
  for (ro_int a = np + 1; a < k; a++) /* insertion sort: k is small */
    for (ro_int b = a; b > np && cols[b - 1] > cols[b]; b--) {
      ro_int t = cols[b];
      cols[b] = cols[b - 1], cols[b - 1] = t;
    }
  return k;
}

/* Names of the listed entries: rows are constraints (Jacobian) or variables (Hessian). */
static void name_entries(const ro_colloc *col, ro_deriv_entry *e, int n, int hess)
{
  for (int k = 0; k < n; k++) {
    if (hess) ro_colloc_var_name(col, e[k].row, e[k].row_name, sizeof e[k].row_name);
    else ro_colloc_con_name(col, e[k].row, e[k].row_name, sizeof e[k].row_name);
    ro_colloc_var_name(col, e[k].col, e[k].col_name, sizeof e[k].col_name);
  }
}

ro_status ro_solve_check_derivs(solve_ctx *c, const ro_design_options *opt,
                                ro_design_result *res, ro_error *err)
{
  if (!opt || !opt->check_derivatives) return RO_OK;
  res->deriv_checked = 1;
  const ro_nlp *nlp = ro_colloc_nlp(c->col);
  ro_deriv_options o = {opt->deriv_atol > 0 ? opt->deriv_atol : 1e-9, 0.0, NULL, 0, 0,
                        opt->deriv_progress, opt->deriv_progress_ctx};
  ro_int np = c->ocp->np, *cols = NULL;
  if (opt->deriv_columns > 0 && np + opt->deriv_columns < nlp->n) {
    cols = ro_malloc(sizeof(ro_int) * (size_t)(2 * nlp->n));
    if (!cols) return ro_error_set(err, RO_ERR_NOMEM, "derivative check: out of memory");
    o.cols = cols, o.group = 1;
    o.ncols = sample_columns(nlp->n, np, opt->deriv_columns, cols, cols + nlp->n);
  }
  ro_status st = ro_nlp_check_derivatives_opt(nlp, c->v, NULL, &o, &res->deriv, err);
  ro_free(cols);
  name_entries(c->col, res->deriv.jac_top, res->deriv.njac_top, 0);
  name_entries(c->col, res->deriv.hess_top, res->deriv.nhess_top, 1);
  return st;
}
