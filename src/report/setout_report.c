/* The setting-out table as text, CSV or JSON (report.h, ro_setout_write; `railopt
 * setout`, docs/cli.md). */
#include "railopt/report.h"
#include "railopt/alloc.h"
#include "report/json_util.h"

#include <math.h>
#include <stdio.h>

static const char *const point_name[] = {"station", "TS", "joint", "SC", "end"};

/* A number for CSV: "inf" for the straight's radius. */
static void put_num(FILE *fp, const char *fmt, double v)
{
  if (isinf(v)) fputs("inf", fp);
  else fprintf(fp, fmt, v);
}

static void csv_row(FILE *fp, const ro_setout_row *w)
{
  fprintf(fp, "%.12g,%s,%d,%.12f,%.12f,%.15g,%.15g,", w->s, point_name[w->point], w->piece,
          w->x, w->y, w->psi, w->k);
  put_num(fp, "%.15g", w->radius);
  fprintf(fp, ",%.15g,%.15g,%.15g,%.12f,%.12f\n", w->h, w->cant_rate, w->ramp, w->y,
          w->offset_small);
}

static void csv_write(FILE *fp, const ro_setout_row *rows, ro_int n, const ro_setout_arc *a,
                      double v)
{
  fprintf(fp, "# speed_m_s=%.10g shift_m=%.12f centre_x_m=%.12f centre_y_m=%.12f "
              "tangent_point_chainage_m=%.12f tangent_point_x_m=%.12f tangent_point_y_m=%.12f\n",
          v, a->shift, a->xc, a->yc, a->s_tp, a->x_tp, a->y_tp);
  fprintf(fp, "chainage_m,point,piece,x_m,y_m,heading_rad,curvature_1_m,radius_m,cant_m,"
              "cant_rate_m_s,ramp_gradient,offset_m,offset_small_angle_m\n");
  for (ro_int i = 0; i < n; i++) csv_row(fp, &rows[i]);
}

static void text_write(FILE *fp, const ro_setout_row *rows, ro_int n, const ro_setout_arc *a,
                       double v, const char *label)
{
  fprintf(fp, "setting-out of %s (cant rate at v = %.4g m/s)\n\n", label, v);
  fprintf(fp, "%10s %-7s %13s %13s %11s %11s %11s %7s %9s %10s %13s\n", "chainage m", "point",
          "x m", "offset y m", "heading rad", "k 1/km", "radius m", "cant mm", "rate mm/s",
          "ramp mm/m", "small-angle m");
  for (ro_int i = 0; i < n; i++) {
    const ro_setout_row *w = &rows[i];
    fprintf(fp, "%10.3f %-7s %13.6f %13.6f %11.8f %11.6f ", w->s,
            w->point ? point_name[w->point] : "", w->x, w->y, w->psi, 1000.0 * w->k);
    if (isinf(w->radius)) fprintf(fp, "%11s", "inf");
    else fprintf(fp, "%11.3f", w->radius);
    fprintf(fp, " %7.2f %9.3f %10.4f %13.6f\n", 1000.0 * w->h, 1000.0 * w->cant_rate,
            1000.0 * w->ramp, w->offset_small);
  }
  fprintf(fp, "\narc (docs/setout.md section 2):\n"
              "  end of transition SC  chainage %.3f m, x %.6f m, y %.6f m, heading %.8f rad\n"
              "  centre                x %.6f m, y %.6f m (R %.6g m)\n"
              "  shift                 %.6f m\n"
              "  new tangent point     chainage %.6f m, x %.6f m, y %.6f m\n",
          a->s_sc, a->x_sc, a->y_sc, a->psi_sc, a->xc, a->yc, a->yc - a->shift, a->shift, a->s_tp,
          a->x_tp, a->y_tp);
}

static cJSON *json_row(const ro_setout_row *w)
{
  cJSON *o = cJSON_CreateObject();
  ro_json_add_num_(o, "chainage_m", w->s);
  cJSON_AddStringToObject(o, "point", point_name[w->point]);
  cJSON_AddNumberToObject(o, "piece", w->piece);
  ro_json_add_num_(o, "x_m", w->x);
  ro_json_add_num_(o, "y_m", w->y);
  ro_json_add_num_(o, "heading_rad", w->psi);
  ro_json_add_num_(o, "curvature_1_m", w->k);
  ro_json_add_num_(o, "radius_m", w->radius); /* null on the straight */
  ro_json_add_num_(o, "cant_m", w->h);
  ro_json_add_num_(o, "cant_rate_m_s", w->cant_rate);
  ro_json_add_num_(o, "ramp_gradient", w->ramp);
  ro_json_add_num_(o, "offset_m", w->y);
  ro_json_add_num_(o, "offset_small_angle_m", w->offset_small);
  return o;
}

static void json_arc(cJSON *root, const ro_setout_arc *a)
{
  cJSON *o = cJSON_AddObjectToObject(root, "arc");
  ro_json_add_num_(o, "shift_m", a->shift);
  ro_json_add_num_(o, "centre_x_m", a->xc);
  ro_json_add_num_(o, "centre_y_m", a->yc);
  ro_json_add_num_(o, "tangent_point_chainage_m", a->s_tp);
  ro_json_add_num_(o, "tangent_point_x_m", a->x_tp);
  ro_json_add_num_(o, "tangent_point_y_m", a->y_tp);
  ro_json_add_num_(o, "sc_chainage_m", a->s_sc);
  ro_json_add_num_(o, "sc_heading_rad", a->psi_sc);
}

static ro_status json_write(FILE *fp, const ro_route *r, const ro_setout_row *rows, ro_int n,
                            const ro_setout_arc *a, double v, double step, const char *label,
                            ro_error *err)
{
  cJSON *root = cJSON_CreateObject();
  cJSON_AddStringToObject(root, "source", label);
  ro_json_add_num_(root, "speed_m_s", v);
  ro_json_add_num_(root, "step_m", step);
  cJSON *rt = cJSON_AddObjectToObject(root, "route");
  ro_json_add_num_(rt, "radius_m", r->R);
  ro_json_add_num_(rt, "cant_m", r->H);
  ro_json_add_num_(rt, "straight_m", r->Ls);
  ro_json_add_num_(rt, "transition_m", r->l0);
  ro_json_add_num_(rt, "arc_m", r->La);
  cJSON_AddStringToObject(rt, "family", ro_family_name(r->curve.family));
  json_arc(root, a);
  cJSON *arr = cJSON_AddArrayToObject(root, "rows");
  for (ro_int i = 0; arr && i < n; i++) cJSON_AddItemToArray(arr, json_row(&rows[i]));
  char *txt = cJSON_Print(root);
  cJSON_Delete(root);
  if (!txt) return ro_error_set(err, RO_ERR_NOMEM, "setout: out of memory for the JSON");
  fprintf(fp, "%s\n", txt);
  cJSON_free(txt);
  return RO_OK;
}

ro_status ro_setout_write(FILE *fp, const ro_route *r, double v, double step,
                          ro_setout_format format, const char *label, ro_error *err)
{
  ro_int n = ro_setout_table(r, v, step, NULL, 0, err);
  if (n < 0) return RO_ERR_INPUT;
  ro_setout_row *rows = ro_malloc((size_t)n * sizeof *rows);
  if (!rows) return ro_error_set(err, RO_ERR_NOMEM, "setout: out of memory for %d rows", (int)n);
  ro_setout_table(r, v, step, rows, n, err);
  ro_setout_arc a;
  ro_setout_arc_eval(r, &a);
  ro_status st = RO_OK;
  if (format == RO_SETOUT_CSV) csv_write(fp, rows, n, &a, v);
  else if (format == RO_SETOUT_JSON) st = json_write(fp, r, rows, n, &a, v, step, label, err);
  else text_write(fp, rows, n, &a, v, label);
  ro_free(rows);
  return st;
}
