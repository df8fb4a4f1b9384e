/* Solving in a child process for the benchmarks (child.h). */
#include "child.h"

#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

int bk_child_solve(const ro_problem *p, void (*fill)(const ro_design_result *r, void *out),
                   void *out, size_t size)
{
  memset(out, 0, size);
  int fd[2];
  if (pipe(fd)) return 0;
  fflush(stdout); /* or the child prints the parent's buffered lines again */
  pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    ro_design_result r;
    ro_error err;
    if (ro_design_solve(p, NULL, NULL, NULL, &r, &err) == RO_OK) fill(&r, out);
    else fprintf(stderr, "%s\n", err.msg);
    ssize_t w = write(fd[1], out, size);
    _exit(w == (ssize_t)size ? 0 : 1);
  }
  close(fd[1]);
  int ok = read(fd[0], out, size) == (ssize_t)size;
  close(fd[0]);
  waitpid(pid, NULL, 0);
  if (!ok) memset(out, 0, size);
  return ok;
}
