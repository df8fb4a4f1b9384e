/* The lock of an output folder: one run writes into a folder at a time (fileio.h). */
#include "railopt/fileio.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/file.h>
#include <unistd.h>

ro_status ro_outdir_lock(const char *dir, int *fd, ro_error *err)
{
  *fd = -1;
  char path[1200];
  if (snprintf(path, sizeof path, "%s/" RO_OUTDIR_LOCK, dir) >= (int)sizeof path)
    return ro_error_set(err, RO_ERR_INPUT, "%s: folder name too long", dir);
  int f = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (f < 0)
    return ro_error_set(err, RO_ERR_IO, "%s: cannot create the folder's lock: %s", path,
                        strerror(errno));
  if (flock(f, LOCK_EX | LOCK_NB) != 0) {
    int e = errno;
    close(f);
    if (e == EWOULDBLOCK)
      return ro_error_set(err, RO_ERR_IO, "%s: another railopt run is writing into this "
                          "folder (it holds %s); wait for it or choose another -o", dir, path);
    return ro_error_set(err, RO_ERR_IO, "%s: cannot lock: %s", path, strerror(e));
  }
  *fd = f;
  return RO_OK;
}

void ro_outdir_unlock(int fd)
{
  if (fd >= 0) close(fd); /* closing the last descriptor releases the flock */
}
