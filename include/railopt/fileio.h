/**
 * @file fileio.h
 * @brief Atomic file writing and folder creation.
 *
 * An output file is never seen half-written: ro_afile_open() creates a temporary file
 * in the target's own folder (so that the final rename stays on one file system),
 * the caller writes through an ordinary FILE *, and ro_afile_commit() flushes it,
 * fsyncs it, gives it the usual permissions (0666 less the umask), renames it over
 * the target and fsyncs the folder.  ro_afile_abort() removes the temporary file and
 * leaves any previous target untouched.  POSIX only.
 */
#ifndef RAILOPT_FILEIO_H
#define RAILOPT_FILEIO_H

#include <stdio.h>

#include "railopt/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A file being written atomically. */
typedef struct ro_afile {
  FILE *fp;      /**< stream to write to (owned: closed by commit or abort) */
  char *path;    /**< the target path, owned */
  char *tmp;     /**< the temporary file beside the target, owned */
} ro_afile;

/** Start writing `path` atomically: creates `<folder>/.<name>.XXXXXX` beside it.  The
 *  folder must exist (ro_mkdir_p).  *out is owned by the caller, who must end it with
 *  ro_afile_commit() or ro_afile_abort(). */
ro_status ro_afile_open(const char *path, ro_afile **out, ro_error *err);

/** Finish: flush, fsync, rename over the target, fsync the folder, free f.  On any
 *  failure (including an earlier write error on the stream) the temporary file is
 *  removed, the target is left as it was, f is freed and RO_ERR_IO is returned. */
ro_status ro_afile_commit(ro_afile *f, ro_error *err);

/** Give up: close and remove the temporary file, free f (NULL allowed). */
void ro_afile_abort(ro_afile *f);

/** Create a folder and its missing parents (like mkdir -p, mode 0777 less the umask).
 *  An existing folder is fine; an existing non-folder is an RO_ERR_IO error. */
ro_status ro_mkdir_p(const char *path, ro_error *err);

/** Make sure results can be written into folder dir before any work is done: create it
 *  (ro_mkdir_p) and create and remove a temporary file in it.  RO_ERR_IO with the
 *  folder's name and the reason otherwise. */
ro_status ro_outdir_check(const char *dir, ro_error *err);

/** Start a new run's outputs in folder dir (created): remove dir/names[k] for k = 0..n-1
 *  in that order (put the commit marker, e.g. summary.json, first; a name may contain a
 *  '/'), and every temporary file `.<name>.XXXXXX` that an interrupted ro_afile_open()
 *  of one of these names left in dir.  A folder in place of a name is left (its write
 *  will fail later).  Writers then write their files and the commit marker last, so that
 *  a folder never shows one run's marker beside another run's files. */
ro_status ro_outdir_clean(const char *dir, const char *const *names, int n, ro_error *err);

/** Name of the lock file in an output folder (ro_outdir_lock). */
#define RO_OUTDIR_LOCK ".railopt.lock"

/** Take the lock of output folder dir (an existing folder: ro_outdir_check first) so that
 *  two runs never write into one folder: an exclusive, non-blocking flock(2) on
 *  dir/.railopt.lock, held until ro_outdir_unlock(*fd) or the end of the process (also
 *  when it is killed).  RO_ERR_IO naming the folder when another run holds it.  The
 *  lock file itself is left in the folder. */
ro_status ro_outdir_lock(const char *dir, int *fd, ro_error *err);

/** Release a lock of ro_outdir_lock (fd < 0: nothing). */
void ro_outdir_unlock(int fd);

#ifdef __cplusplus
}
#endif
#endif
