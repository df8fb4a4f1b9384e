/* Private to the problem stage: the reader shared by the section readers. */
#ifndef RAILOPT_PROBLEM_IMPL_H
#define RAILOPT_PROBLEM_IMPL_H

#include "railopt/ini.h"
#include "railopt/problem.h"

/** State of one load: the parsed file, the problem being filled, the error. */
typedef struct ro_pb_reader {
  const ro_ini *ini;        /**< parsed file (borrowed) */
  ro_problem *p;            /**< problem being filled */
  ro_error *err;            /**< error report */
  char dir[RO_PATH_LEN];    /**< folder of the problem file ("." if none) */
  unsigned flags;           /**< RO_LOAD_ALLOW_IPOPT_FILES or 0 (ro_problem_load_flags) */
} ro_pb_reader;

/* Section readers, called in this order by ro_problem_load (problem.c). */
ro_status ro_pb_read_meta(ro_pb_reader *rd);        /* [problem]          read_meta.c */
ro_status ro_pb_read_curve(ro_pb_reader *rd);       /* [curve]            read_curve.c */
ro_status ro_pb_read_vehicle(ro_pb_reader *rd);     /* [vehicle]          read_vehicle.c */
ro_status ro_pb_read_route(ro_pb_reader *rd);       /* [route]            read_route.c */
ro_status ro_pb_check_vehicle(ro_pb_reader *rd);    /* wagon2's b0 vs rail_spacing  read_vehicle.c */
ro_status ro_pb_read_boundary(ro_pb_reader *rd);    /* [boundary]         read_boundary.c */
ro_status ro_pb_read_objective(ro_pb_reader *rd);   /* [objective], [constraints]  read_objective.c */
/* P_CT (read_pct.c): `[objective] pct`; 1 if a [constraints] key is a P_CT bound; that bound. */
ro_status ro_pb_read_pct(ro_pb_reader *rd);
int ro_pb_is_pct_bound(const char *key);
ro_status ro_pb_read_pct_bound(ro_pb_reader *rd, const ro_ini_entry *e);
ro_status ro_pb_read_numerics(ro_pb_reader *rd);    /* [collocation] [solver] [ipopt] [simulation]
                                                       read_numerics.c */
ro_status ro_pb_read_output(ro_pb_reader *rd);      /* [output]           read_meta.c */
ro_status ro_pb_check_sizes(ro_pb_reader *rd);      /* mesh and trajectory sizes  read_sizes.c */

/* Helpers (problem.c). */
/** Copy a string value into dst[len], or fail with `file:line: key: too long`. */
ro_status ro_pb_copy(ro_pb_reader *rd, const ro_ini_entry *e, char *dst, size_t len);
/** Resolve a path value against the problem file's folder and require a readable file. */
ro_status ro_pb_path(ro_pb_reader *rd, const ro_ini_entry *e, char *dst, size_t len);
/** Resolve a path value against the problem file's folder (an absolute path is kept);
 *  the file need not exist. */
ro_status ro_pb_join(ro_pb_reader *rd, const ro_ini_entry *e, char *dst, size_t len);
/** RO_OK if the flags allow Ipopt's file options, else `file:line: key: refused`. */
ro_status ro_pb_ipopt_file(ro_pb_reader *rd, const ro_ini_entry *e);
/** 1 if s is a name: a letter or '_' followed by letters, digits, '_'. */
int ro_pb_is_name(const char *s);

#endif
