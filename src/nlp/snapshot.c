/* The latest iterate of the running solve, copied under a mutex so that another thread
 * (the CLI's watchdog) can read it while Ipopt runs (solver.h ro_solver_snapshot_get,
 * docs/collocation.md section 9.2).  One per process, like ro_solver_request_stop. */
#include "railopt/solver.h"
#include "railopt/alloc.h"
#include "nlp/snapshot_impl.h"

#include <pthread.h>
#include <string.h>
#include <time.h>

static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static double *snap_x;      /* [cap] the iterate; written under lock */
static ro_int snap_cap;     /* its size; written under lock */
static ro_solver_snapshot snap;
static double snap_t0;      /* start of the running (or last) solve */
static int done_iter;       /* iterations of the solves that returned */

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

ro_status ro_snapshot_begin_(const double *x0, ro_int n, double t0, double tl, ro_error *err)
{
  /* a new copy for every solve (the old one freed): the same allocations each time, as
   * the allocation-failure sweep (tests/test_nomem.c) needs */
  double *fresh = ro_malloc(sizeof(double) * (size_t)(n + 1)), *old;
  if (!fresh) return ro_error_set(err, RO_ERR_NOMEM, "ipopt: out of memory (%d variables)", n);
  pthread_mutex_lock(&lock);
  old = snap_x, snap_x = fresh, snap_cap = n;
  memcpy(snap_x, x0, sizeof(double) * (size_t)n);
  snap.solves++, snap.running = 1, snap.n = n, snap.iter = 0;
  snap.iterations = done_iter, snap.time_limit = tl;
  snap_t0 = t0;
  pthread_mutex_unlock(&lock);
  ro_free(old);
  return RO_OK;
}

void ro_snapshot_point_(const double *x, ro_int n, int iter)
{
  pthread_mutex_lock(&lock);
  if (n <= snap_cap) {
    memcpy(snap_x, x, sizeof(double) * (size_t)n);
    snap.n = n, snap.iter = iter;
    if (done_iter + iter > snap.iterations) snap.iterations = done_iter + iter;
  }
  pthread_mutex_unlock(&lock);
}

void ro_snapshot_iter_(int iter)
{
  pthread_mutex_lock(&lock);
  if (done_iter + iter > snap.iterations) snap.iterations = done_iter + iter;
  pthread_mutex_unlock(&lock);
}

void ro_snapshot_end_(int iterations)
{
  pthread_mutex_lock(&lock);
  done_iter += iterations;
  snap.iterations = done_iter, snap.running = 0;
  snap.elapsed = now() - snap_t0;
  pthread_mutex_unlock(&lock);
}

void ro_solver_snapshot_get(ro_solver_snapshot *s, double *x, ro_int nx)
{
  pthread_mutex_lock(&lock);
  *s = snap;
  if (snap.running) s->elapsed = now() - snap_t0;
  if (x && snap_x) memcpy(x, snap_x, sizeof(double) * (size_t)(nx < snap.n ? nx : snap.n));
  pthread_mutex_unlock(&lock);
}
