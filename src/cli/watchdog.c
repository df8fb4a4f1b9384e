/* A solve in a worker thread, watched by the main thread (docs/cli.md, "Ctrl-C and
 * time_limit"): Ctrl-C and the time limit are honoured within CLI_WATCH_GRACE seconds
 * even when Ipopt is inside one long iteration (a MUMPS factorisation), where no
 * callback of the library runs. */
#include "cli.h"

#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <time.h>
#include <unistd.h>

#include "railopt/solver.h"

static volatile sig_atomic_t sigint_seen = 0;

/* The first Ctrl-C asks the solve to stop; the default action is back for a second. */
static void on_sigint(int sig)
{
  (void)sig;
  sigint_seen = 1;
  ro_solver_request_stop();
  signal(SIGINT, SIG_DFL);
}

/* The job of the worker; static, since an abandoned worker keeps running. */
static struct {
  void (*fn)(void *);
  void *arg;
  atomic_int done;
} job;

static void *worker(void *unused)
{
  (void)unused;
  job.fn(job.arg);
  atomic_store(&job.done, 1);
  return NULL;
}

double cli_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* 0 while the worker is waited for, else the status to report without it. */
static int give_up(double *t_int, char *why, size_t len)
{
  ro_solver_snapshot s;
  if (sigint_seen && *t_int < 0) *t_int = cli_now();
  if (*t_int >= 0 && cli_now() - *t_int > CLI_WATCH_GRACE) {
    snprintf(why, len, "Ctrl-C; Ipopt still busy %.0f s later", CLI_WATCH_GRACE);
    return RO_SOLVE_INTERRUPTED;
  }
  ro_solver_snapshot_get(&s, NULL, 0);
  if (!s.running || !(s.time_limit > 0) || s.elapsed <= s.time_limit + CLI_WATCH_GRACE) return 0;
  snprintf(why, len, "time_limit %g s; Ipopt still busy %.0f s past it", s.time_limit,
           CLI_WATCH_GRACE);
  return RO_SOLVE_TIME_LIMIT;
}

int cli_watch(void (*fn)(void *), void *arg, char *why, size_t len)
{
  pthread_t th;
  sigset_t block, old;
  job.fn = fn, job.arg = arg;
  atomic_store(&job.done, 0);
  sigint_seen = 0;
  signal(SIGINT, on_sigint);
  sigemptyset(&block);
  sigaddset(&block, SIGINT); /* Ctrl-C reaches the main thread only */
  pthread_sigmask(SIG_BLOCK, &block, &old);
  int started = pthread_create(&th, NULL, worker, NULL) == 0;
  pthread_sigmask(SIG_SETMASK, &old, NULL);
  if (!started) fn(arg); /* no thread: as before, Ctrl-C between iterations only */
  double t_int = -1.0;
  int st = 0;
  struct timespec tick = {0, 20000000};
  while (started && !atomic_load(&job.done) && !(st = give_up(&t_int, why, len)))
    nanosleep(&tick, NULL);
  if (started && !st) pthread_join(th, NULL);
  if (!st) signal(SIGINT, SIG_DFL);
  return st;
}

_Noreturn void cli_watch_exit(int rc)
{
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, "railopt: standard output: write failed\n");
    rc = CLI_EXIT_ERROR;
  }
  fflush(stderr);
  _exit(rc);
}
