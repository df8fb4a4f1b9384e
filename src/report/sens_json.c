/* "sensitivity" and "shadow_prices" of a solve's JSON (docs/sensitivity.md, docs/cli.md). */
#include "json_util.h"

#include <stdio.h>

static void add_param(cJSON *o, const ro_sens_param *s, ro_int ncoef)
{
  cJSON *q = cJSON_AddObjectToObject(o, s->name);
  if (!q) return;
  ro_json_add_num_(q, "qf1", s->qf1);
  ro_json_add_coeffs_(q, "coefficients", s->coef, ncoef);
  ro_json_add_num_(q, "objective_nlp", s->objective_nlp);
  ro_json_add_num_(q, "dL_dp", s->dl);
  ro_json_add_num_(q, "l0", s->l0);
  ro_json_add_num_(q, "value", s->value);
  ro_json_add_num_(q, "step", s->h);
}

static void add_kkt(cJSON *o, const ro_sens_result *S)
{
  cJSON *k = cJSON_AddObjectToObject(o, "sensitivity_kkt");
  if (!k) return;
  const ro_nlp_sens_info *I = &S->kkt;
  cJSON_AddNumberToObject(k, "order", I->dim);
  cJSON_AddNumberToObject(k, "nonzeros", I->nnz);
  cJSON_AddNumberToObject(k, "free_variables", I->n_free);
  cJSON_AddNumberToObject(k, "variables_at_bounds", I->n_at_bound);
  cJSON_AddNumberToObject(k, "equality_rows", I->n_rows_eq);
  cJSON_AddNumberToObject(k, "active_inequality_rows", I->n_rows_active);
  cJSON_AddNumberToObject(k, "weakly_active", I->n_weak);
  ro_json_add_num_(k, "rcond", I->rcond);
  ro_json_add_num_(k, "residual", I->resid);
  ro_json_add_num_(k, "kkt_wall_s", I->wall_s);
  ro_json_add_num_(k, "wall_s", S->wall_s);
}

static void add_shadow(cJSON *root, const ro_problem *p, const ro_sens_result *S)
{
  cJSON *a = cJSON_AddArrayToObject(root, "shadow_prices");
  for (ro_int k = 0; a && k < S->nshadow; k++) {
    const ro_shadow_price *P = &S->shadow[k];
    cJSON *o = cJSON_CreateObject();
    if (!o || !cJSON_AddItemToArray(a, o)) {
      cJSON_Delete(o);
      return;
    }
    char where[RO_PATH_LEN + 16];
    snprintf(where, sizeof where, "%s:%d", p->path, P->line);
    cJSON_AddStringToObject(o, "constraint", P->name);
    cJSON_AddStringToObject(o, "side", P->upper ? "upper" : "lower");
    cJSON_AddStringToObject(o, "where", where);
    ro_json_add_num_(o, "bound", P->bound);
    ro_json_add_num_(o, "price", P->price);
    cJSON_AddNumberToObject(o, "active_points", P->nactive);
  }
}

void ro_json_add_sensitivity_(cJSON *root, const ro_problem *p, const ro_design_result *r)
{
  const ro_sens_result *S = &r->sens;
  add_shadow(root, p, S);
  if (S->message[0]) cJSON_AddStringToObject(root, "sensitivity", S->message);
  if (!S->computed) return;
  cJSON *o = cJSON_AddObjectToObject(root, "sensitivity");
  for (ro_int k = 0; o && k < S->np; k++) add_param(o, &S->p[k], r->ncoef);
  add_kkt(root, S);
}
