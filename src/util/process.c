/* Child processes (util_impl.h): a program started by posix_spawn (fork + exec) with its
 * standard streams redirected to files, polled without blocking; the sweep's workers
 * and gnuplot.  Only the child's own pid is ever waited for, so a program embedding the
 * library keeps its other children. */
#include "util/util_impl.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

/* File actions: stdin /dev/null, stdout to out_fd (>= 0) or out_path or /dev/null,
 * stderr to err_path. */
static int redirect(posix_spawn_file_actions_t *fa, int out_fd, const char *out_path,
                    const char *err_path)
{
  const int wr = O_WRONLY | O_CREAT | O_TRUNC;
  int rc = posix_spawn_file_actions_addopen(fa, 0, "/dev/null", O_RDONLY, 0);
  if (!rc && out_fd >= 0) rc = posix_spawn_file_actions_adddup2(fa, out_fd, 1);
  else if (!rc) rc = posix_spawn_file_actions_addopen(fa, 1, out_path ? out_path : "/dev/null", wr, 0666);
  if (!rc) rc = posix_spawn_file_actions_addopen(fa, 2, err_path ? err_path : "/dev/null", wr, 0666);
  return rc;
}

ro_status ro_proc_start_(ro_proc_ *w, const char *exe, char *const *argv,
                           const char *out_path, int out_atomic, const char *err_path,
                           ro_error *err)
{
  w->pid = 0;
  w->out = NULL;
  if (out_atomic && out_path) {
    ro_status st = ro_afile_open(out_path, &w->out, err);
    if (st != RO_OK) return st;
    fcntl(fileno(w->out->fp), F_SETFD, FD_CLOEXEC);  /* only this child gets it (dup2) */
  }
  posix_spawn_file_actions_t fa;
  int rc = posix_spawn_file_actions_init(&fa);
  if (!rc) {
    rc = redirect(&fa, w->out ? fileno(w->out->fp) : -1, out_path, err_path);
    if (!rc) rc = posix_spawn(&w->pid, exe, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
  }
  if (rc) {
    ro_afile_abort(w->out);
    w->out = NULL, w->pid = 0;
    return ro_error_set(err, RO_ERR_IO, "%s: cannot start: %s", exe, strerror(rc));
  }
  return RO_OK;
}

int ro_proc_poll_(ro_proc_ *w, int *code)
{
  if (w->pid <= 0) return 0;
  int ws;
  pid_t r = waitpid(w->pid, &ws, WNOHANG);
  if (r == 0 || (r < 0 && errno == EINTR)) return 0;
  if (r < 0) *code = -SIGCHLD;  /* lost (reaped elsewhere): count as killed */
  else *code = WIFEXITED(ws) ? WEXITSTATUS(ws) : WIFSIGNALED(ws) ? -WTERMSIG(ws) : -SIGKILL;
  if (w->out) {
    if (*code >= 0) ro_afile_commit(w->out, NULL);
    else ro_afile_abort(w->out);
  }
  w->out = NULL;
  w->pid = 0;
  return 1;
}
