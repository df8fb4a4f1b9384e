/* Warm starts of a design solve from another solution (pipeline.h; docs/collocation.md
 * section 14): the snapshot a solve leaves, its file DIR/warm_start.json, and the first
 * NLP built from it.  A neighbouring case on the same route topology maps the old mesh
 * piece by piece between corresponding breakpoints (s0 and s1 included). */
#include "solve_impl.h"
#include "railopt/alloc.h"
#include "railopt/fileio.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define WARM_FILE "warm_start.json"
#define WARM_FORMAT "railopt-warm-start-1"

void ro_warm_start_free(ro_warm_start *w)
{
  if (!w) return;
  ro_free(w->nodes);
  ro_free(w);
}

/* A warm start of the given sizes; its arrays in one block from nodes. */
static ro_warm_start *warm_alloc(ro_scheme sch, ro_int nnodes, ro_int nx, ro_int ny)
{
  int npts, ndef;
  ro_scheme_sizes(sch, &npts, &ndef);
  if (npts == 0 || nnodes < 2 || ny < 0) return NULL;
  ro_warm_start *w = ro_calloc(1, sizeof *w);
  size_t nint = (size_t)(nnodes - 1), n = (size_t)nnodes + nint * (size_t)((npts + ndef) * nx);
  if (w) w->nodes = ro_calloc(n + (size_t)ny + 1, sizeof(double));
  if (w && !w->nodes) ro_free(w), w = NULL;
  if (!w) return NULL;
  w->scheme = sch, w->nnodes = nnodes, w->nx = nx, w->ny = ny;
  w->X = w->nodes + nnodes;
  w->L = w->X + nint * (size_t)(npts * nx);
  w->y_scale = w->nodes + n;
  return w;
}

static void sizes_of(const ro_warm_start *w, size_t *nX, size_t *nL)
{
  int npts, ndef;
  ro_scheme_sizes(w->scheme, &npts, &ndef);
  *nX = (size_t)(w->nnodes - 1) * (size_t)(npts * w->nx);
  *nL = (size_t)(w->nnodes - 1) * (size_t)(ndef * w->nx);
}

ro_status ro_solve_keep_warm(solve_ctx *c, ro_design_result *res, ro_error *err)
{
  const ro_ocp *o = c->ocp;
  ro_colloc_sizes sz;
  ro_colloc_get_sizes(c->col, &sz);
  ro_warm_start *w = warm_alloc(c->ms.scheme, sz.nnodes, o->nx, o->ny);
  if (!w) return ro_error_set(err, RO_ERR_NOMEM, "solve: out of memory (warm start)");
  w->np = o->np;
  w->breaks[0] = o->s0;
  for (ro_int b = 0; b < o->nbreak; b++) w->breaks[b + 1] = o->breaks[b];
  w->breaks[o->nbreak + 1] = o->s1;
  w->nbreak = o->nbreak + 2;
  w->ncoef = res->ncoef;
  ro_design_coeffs(o, c->v, w->A);
  memcpy(w->nodes, ro_colloc_nodes(c->col), sizeof(double) * (size_t)sz.nnodes);
  ro_colloc_export(c->col, c->v, c->mg, w->X, w->L);
  memcpy(w->y_scale, o->y_scale, sizeof(double) * (size_t)o->ny);
  res->warm = w;
  return RO_OK;
}

/* s of the old route mapped onto the new one: affine between corresponding breakpoints. */
static double map_s(const ro_warm_start *w, const ro_ocp *o, double s)
{
  ro_int k = 0;
  while (k + 2 < w->nbreak && s > w->breaks[k + 1]) k++;
  double a = k == 0 ? o->s0 : o->breaks[k - 1];
  double b = k + 2 == w->nbreak ? o->s1 : o->breaks[k];
  double t = (s - w->breaks[k]) / (w->breaks[k + 1] - w->breaks[k]);
  return t <= 0 ? a : t >= 1 ? b : a + t * (b - a);
}

/* The same route: the same breakpoints to 1e-9 of its length. */
static int same_route(const ro_warm_start *w, const ro_ocp *o)
{
  double tol = 1e-9 * (o->s1 - o->s0);
  if (w->nbreak != o->nbreak + 2 || fabs(w->breaks[0] - o->s0) > tol ||
      fabs(w->breaks[w->nbreak - 1] - o->s1) > tol)
    return 0;
  for (ro_int b = 0; b < o->nbreak; b++)
    if (fabs(w->breaks[b + 1] - o->breaks[b]) > tol) return 0;
  return 1;
}

/* The warm start's transcription on its mapped mesh over the new OCP, with its solution
 * (its states on the same route, else the starting curve's simulation) in v, mg. */
static ro_status old_solution(solve_ctx *c, const ro_warm_start *w, const ro_design_result *res,
                              ro_colloc **old, double **v, double **mg, ro_error *err)
{
  double *nodes = ro_malloc(sizeof(double) * (size_t)w->nnodes);
  if (!nodes) return ro_error_set(err, RO_ERR_NOMEM, "warm start: out of memory");
  for (ro_int k = 0; k < w->nnodes; k++) nodes[k] = map_s(w, c->ocp, w->nodes[k]);
  ro_mesh_settings ms = c->p->mesh;
  ms.scheme = w->scheme, ms.abs_quad = RO_ABS_INTERPOLANT;
  ro_status st = ro_colloc_create_on_nodes(c->ocp, &ms, nodes, w->nnodes, c->kind,
                                           c->obj, old, err);
  ro_free(nodes);
  if (st != RO_OK) return st;
  const ro_nlp *nlp = ro_colloc_nlp(*old);
  *v = ro_calloc((size_t)(nlp->n + nlp->m + 1), sizeof(double));
  if (!*v) return ro_error_set(err, RO_ERR_NOMEM, "warm start: out of memory");
  *mg = *v + nlp->n;
  if (same_route(w, c->ocp)) return ro_colloc_import(*old, res->z, w->X, w->L, *v, *mg, err);
  const ro_traj *t = &res->sim_init.traj;
  st = ro_colloc_guess(*old, res->z, t->n, t->s, t->x, NULL, *v, err);
  size_t nX, nL;
  sizes_of(w, &nX, &nL);
  if (st == RO_OK) memcpy(*mg, w->L, sizeof(double) * nL);
  return st;
}

ro_status ro_solve_warm_setup(solve_ctx *c, const ro_warm_start *w, int warm_mesh,
                              ro_design_result *res, ro_error *err)
{
  if (w->nx != c->ocp->nx || w->np != c->ocp->np || w->nbreak != c->ocp->nbreak + 2)
    return ro_error_set(err, RO_ERR_INPUT, "%s: the warm start is of another problem (%d states, %d "
                        "parameters, %d breakpoints; this one %d, %d, %d): a warm start needs "
                        "the same route topology and model", c->p->path, w->nx, w->np,
                        w->nbreak - 2, c->ocp->nx, c->ocp->np, c->ocp->nbreak);
  ro_colloc *old = NULL;
  double *v0 = NULL, *mg0 = NULL;
  int same = same_route(w, c->ocp);
  int mapped = warm_mesh == RO_WARM_MESH_MAPPED; /* a neighbour of a front: its mesh too */
  warm_mesh = mapped || (warm_mesh && same); /* else a neighbour: this problem's own mesh */
  if (same && w->ny == c->ocp->ny) /* a re-solve: the same scales, the same NLP */
    memcpy(c->ocp->y_scale, w->y_scale, sizeof(double) * (size_t)w->ny);
  ro_status st = old_solution(c, w, res, &old, &v0, &mg0, err);
  c->ms = c->p->mesh;
  if (st == RO_OK && warm_mesh)
    st = ro_colloc_create_on_nodes(c->ocp, &c->ms, ro_colloc_nodes(old), w->nnodes,
                                   c->kind, c->obj, &c->col, err);
  else if (st == RO_OK)
    st = ro_colloc_create(c->ocp, &c->ms, c->kind, c->obj, &c->col, err);
  if (st == RO_OK) {
    st = ro_solve_set_hessian(c, err);
    /* the same problem (a re-solve, another mesh) or a front's neighbour on its mapped
     * mesh: the final band at once; another neighbour: the continuation from the first
     * band (docs/collocation.md sections 14, 17) */
    int interp = ro_solve_has_abs(c) &&
                 ro_abs_quad_resolve(c->ms.abs_quad, c->ms.scheme) == RO_ABS_INTERPOLANT;
    c->band = !interp ? 0.0 : same || mapped ? ro_solve_band_final(c) : RO_SOLVE_ABS_BAND_FIRST;
    ro_colloc_set_abs_band(c->col, c->band);
    if (st == RO_OK) st = ro_solve_alloc_point(c, err);
  }
  if (st == RO_OK)
    st = ro_colloc_warm_start(old, v0, mg0, c->col, c->solver->warm_mu, c->v, c->mg, c->ml,
                              c->mu, err);
  ro_free(v0);
  ro_colloc_free(old);
  return st;
}

/* ---- the file ---------------------------------------------------------------------- */

/* An array of numbers printed with 17 digits: read back exactly (cJSON prints 15 when
 * they read back within a unit in the last place). */
static int add_array(cJSON *o, const char *key, const double *a, size_t n)
{
  cJSON *arr = cJSON_AddArrayToObject(o, key);
  char b[32];
  for (size_t k = 0; arr && k < n; k++) {
    snprintf(b, sizeof b, "%.17g", isfinite(a[k]) ? a[k] : 0.0);
    cJSON *x = cJSON_CreateRaw(b);
    if (!x || !cJSON_AddItemToArray(arr, x)) return 0;
  }
  return arr != NULL;
}

static char *warm_json(const ro_warm_start *w)
{
  size_t nX, nL;
  sizes_of(w, &nX, &nL);
  cJSON *o = cJSON_CreateObject();
  int ok = o && cJSON_AddStringToObject(o, "format", WARM_FORMAT) &&
           cJSON_AddStringToObject(o, "scheme", ro_scheme_name(w->scheme)) &&
           cJSON_AddNumberToObject(o, "states", w->nx) &&
           cJSON_AddNumberToObject(o, "parameters", w->np) &&
           add_array(o, "output_scales", w->y_scale, (size_t)w->ny) &&
           add_array(o, "breakpoints", w->breaks, (size_t)w->nbreak) &&
           add_array(o, "coefficients", w->A, (size_t)w->ncoef) &&
           add_array(o, "nodes", w->nodes, (size_t)w->nnodes) &&
           add_array(o, "scheme_point_states", w->X, nX) &&
           add_array(o, "defect_multipliers", w->L, nL);
  char *t = ok ? cJSON_PrintUnformatted(o) : NULL;
  cJSON_Delete(o);
  char *out = t ? ro_strdup(t) : NULL;
  cJSON_free(t);
  return out;
}

ro_status ro_warm_start_write(const char *dir, const ro_warm_start *w, ro_error *err)
{
  char path[RO_PATH_LEN + 32];
  snprintf(path, sizeof path, "%s/%s", dir, WARM_FILE);
  char *txt = warm_json(w);
  if (!txt) return ro_error_set(err, RO_ERR_NOMEM, "%s: out of memory", path);
  ro_afile *f;
  ro_status st = ro_afile_open(path, &f, err);
  if (st == RO_OK) {
    fputs(txt, f->fp);
    fputc('\n', f->fp);
    st = ro_afile_commit(f, err);
  }
  ro_free(txt);
  return st;
}

/* Array key of the file's text into a[n] (exactly n numbers), read by strtod: exact,
 * where cJSON's own number parsing may miss by a few units in the last place. */
static int get_array(const char *txt, const char *key, double *a, size_t n)
{
  char pat[64];
  snprintf(pat, sizeof pat, "\"%s\":[", key);
  const char *q = strstr(txt, pat);
  if (!q) return 0;
  q += strlen(pat);
  for (size_t k = 0; k < n; k++) {
    char *end;
    a[k] = strtod(q, &end);
    if (end == q || (*end != ',' && *end != ']') || (*end == ']') != (k + 1 == n)) return 0;
    q = end + 1;
  }
  return n > 0 || *q == ']';
}

static ro_status bad_file(const char *path, const char *what, ro_error *err)
{
  return ro_error_set(err, RO_ERR_INPUT, "%s: not a railopt warm start (%s; written by "
                      "`railopt solve` into its output folder)", path, what);
}

/* The sizes of the file, then its arrays. */
static ro_status parse_warm(const char *path, const char *txt, const cJSON *o,
                            ro_warm_start **out, ro_error *err)
{
  const cJSON *fmt = cJSON_GetObjectItemCaseSensitive(o, "format");
  const cJSON *sch = cJSON_GetObjectItemCaseSensitive(o, "scheme");
  const cJSON *nx = cJSON_GetObjectItemCaseSensitive(o, "states");
  const cJSON *np = cJSON_GetObjectItemCaseSensitive(o, "parameters");
  const cJSON *nd = cJSON_GetObjectItemCaseSensitive(o, "nodes");
  const cJSON *br = cJSON_GetObjectItemCaseSensitive(o, "breakpoints");
  const cJSON *cf = cJSON_GetObjectItemCaseSensitive(o, "coefficients");
  const cJSON *ys = cJSON_GetObjectItemCaseSensitive(o, "output_scales");
  if (!cJSON_IsString(fmt) || strcmp(fmt->valuestring, WARM_FORMAT) != 0)
    return bad_file(path, "format is not " WARM_FORMAT, err);
  int s = cJSON_IsString(sch) ? ro_scheme_from_name(sch->valuestring) : -1;
  if (s < 0 || !cJSON_IsNumber(nx) || !cJSON_IsNumber(np) || !cJSON_IsArray(nd) ||
      !cJSON_IsArray(br) || !cJSON_IsArray(cf) || !cJSON_IsArray(ys) ||
      cJSON_GetArraySize(br) > RO_OCP_MAX_BREAKS + 2 ||
      cJSON_GetArraySize(cf) > RO_MAX_COEF)
    return bad_file(path, "scheme, states, parameters, output_scales, nodes, breakpoints or "
                    "coefficients missing", err);
  ro_warm_start *w = warm_alloc((ro_scheme)s, cJSON_GetArraySize(nd), nx->valueint,
                                cJSON_GetArraySize(ys));
  if (!w) return ro_error_set(err, RO_ERR_NOMEM, "%s: out of memory", path);
  w->np = np->valueint, w->nbreak = cJSON_GetArraySize(br), w->ncoef = cJSON_GetArraySize(cf);
  size_t nX, nL;
  sizes_of(w, &nX, &nL);
  if (!get_array(txt, "breakpoints", w->breaks, (size_t)w->nbreak) ||
      !get_array(txt, "output_scales", w->y_scale, (size_t)w->ny) ||
      !get_array(txt, "coefficients", w->A, (size_t)w->ncoef) ||
      !get_array(txt, "nodes", w->nodes, (size_t)w->nnodes) ||
      !get_array(txt, "scheme_point_states", w->X, nX) ||
      !get_array(txt, "defect_multipliers", w->L, nL)) {
    ro_warm_start_free(w);
    return bad_file(path, "an array of the wrong length", err);
  }
  *out = w;
  return RO_OK;
}

static char *read_all(const char *path)
{
  FILE *fp = fopen(path, "rb");
  if (!fp) return NULL;
  size_t cap = 1 << 16, n = 0;
  char *b = ro_malloc(cap);
  while (b) {
    n += fread(b + n, 1, cap - n - 1, fp);
    if (n < cap - 1) break;
    char *t = ro_realloc(b, cap *= 2);
    if (!t) ro_free(b);
    b = t;
  }
  fclose(fp);
  if (b) b[n] = '\0';
  return b;
}

ro_status ro_warm_start_load(const char *dir, ro_warm_start **out, ro_error *err)
{
  char path[RO_PATH_LEN + 32];
  *out = NULL;
  snprintf(path, sizeof path, "%s/%s", dir, WARM_FILE);
  char *txt = read_all(path);
  if (!txt) return ro_error_set(err, RO_ERR_IO, "%s: cannot be read (--warm-start DIR needs the "
                                "output folder of an earlier `railopt solve`)", path);
  cJSON *o = cJSON_Parse(txt);
  ro_status st = o ? parse_warm(path, txt, o, out, err) : bad_file(path, "not JSON", err);
  cJSON_Delete(o);
  ro_free(txt);
  return st;
}
