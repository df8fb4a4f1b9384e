/* Private helpers of src/util/ that the library's other folders share (not installed):
 * bounded string copies, JSON files read and written atomically, child processes. */
#ifndef RAILOPT_UTIL_IMPL_H
#define RAILOPT_UTIL_IMPL_H

#include <cjson/cJSON.h>
#include <stddef.h>
#include <stdio.h>
#include <sys/types.h>

#include "railopt/fileio.h"

/* Copy src into dst[n], truncated if needed, always NUL-terminated. */
static inline void ro_strlcpy_(char *dst, size_t n, const char *src)
{
  size_t k = 0;
  for (; k + 1 < n && src[k]; k++) dst[k] = src[k];
  if (n) dst[k] = '\0';
}

/* ---- input files (fileio.c) ---- */

/* Open path for reading if it is a regular file (a FIFO is opened without waiting for a
 * writer, then refused).  RO_ERR_IO `path: cannot read: is a directory (allowed: a
 * regular file)` for a directory, FIFO or device; `path: cannot open: ...` if missing. */
ro_status ro_fopen_regular_(const char *path, FILE **out, ro_error *err);

/* ---- JSON files (json_file.c) ---- */

/* Parse the JSON file at path into *out (cJSON_Delete).  RO_ERR_IO if unreadable,
 * RO_ERR_INPUT if it is not JSON. */
ro_status ro_json_read_(const char *path, cJSON **out, ro_error *err);

/* Write a JSON tree to path atomically (pretty-printed, final newline). */
ro_status ro_json_write_(const char *path, const cJSON *o, ro_error *err);

/* ---- child processes (process.c) ---- */

/* A child process: a program started with its standard streams redirected to files. */
typedef struct ro_proc_ {
  pid_t pid;        /* 0 when idle */
  ro_afile *out;    /* its standard output when that is a result file (committed when the
                       child exits normally, removed when it is killed); else NULL */
} ro_proc_;

/* Start exe with argv (NULL-terminated; argv[0] is exe): standard input /dev/null,
 * standard output to out_path (atomically when out_atomic, else truncated; NULL:
 * /dev/null), standard error to err_path (truncated).  posix_spawn: fork + exec. */
ro_status ro_proc_start_(ro_proc_ *w, const char *exe, char *const *argv,
                         const char *out_path, int out_atomic, const char *err_path,
                         ro_error *err);

/* Poll a running child without blocking: 1 when it has exited (then *code is its exit
 * status 0..255, or -N when killed by signal N, and w is idle again), else 0. */
int ro_proc_poll_(ro_proc_ *w, int *code);

#endif
