/* Atomic file writing and mkdir -p (fileio.h). */
#include "railopt/fileio.h"
#include "railopt/alloc.h"
#include "util/util_impl.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Folder part of a path ("." when it has none); owned by the caller. */
static char *folder_of(const char *path)
{
  const char *slash = strrchr(path, '/');
  if (!slash) return ro_strdup(".");
  size_t n = slash == path ? 1 : (size_t)(slash - path);
  char *d = ro_malloc(n + 1);
  if (!d) return NULL;
  memcpy(d, path, n);
  d[n] = '\0';
  return d;
}

/* "<folder>/.<name>.XXXXXX": the template of the temporary file beside path. */
static char *temp_template(const char *path)
{
  const char *slash = strrchr(path, '/');
  size_t dlen = slash ? (size_t)(slash - path + 1) : 0;
  const char *name = path + dlen;
  size_t n = dlen + 1 + strlen(name) + 8;
  char *t = ro_malloc(n);
  if (!t) return NULL;
  snprintf(t, n, "%.*s.%s.XXXXXX", (int)dlen, path, name);
  return t;
}

static void afile_free(ro_afile *f)
{
  if (!f) return;
  ro_free(f->path);
  ro_free(f->tmp);
  ro_free(f);
}

ro_status ro_afile_open(const char *path, ro_afile **out, ro_error *err)
{
  *out = NULL;
  if (!path || !*path || path[strlen(path) - 1] == '/')
    return ro_error_set(err, RO_ERR_INPUT, "%s: not a file name", path ? path : "(null)");
  ro_afile *f = ro_calloc(1, sizeof *f);
  if (!f || !(f->path = ro_strdup(path)) || !(f->tmp = temp_template(path))) {
    afile_free(f);
    return ro_error_set(err, RO_ERR_NOMEM, "%s: out of memory", path);
  }
  int fd = mkstemp(f->tmp);
  if (fd < 0) {
    ro_status st = ro_error_set(err, RO_ERR_IO, "%s: cannot create a temporary file: %s",
                                path, strerror(errno));
    afile_free(f);
    return st;
  }
  f->fp = fdopen(fd, "w");
  if (!f->fp) {
    ro_status st = ro_error_set(err, RO_ERR_IO, "%s: %s", path, strerror(errno));
    close(fd);
    unlink(f->tmp);
    afile_free(f);
    return st;
  }
  *out = f;
  return RO_OK;
}

/* fsync a folder so that a rename in it is durable. */
static int sync_folder(const char *path)
{
  char *dir = folder_of(path);
  if (!dir) return -1;
  int fd = open(dir, O_RDONLY);
  ro_free(dir);
  if (fd < 0) return -1;
  int r = fsync(fd);
  close(fd);
  return r;
}

ro_status ro_afile_commit(ro_afile *f, ro_error *err)
{
  if (!f) return ro_error_set(err, RO_ERR_INPUT, "no file to commit");
  mode_t mask = umask(0);
  umask(mask);
  int fd = fileno(f->fp);
  int bad = ferror(f->fp) || fflush(f->fp) != 0 || fsync(fd) != 0 ||
            fchmod(fd, (mode_t)0666 & ~mask) != 0;
  int saved = errno;
  if (fclose(f->fp) != 0 && !bad) {
    bad = 1;
    saved = errno;
  }
  f->fp = NULL;
  if (!bad && rename(f->tmp, f->path) != 0) {
    bad = 1;
    saved = errno;
  }
  if (bad) {
    unlink(f->tmp);
    ro_status st = ro_error_set(err, RO_ERR_IO, "%s: write failed: %s", f->path,
                                saved ? strerror(saved) : "stream error");
    afile_free(f);
    return st;
  }
  ro_status st = RO_OK;
  if (sync_folder(f->path) != 0)
    st = ro_error_set(err, RO_ERR_IO, "%s: written, but its folder could not be synced: %s",
                      f->path, strerror(errno));
  afile_free(f);
  return st;
}

void ro_afile_abort(ro_afile *f)
{
  if (!f) return;
  if (f->fp) fclose(f->fp);
  unlink(f->tmp);
  afile_free(f);
}

/* mkdir of one component; an existing folder is fine. */
static ro_status make_one(const char *dir, const char *full, ro_error *err)
{
  if (mkdir(dir, 0777) == 0) return RO_OK;
  int e = errno;
  struct stat sb;
  if (stat(dir, &sb) == 0 && S_ISDIR(sb.st_mode)) return RO_OK;
  if (e == EEXIST) e = ENOTDIR;
  return ro_error_set(err, RO_ERR_IO, "%s: cannot create folder %s: %s", full, dir,
                      strerror(e));
}

ro_status ro_mkdir_p(const char *path, ro_error *err)
{
  if (!path || !*path) return ro_error_set(err, RO_ERR_INPUT, "empty folder name");
  char *d = ro_strdup(path);
  if (!d) return ro_error_set(err, RO_ERR_NOMEM, "%s: out of memory", path);
  ro_status st = RO_OK;
  for (char *p = d + 1; *p && st == RO_OK; p++) {
    if (*p != '/') continue;
    *p = '\0';
    st = make_one(d, path, err);
    *p = '/';
  }
  if (st == RO_OK) st = make_one(d, path, err);
  ro_free(d);
  return st;
}

/* Kind of a non-regular file, for the message. */
static const char *file_kind(mode_t m)
{
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

ro_status ro_fopen_regular_(const char *path, FILE **out, ro_error *err)
{
  *out = NULL;
  /* O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it */
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return ro_error_set(err, RO_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
  struct stat sb;
  if (fstat(fd, &sb) != 0) {
    int e = errno;
    close(fd);
    return ro_error_set(err, RO_ERR_IO, "%s: cannot open: %s", path, strerror(e));
  }
  if (!S_ISREG(sb.st_mode)) {
    close(fd);
    return ro_error_set(err, RO_ERR_IO, "%s: cannot read: is %s (allowed: a regular file)",
                        path, file_kind(sb.st_mode));
  }
  int flags = fcntl(fd, F_GETFL);
  FILE *fp = flags >= 0 && fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) == 0 ? fdopen(fd, "r") : NULL;
  if (!fp) {
    int e = errno;
    close(fd);
    return ro_error_set(err, RO_ERR_IO, "%s: cannot open: %s", path, strerror(e));
  }
  *out = fp;
  return RO_OK;
}

ro_status ro_outdir_check(const char *dir, ro_error *err)
{
  ro_status st = ro_mkdir_p(dir, err);
  if (st != RO_OK) return st;
  char path[1200];
  snprintf(path, sizeof path, "%s/.probe.XXXXXX", dir);
  int fd = mkstemp(path);
  if (fd < 0)
    return ro_error_set(err, RO_ERR_IO, "%s: cannot write in this folder: %s", dir,
                        strerror(errno));
  close(fd);
  unlink(path);
  return RO_OK;
}

/* 1 if entry is `.<name>.XXXXXX`, the temporary file of ro_afile_open for name. */
static int is_temp_of(const char *entry, const char *name)
{
  size_t n = strlen(name);
  return entry[0] == '.' && strncmp(entry + 1, name, n) == 0 && entry[1 + n] == '.' &&
         strlen(entry + 2 + n) == 6;
}

/* Remove the temporary files of names[] that an interrupted writer left in dir. */
static void remove_temps(const char *dir, const char *const *names, int n)
{
  DIR *d = opendir(dir);
  if (!d) return;
  char path[1200];
  for (struct dirent *e; (e = readdir(d)) != NULL;)
    for (int k = 0; k < n; k++)
      if (!strchr(names[k], '/') && is_temp_of(e->d_name, names[k])) {
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        unlink(path);
      }
  closedir(d);
}

ro_status ro_outdir_clean(const char *dir, const char *const *names, int n, ro_error *err)
{
  ro_status st = ro_mkdir_p(dir, err);
  if (st != RO_OK) return st;
  char path[1200];
  for (int k = 0; k < n; k++) {
    snprintf(path, sizeof path, "%s/%s", dir, names[k]);
    if (unlink(path) != 0 && errno != ENOENT && errno != EISDIR && errno != ENOTDIR)
      return ro_error_set(err, RO_ERR_IO, "%s: cannot remove the previous run's file: %s",
                          path, strerror(errno));
  }
  remove_temps(dir, names, n);
  return RO_OK;
}
