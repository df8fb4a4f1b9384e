/* Private pieces of the sweep report (report.h, ro_sweep_report_write): the derived
 * quantities of each record and number formatting shared by report.md and the CSVs. */
#ifndef RAILOPT_SWEEP_REPORT_IMPL_H
#define RAILOPT_SWEEP_REPORT_IMPL_H

#include <cjson/cJSON.h>
#include <stdio.h>

#include "railopt/classify.h"
#include "railopt/sweep.h"

/* One row of the report: a record and what the report derives from it. */
typedef struct ro_sweep_row_ {
  const ro_sweep_case *c;    /* the record */
  int has_cls;               /* 1: the final coefficients were classified */
  ro_curv_class cls;         /* their curvature type (docs/study.md) */
  int has_cls_printed;       /* 1: printed coefficients classified */
  ro_curv_class cls_printed; /* the rule applied to the printed coefficients */
  double k_end_printed;      /* R k(l0) of the printed coefficients (NaN: none) */
  double r_par, r_std;       /* QF1 optimum / parabola, optimum / standard (CVODES) */
  double r_par_std;          /* QF1 parabola / standard */
} ro_sweep_row_;

/* Rows of a set (rows[set->n], caller's memory). */
void ro_sweep_rows_(const ro_sweep_set *set, ro_sweep_row_ *rows);

/* A number by printf format fmt, or `none` when not finite; buf of 48 characters. */
const char *ro_fmt_(char *buf, const char *fmt, double v, const char *none);

/* report.md into fp. */
void ro_sweep_md_(FILE *fp, const ro_sweep_set *set, const ro_sweep_row_ *rows);

/* A record as JSON (with its wall time when with_wall); NULL when out of memory. */
cJSON *ro_sweep_case_json_(const ro_sweep_case *c, int with_wall);

#endif
