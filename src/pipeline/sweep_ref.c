/* The seed's printed reference values beside a problem folder (pipeline/sweep_impl.h):
 * table3.csv (optimum coefficients) and qf1.csv (QF1 values and ratios), long format
 * `case,name,value`, `#` comment lines (docs/study.md, "Reference data"). */
#include "pipeline/sweep_impl.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* One parsed data line. */
typedef struct ref_row {
  long casenum;
  char name[40];
  double value;
} ref_row;

static char *trim(char *s)
{
  while (*s == ' ' || *s == '\t') s++;
  size_t n = strlen(s);
  while (n && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n'))
    s[--n] = '\0';
  return s;
}

/* Split "a,b,c" into row; 0 on success. */
static int parse_row(char *line, ref_row *r)
{
  char *f[3], *save = NULL;
  int n = 0;
  for (char *t = strtok_r(line, ",", &save); t && n < 3; t = strtok_r(NULL, ",", &save)) f[n++] = trim(t);
  if (n != 3 || strtok_r(NULL, ",", &save)) return 1;
  char *end;
  r->casenum = strtol(f[0], &end, 10);
  if (*end || end == f[0] || r->casenum < 1) return 1;
  if (strlen(f[1]) >= sizeof r->name || !f[1][0]) return 1;
  strcpy(r->name, f[1]);
  errno = 0;
  r->value = strtod(f[2], &end);
  return (*end || end == f[2] || errno || !isfinite(r->value)) ? 1 : 0;
}

/* Coefficient row "A<i>" into c (if its case); 0 on success. */
static int take_coefficient(const ref_row *r, ro_sweep_case *c)
{
  char *end;
  long i = r->name[0] == 'A' ? strtol(r->name + 1, &end, 10) : 0;
  if (i < 3 || i > RO_MAX_DEGREE || *end) return 1;
  if (r->casenum != c->case_number) return 0;
  if (i > c->degree) return 1;
  c->A_printed[i - 3] = r->value;
  c->has_printed_A = 1;
  return 0;
}

/* QF1 row into c (if its case); 0 on success. */
static int take_qf1(const ref_row *r, ro_sweep_case *c)
{
  static const char *const names[] = {"qf1_optimum", "qf1_parabola", "qf1_standard",
                                      "ratio_optimum_parabola", "ratio_optimum_standard"};
  double *dst[] = {&c->qf1_printed_opt, &c->qf1_printed_par, &c->qf1_printed_std,
                   &c->ratio_printed_par, &c->ratio_printed_std};
  for (int k = 0; k < 5; k++)
    if (strcmp(r->name, names[k]) == 0) {
      if (r->casenum == c->case_number) *dst[k] = r->value;
      return 0;
    }
  return 1;
}

static ro_status read_file(const char *path, const char *header, int coeffs, ro_sweep_case *c,
                           ro_error *err)
{
  FILE *fp = fopen(path, "r");
  if (!fp) return errno == ENOENT ? RO_OK : ro_error_set(err, RO_ERR_IO, "%s: %s", path, strerror(errno));
  char line[512];
  int ln = 0, seen_header = 0;
  ro_status st = RO_OK;
  while (st == RO_OK && fgets(line, sizeof line, fp)) {
    ln++;
    char *t = trim(line);
    if (!*t || *t == '#') continue;
    if (!seen_header) {
      seen_header = 1;
      if (strcmp(t, header) != 0)
        st = ro_error_set(err, RO_ERR_INPUT, "%s:%d: header '%s' (allowed: %s)", path, ln, t, header);
      continue;
    }
    ref_row r;
    if (parse_row(t, &r) || (coeffs ? take_coefficient(&r, c) : take_qf1(&r, c)))
      st = ro_error_set(err, RO_ERR_INPUT, "%s:%d: bad row (allowed: %s with case >= 1, %s, a finite number)",
                        path, ln, header, coeffs ? "A3 ... A<degree>" :
                        "qf1_optimum, qf1_parabola, qf1_standard, ratio_optimum_parabola, ratio_optimum_standard");
  }
  fclose(fp);
  return st;
}

ro_status ro_sweep_ref_read_(const char *dir, ro_sweep_case *c, ro_error *err)
{
  char path[RO_PATH_LEN + 32];
  snprintf(path, sizeof path, "%s/table3.csv", dir);
  ro_sweep_case probe = *c;
  if (c->case_number == 0) probe.degree = RO_MAX_DEGREE;  /* check only */
  ro_status st = read_file(path, "case,coefficient,value", 1, &probe, err);
  snprintf(path, sizeof path, "%s/qf1.csv", dir);
  if (st == RO_OK) st = read_file(path, "case,quantity,value", 0, &probe, err);
  if (st == RO_OK && c->case_number != 0) *c = probe;
  return st;
}
