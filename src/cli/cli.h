/* railopt command-line tool: the subcommand table, exit codes and the small helpers
 * every subcommand shares (option parsing, error reporting, output files).  The tool is
 * a client of the public API: no numerical logic lives here. */
#ifndef RAILOPT_CLI_H
#define RAILOPT_CLI_H

#include <stdio.h>

#include "railopt/fileio.h"
#include "railopt/ini.h"
#include "railopt/pipeline.h"
#include "railopt/plot.h"
#include "railopt/problem.h"

/** Exit codes of every subcommand (docs/cli.md). */
enum cli_exit {
  CLI_EXIT_OK = 0,      /**< success */
  CLI_EXIT_FAILED = 1,  /**< a solve or simulation failed or did not converge */
  CLI_EXIT_USAGE = 2,   /**< bad input (problem file, parameter file) or bad usage */
  CLI_EXIT_ERROR = 3,   /**< input/output or internal error, out of memory */
  CLI_EXIT_NO_GNUPLOT = 4 /**< `plot`, `contact --plot`: gnuplot not found (data written) */
};

/** One subcommand. */
typedef struct cli_command {
  const char *name;                  /**< word after `railopt` */
  const char *summary;               /**< one line for `railopt --help` */
  int (*run)(int argc, char **argv); /**< argv[0] is the command name; returns an exit code */
} cli_command;

/* Every command's entry point, from commands.def. */
#define CLI_COMMAND(name, summary) int cli_cmd_##name(int argc, char **argv);
#include "commands.def"
#undef CLI_COMMAND

/** The table of commands (NULL-terminated names), in commands.def order. */
extern const cli_command cli_commands[];

/** Exit code for an API status (RO_ERR_INPUT and RO_ERR_UNSUPPORTED: 2; RO_ERR_NUMERIC
 *  and RO_ERR_SOLVER: 1; others: 3). */
int cli_exit_code(ro_status st);

/** Print err's message as one line on stderr; returns cli_exit_code(err->status). */
int cli_fail(const ro_error *err);

/** Print `railopt CMD: <message> (see 'railopt CMD --help')` on stderr; returns 2. */
int cli_usage_error(const char *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/** An option: `--long VALUE`, `--long=VALUE`, `-s VALUE` or a flag.  With both value
 *  and flag the value is optional (`--plot`, `--plot DIR`, `--plot=DIR`): flag is set,
 *  and the next word is taken as the value unless it starts with '-'. */
typedef struct cli_opt {
  const char *name;    /**< long name without "--", e.g. "ds" */
  char shrt;           /**< short letter or 0 */
  const char **value;  /**< receives the value (option takes one), or NULL for a flag */
  int *flag;           /**< set to 1 when given (a flag, or an optional value) */
} cli_opt;

/** What a command accepts. */
typedef struct cli_spec {
  const char *cmd;      /**< command name, for messages */
  const char *usage;    /**< full usage text printed by --help */
  const cli_opt *opts;  /**< options */
  int nopt;             /**< number of options */
  int min_pos;          /**< fewest positional arguments */
  int max_pos;          /**< most positional arguments (<= 8) */
} cli_spec;

/** Continue: returned by cli_parse() when the command should run. */
#define CLI_GO (-1)

/** Parse argv[1..argc) against spec: positional arguments into pos[0..*npos).  Returns
 *  CLI_GO, or an exit code to return at once (0 after --help, 2 after a usage error,
 *  which it prints as one line). */
int cli_parse(const cli_spec *spec, int argc, char **argv, const char **pos, int *npos);

/** A number option in range r; returns CLI_GO or 2 after printing the error. */
int cli_number(const char *cmd, const char *opt, const char *text, ro_range r, double *x);

/** An output stream: stdout when path is NULL or "-", else an atomically written file
 *  (its folder is created).  *af is NULL for stdout. */
ro_status cli_output_open(const char *path, FILE **fp, ro_afile **af, ro_error *err);

/** Set by `--allow-ipopt-files`, which every command accepts (cli_parse): problem files
 *  may then name Ipopt's file options (RO_LOAD_ALLOW_IPOPT_FILES, docs/cli.md). */
extern int cli_allow_ipopt_files;

/** Load the problem file at path (ro_problem_load_flags, RO_LOAD_ALLOW_IPOPT_FILES when
 *  cli_allow_ipopt_files); when vehicle is not NULL, replace the problem's
 *  vehicle by that file (`--vehicle FILE`, relative to the working directory).
 *  Returns CLI_GO, or the exit code after printing the error. */
int cli_load_problem(const char *path, const char *vehicle, ro_problem *p);

/** The route of FILE|DIR (`railopt setout`, `railopt export`): a problem file's route
 *  with its curve as given, or a solve folder's problem with the optimum's coefficients
 *  (ro_solve_dir_load; problem: its --problem FILE or NULL, allowed with a folder only).
 *  label receives what was loaded, for the output.  Returns CLI_GO or the exit code
 *  after printing the error. */
int cli_load_route(const char *cmd, const char *arg, const char *problem, ro_problem *p,
                   char *label, size_t nlabel);

/** The help line of `--vehicle FILE`, shared by the commands that take it. */
#define CLI_VEHICLE_HELP                                                                  \
  "  --vehicle FILE       replace the problem's vehicle by FILE (a vehicle file or a\n"    \
  "                       wagon2 parameter file; path from the working directory)\n"

/** The help lines of `--format F` and `--gnuplot PROGRAM`, shared by the commands that
 *  draw figures. */
#define CLI_PLOT_HELP                                                                     \
  "  --format F           png, svg or png,svg (default png,svg)\n"                        \
  "  --gnuplot PROGRAM    gnuplot to run, a path or a name in PATH (default gnuplot)\n"

/** Set o->png and o->svg from `--format` text f (NULL: left as they are).  Returns
 *  CLI_GO, or 2 after printing the usage error. */
int cli_plot_format(const char *cmd, const char *f, ro_plot_options *o);

/** Report a plot call's outcome st: on success the figures (`FIGDIR/NAME.{png,svg}`, one
 *  a line) and the PNG terminal on out, and CLI_GO; on failure the error on stderr and
 *  its exit code (CLI_EXIT_NO_GNUPLOT when gnuplot was not found). */
int cli_plot_report(FILE *out, ro_status st, const ro_plot_options *o, const ro_plot_result *res,
                    const ro_error *err);

/** Send standard output to standard error until cli_stdout_restore(): around library
 *  calls that run Ipopt, whose own log and messages go to stdout, so that stdout holds
 *  only the command's report or JSON (docs/cli.md).  Returns the saved descriptor (-1
 *  if stdout could not be diverted, which cli_stdout_restore() accepts). */
int cli_stdout_divert(void);

/** Undo cli_stdout_divert(saved). */
void cli_stdout_restore(int saved);

/** Finish the output of cli_output_open(): commit the file (or flush stdout). */
ro_status cli_output_close(FILE *fp, ro_afile *af, ro_error *err);

/** Seconds the watchdog waits for a solve that was interrupted, or that passed its
 *  time limit, to return by itself (docs/cli.md, "Ctrl-C and time_limit"). */
#define CLI_WATCH_GRACE 2.0

/** Run fn(arg) in a worker thread; the main thread waits, with Ctrl-C asking the solve to
 *  stop (ro_solver_request_stop) and a second Ctrl-C ending the process.  Returns 0 once
 *  fn has returned, or RO_SOLVE_INTERRUPTED (RO_SOLVE_TIME_LIMIT) when, CLI_WATCH_GRACE
 *  seconds after a Ctrl-C (past the running Ipopt solve's time limit), it still has not:
 *  then why[len] says so, fn is still running, and the caller reports from the solver's
 *  snapshot (ro_design_result_snapshot), touching nothing fn writes, and ends with
 *  cli_watch_exit. */
int cli_watch(void (*fn)(void *), void *arg, char *why, size_t len);

/** Wall-clock time, s (CLOCK_MONOTONIC). */
double cli_now(void);

/** End the process with exit code rc (3 if standard output could not be written) without
 *  running exit handlers, which would tear down what the abandoned solve still uses. */
_Noreturn void cli_watch_exit(int rc);

/** The text reports' P_CT line of a simulated run (docs/comfort.md): both postures and
 *  the three maxima, or why it is not known. */
void cli_print_pct(const ro_pct *pct);

/** Print the re-simulation line of a solve (indent before it) and its P_CT: with
 *  [scenario NAME] sections the stacked model's run, without max |a_b| (no output is
 *  plain a_b; each scenario's QF1 is on its `scenario` line, docs/cli.md). */
void cli_print_resim(const ro_problem *p, const ro_sim_result *s, const char *indent);

/** The text reports' objective line `objective   LABEL = J` then tail (e.g. " (collocation)"):
 *  LABEL `KIND of OUTPUT`, or with terms or several objective scenarios `sum of N terms
 *  W*KIND(NAME) + ...` (`worst case of N terms ...` under combine = worst; docs/cli.md). */
void cli_print_objective(const ro_objective_spec *o, double j, const char *tail);

/** The text report of a collocation solve r of p (`railopt solve`, cmd_solve.c). */
void cli_solve_print_report(const ro_problem *p, const ro_design_result *r);

/** `railopt solve FILE --multistart N [--seed S]` once the problem is loaded and the
 *  output folder dir locked (solve_multistart.c; docs/cli.md): runs the starts, writes
 *  the best optimum's files to dir, prints the report and the table of starts (or the
 *  JSON); returns the exit status. */
int cli_solve_multistart(const ro_problem *p, const char *dir, int nstarts,
                         unsigned long long seed, int json, int quiet);

#endif
