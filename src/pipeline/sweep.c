/* `railopt sweep` as a library call (sweep.h; docs/study.md, docs/cluster.md): the
 * cases of one shard of a problem folder, each run by worker processes of the railopt
 * binary (solve, then simulate the parabola, the standard curve when it was not the
 * start, and the seed's printed optimum), at most `jobs` at a time; a record per case;
 * the report from the records read back. */
#include "railopt/sweep.h"
#include "railopt/alloc.h"
#include "railopt/report.h"
#include "pipeline/sweep_impl.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* Set by ro_sweep_request_stop() (a signal handler may call it). */
static volatile sig_atomic_t stop_requested = 0;

void ro_sweep_request_stop(void) { stop_requested = 1; }

ro_sweep_settings ro_sweep_settings_default(void)
{
  ro_sweep_settings s;
  long np = sysconf(_SC_NPROCESSORS_ONLN);
  s.exe = "/proc/self/exe";
  s.jobs = np > 0 ? (int)np : 1;
  s.shard_k = s.shard_n = 1;
  s.solve_timeout = RO_SWEEP_SOLVE_TIMEOUT;
  s.sim_timeout = RO_SWEEP_SIM_TIMEOUT;
  return s;
}

/* One case of the sweep. */
typedef struct job {
  ro_sweep_case rec;           /* the record being built */
  char path[RO_PATH_LEN];      /* absolute path of the problem file */
  char dir[RO_PATH_LEN];       /* its output folder OUT/cases/<id> */
  int loaded;                  /* 1: the problem file loaded */
  int std_from_initial;        /* 1: the standard curve was the solve's start */
  int need[RO_NSTEP];          /* steps to run */
  int code[RO_NSTEP];          /* their exit codes (RO_STEP_NOT_RUN) */
  double t0;                   /* start, s */
} job;

/* A worker slot: the job and step it runs. */
typedef struct slot {
  ro_proc_ w;
  ro_int job;
  int step;
  double t0;         /* start of the step, s */
  double t_int;      /* when it was sent SIGINT at its time limit (0: not) */
} slot;

typedef struct sweep {
  const ro_sweep_settings *s;
  const char *out;
  job *jobs;
  ro_int njob, next, done, failed;
  slot *slots;
  double t0;
  ro_sweep_progress_fn progress;
  void *ctx;
} sweep;

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* dir/file as an absolute path (the workers' summary.json then names the problem file
 * wherever it is read). */
static void absolute_path(const char *dir, const char *file, char *out, size_t len)
{
  char cwd[RO_PATH_LEN];
  if (dir[0] == '/' || !getcwd(cwd, sizeof cwd)) cwd[0] = '\0';
  int n = snprintf(out, len, "%s%s%s/%s", cwd, cwd[0] ? "/" : "", dir, file);
  if (n < 0 || (size_t)n >= len) ro_strlcpy_(out, len, file);  /* too long: left as given */
}

/* The case's fields from its problem file; a file that does not load is "bad_input". */
static void job_load(job *j, const char *problems, const char *file, ro_problem *p)
{
  ro_error err;
  absolute_path(problems, file, j->path, sizeof j->path);
  ro_strlcpy_(j->rec.file, sizeof j->rec.file, file);
  ro_status st = ro_problem_load(j->path, p, &err);
  if (st == RO_OK) {
    ro_sweep_case_from_problem_(p, file, &j->rec);
    st = ro_sweep_ref_read_(problems, &j->rec, &err);
  }
  if (st != RO_OK) {
    snprintf(j->rec.status, sizeof j->rec.status, "bad_input");
    ro_strlcpy_(j->rec.message, sizeof j->rec.message, err.msg);
    return;
  }
  j->loaded = 1;
  int poly = p->route.curve.family == RO_FAM_POLY, n = p->route.curve.degree;
  j->std_from_initial = poly && p->initial == RO_INIT_STANDARD;
  j->need[RO_STEP_SOLVE] = j->need[RO_STEP_PARABOLA] = 1;
  j->need[RO_STEP_STANDARD] = poly && !j->std_from_initial && n % 2 == 1;
  j->need[RO_STEP_SEED] = j->rec.has_printed_A;
}

/* Jobs of the shard's cases, in list order. */
static ro_status make_jobs(sweep *w, const char *problems, const ro_case_list *all, ro_error *err)
{
  ro_problem *p = ro_malloc(sizeof *p);
  w->jobs = ro_calloc((size_t)all->n + 1, sizeof(job));
  if (!p || !w->jobs) {
    ro_free(p);
    return ro_error_set(err, RO_ERR_NOMEM, "sweep: out of memory");
  }
  for (ro_int i = 0; i < all->n; i++) {
    if (!ro_shard_contains(w->s->shard_k, w->s->shard_n, i)) continue;
    job *j = &w->jobs[w->njob++];
    ro_sweep_case_init(&j->rec);
    const char *f = all->file[i];
    snprintf(j->rec.id, sizeof j->rec.id, "%.*s", (int)(strlen(f) - 4), f);
    snprintf(j->dir, sizeof j->dir, "%s/cases/%s", w->out, j->rec.id);
    for (int k = 0; k < RO_NSTEP; k++) j->code[k] = RO_STEP_NOT_RUN;
    job_load(j, problems, f, p);
  }
  ro_free(p);
  return RO_OK;
}

/* Remove what an earlier run left in the case folder, record.json (the case's commit
 * marker) and summary.json first, and the temporary files of a killed run, so that no
 * stale result is read (ro_outdir_clean). */
static ro_status clean_dir(const char *dir, ro_error *err)
{
  static const char *const files[] = {
    "record.json", "summary.json", "solution.csv", "simulation.csv", "history.csv",
    "warm_start.json", "solve.out", "solve.log", "parabola.json", "parabola.log",
    "standard.json", "standard.log", "seed.json", "seed.log", "printed_coefficients.ini",
    "simulation_parabola.csv", "simulation_standard.csv", "simulation_coefficients.csv"};
  return ro_outdir_clean(dir, files, (int)(sizeof files / sizeof files[0]), err);
}

/* The seed's printed optimum as a `--coefficients` file. */
static ro_status write_printed(const job *j, ro_error *err)
{
  char path[RO_PATH_LEN + 64];
  snprintf(path, sizeof path, "%s/printed_coefficients.ini", j->dir);
  ro_afile *f;
  ro_status st = ro_afile_open(path, &f, err);
  if (st != RO_OK) return st;
  fprintf(f->fp, "; printed optimum of case %d (table3.csv of the problem folder)\n",
          j->rec.case_number);
  for (ro_int i = j->rec.ncoef - 1; i >= 0; i--)
    fprintf(f->fp, "A%d = %.17g\n", (int)i + 3, j->rec.A_printed[i]);
  return ro_afile_commit(f, err);
}

/* Start step `step` of job j in slot sl. */
static ro_status start_step(sweep *w, slot *sl, ro_int ji, int step, ro_error *err)
{
  static const char *const base[] = {"solve", "parabola", "standard", "seed"};
  job *j = &w->jobs[ji];
  char out[RO_PATH_LEN + 32], log[RO_PATH_LEN + 32], coef[RO_PATH_LEN + 32];
  snprintf(out, sizeof out, "%s/%s.%s", j->dir, base[step], step == RO_STEP_SOLVE ? "out" : "json");
  snprintf(log, sizeof log, "%s/%s.log", j->dir, base[step]);
  snprintf(coef, sizeof coef, "%s/printed_coefficients.ini", j->dir);
  char *exe = (char *)w->s->exe, *path = j->path, *dir = j->dir;
  char *solve[] = {exe, "solve", path, "-o", dir, NULL};
  char *sim[] = {exe, "simulate", path, "--curve", (char *)base[step], "--json", "-o", dir, NULL};
  char *seed[] = {exe, "simulate", path, "--coefficients", coef, "--json", "-o", dir, NULL};
  char **argv = step == RO_STEP_SOLVE ? solve : step == RO_STEP_SEED ? seed : sim;
  sl->job = ji, sl->step = step;
  sl->t0 = now(), sl->t_int = 0.0;
  return ro_proc_start_(&sl->w, exe, argv, out, step != RO_STEP_SOLVE, log, err);
}

/* First needed step of j at or after `from` (RO_NSTEP: none). */
static int next_step(const job *j, int from)
{
  while (from < RO_NSTEP && !j->need[from]) from++;
  return stop_requested ? RO_NSTEP : from;
}

/* Compose and write the record of a finished job, report progress. */
static void finish_job(sweep *w, ro_int ji)
{
  job *j = &w->jobs[ji];
  ro_error err;
  if (j->loaded) ro_sweep_case_compose_(j->dir, j->code, j->std_from_initial, &j->rec);
  j->rec.wall_s = now() - j->t0;
  char path[RO_PATH_LEN + 32];
  snprintf(path, sizeof path, "%s/record.json", j->dir);
  if (ro_mkdir_p(j->dir, &err) != RO_OK || ro_sweep_case_write(path, &j->rec, &err) != RO_OK)
    ro_strlcpy_(j->rec.message, sizeof j->rec.message, err.msg);
  w->done++;
  if (!j->rec.ok) w->failed++;
  if (!w->progress) return;
  ro_sweep_progress pr = {w->done, w->njob, w->failed, 0, now() - w->t0, NAN, &j->rec};
  for (int k = 0; k < w->s->jobs; k++) pr.running += w->slots[k].w.pid > 0;
  pr.eta_s = pr.elapsed_s / (double)w->done * (double)(w->njob - w->done);
  w->progress(w->ctx, &pr);
}

/* Start the next job in slot sl; a job that cannot start is finished at once. */
static void start_job(sweep *w, slot *sl)
{
  ro_int ji = w->next++;
  job *j = &w->jobs[ji];
  ro_error err;
  j->t0 = now();
  ro_status st = clean_dir(j->dir, &err);
  if (st == RO_OK && j->need[RO_STEP_SEED]) st = write_printed(j, &err);
  int first = next_step(j, 0);
  if (st == RO_OK && j->loaded && first < RO_NSTEP) st = start_step(w, sl, ji, first, &err);
  if (st != RO_OK) {
    j->loaded = 0;
    snprintf(j->rec.status, sizeof j->rec.status, "error");
    ro_strlcpy_(j->rec.message, sizeof j->rec.message, err.msg);
  }
  if (sl->w.pid <= 0) finish_job(w, ji);
}

/* A worker of slot sl exited with code: the job's next step, or its record. */
static void step_done(sweep *w, slot *sl, int code)
{
  job *j = &w->jobs[sl->job];
  ro_error err;
  j->code[sl->step] = sl->t_int > 0.0 ? RO_STEP_TIMEOUT : code;
  int nx = next_step(j, sl->step + 1);
  if (nx < RO_NSTEP && start_step(w, sl, sl->job, nx, &err) == RO_OK) return;
  finish_job(w, sl->job);
}

/* A worker past its time limit gets SIGINT, and SIGKILL RO_SWEEP_GRACE s later. */
static void enforce_limit(sweep *w, slot *sl)
{
  double lim = sl->step == RO_STEP_SOLVE ? w->s->solve_timeout : w->s->sim_timeout, t = now();
  if (sl->w.pid <= 0 || !(lim > 0.0) || t - sl->t0 < lim) return;
  if (sl->t_int == 0.0) {
    sl->t_int = t;
    kill(sl->w.pid, SIGINT);
  } else if (t - sl->t_int > RO_SWEEP_GRACE) kill(sl->w.pid, SIGKILL);
}

/* Fill free slots, reap finished workers; returns 1 while anything runs or waits. */
static int pump(sweep *w)
{
  int busy = 0, reaped = 0;
  for (int k = 0; k < w->s->jobs; k++) {
    slot *sl = &w->slots[k];
    int code;
    enforce_limit(w, sl);
    if (sl->w.pid > 0 && ro_proc_poll_(&sl->w, &code)) step_done(w, sl, code), reaped = 1;
    while (sl->w.pid <= 0 && w->next < w->njob && !stop_requested) start_job(w, sl);
    busy |= sl->w.pid > 0;
  }
  if (busy && !reaped) nanosleep(&(struct timespec){0, 20000000L}, NULL);  /* 20 ms */
  return busy || (w->next < w->njob && !stop_requested);
}

/* Records "not_run" for the jobs never started (the sweep was stopped). */
static void record_unstarted(sweep *w)
{
  while (w->next < w->njob) {
    job *j = &w->jobs[w->next];
    j->loaded = 0;
    j->t0 = now();
    snprintf(j->rec.status, sizeof j->rec.status, "not_run");
    snprintf(j->rec.message, sizeof j->rec.message, "the sweep was stopped before this case");
    finish_job(w, w->next++);
  }
}

/* Run the pool over the jobs, then write the report of out from its records. */
static ro_status run_jobs(sweep *w, ro_sweep_info *info, ro_error *err)
{
  while (pump(w)) {
  }
  record_unstarted(w);
  ro_sweep_set set;
  const char *dirs[1] = {w->out};
  ro_status st = ro_sweep_collect(dirs, 1, 0, &set, err);
  if (st == RO_OK) st = ro_sweep_report_write(w->out, &set, err);
  if (st == RO_OK && info) {
    ro_sweep_info_count_(&set, info);
    info->wall_s = now() - w->t0;
  }
  ro_sweep_set_clear(&set);
  return st;
}

ro_status ro_sweep_run(const char *problems_dir, const char *out_dir,
                       const ro_sweep_settings *s, ro_sweep_progress_fn progress,
                       void *progress_ctx, ro_sweep_info *info, ro_error *err)
{
  if (!s || s->jobs < 1 || s->shard_n < 1 || s->shard_k < 1 || s->shard_k > s->shard_n || !s->exe ||
      !(s->solve_timeout >= 0.0) || !(s->sim_timeout >= 0.0))
    return ro_error_set(err, RO_ERR_INPUT, "sweep: bad settings (allowed jobs >= 1, 1 <= K <= N, timeouts >= 0)");
  if (strlen(out_dir) + 2 * 64 + 16 >= RO_PATH_LEN || strlen(problems_dir) + 130 >= RO_PATH_LEN)
    return ro_error_set(err, RO_ERR_INPUT, "sweep: folder name too long (allowed < %d characters)",
                        RO_PATH_LEN - 150);
  sweep w = {s, out_dir, NULL, 0, 0, 0, 0, NULL, now(), progress, progress_ctx};
  ro_case_list all = {0, NULL};
  stop_requested = 0;
  ro_status st = ro_sweep_ref_read_(problems_dir, &(ro_sweep_case){.case_number = 0}, err);
  if (st == RO_OK) st = ro_case_list_read(problems_dir, &all, err);
  int lock = -1;
  if (st == RO_OK) st = ro_mkdir_p(out_dir, err);
  if (st == RO_OK) st = ro_outdir_lock(out_dir, &lock, err);
  if (st == RO_OK) st = ro_shard_write(out_dir, problems_dir, &all, s->shard_k, s->shard_n, err);
  if (st == RO_OK) st = make_jobs(&w, problems_dir, &all, err);
  if (st == RO_OK && !(w.slots = ro_calloc((size_t)s->jobs, sizeof(slot))))
    st = ro_error_set(err, RO_ERR_NOMEM, "sweep: out of memory");
  if (st == RO_OK) st = run_jobs(&w, info, err);
  ro_free(w.slots);
  ro_free(w.jobs);
  ro_case_list_clear(&all);
  ro_outdir_unlock(lock);
  return st;
}
