/* Private pieces of the sweep (sweep.h): the steps of a case, the seed's printed
 * reference values, counting outcomes.  Worker processes and JSON files:
 * util/util_impl.h; the sweep's files (records, shard.json, the report): report.h. */
#ifndef RAILOPT_SWEEP_IMPL_H
#define RAILOPT_SWEEP_IMPL_H

#include "railopt/problem.h"
#include "railopt/sweep.h"
#include "util/util_impl.h"

/* ---- the seed's printed reference values (sweep_ref.c) ---- */

/* Fill c's printed coefficients (dir/table3.csv: `case,coefficient,value` rows) and
 * printed QF1 values (dir/qf1.csv: `case,quantity,value`, quantity qf1_optimum,
 * qf1_parabola, qf1_standard, ratio_optimum_parabola, ratio_optimum_standard) for
 * c->case_number; absent files give nothing.  Any bad line is RO_ERR_INPUT
 * `file:line: what is wrong (allowed ...)`; with case_number 0 the files are only checked. */
ro_status ro_sweep_ref_read_(const char *dir, ro_sweep_case *c, ro_error *err);

/* ---- one case (sweep_case.c) ---- */

/* Steps (worker runs) of a case, in order. */
enum { RO_STEP_SOLVE = 0, RO_STEP_PARABOLA, RO_STEP_STANDARD, RO_STEP_SEED, RO_NSTEP };

/* Exit code of a step that did not run. */
#define RO_STEP_NOT_RUN (-1000)
/* Exit code of a step stopped at its time limit. */
#define RO_STEP_TIMEOUT (-2000)

/* The problem's fields of a record (Table 1, the printed type and reference values). */
void ro_sweep_case_from_problem_(const ro_problem *p, const char *file, ro_sweep_case *c);

/* Complete record c from the outputs of its workers in dir (summary.json,
 * parabola.json, standard.json, seed.json, solve.log) and their exit codes
 * code[RO_NSTEP] (RO_STEP_NOT_RUN for steps that did not run, RO_STEP_TIMEOUT for steps
 * stopped at their time limit). */
void ro_sweep_case_compose_(const char *dir, const int *code, int std_from_initial,
                            ro_sweep_case *c);

/* ---- merging (merge.c) ---- */

/* Count the outcomes of a set into *info (wall_s 0). */
void ro_sweep_info_count_(const ro_sweep_set *set, ro_sweep_info *info);

#endif
