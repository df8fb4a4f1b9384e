/* railopt shoot FILE (docs/cli.md, docs/shooting.md): the seed's approach, the optimum
 * by shooting (CVODES simulations inside Ipopt with sensitivity gradients, or
 * Nelder-Mead), with the same outputs as `railopt solve`. */
#include "cli.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railopt/alloc.h"
#include "railopt/pipeline.h"
#include "railopt/problem.h"
#include "railopt/report.h"
#include "railopt/shoot.h"

static const char usage[] =
    "usage: railopt shoot FILE [--method gradient|nelder-mead] [--rtol X] [--max-evals N]\n"
    "                     [--nm-step X] [--nm-size-tol X] [--sens-errcon] [--json]\n"
    "                     [--vehicle FILE] [-o DIR] [--quiet]\n"
    "\n"
    "Optimises the free coefficients z of A = A_p + N z (boundary conditions exact) by\n"
    "shooting: every evaluation is a CVODES simulation of the whole route.  gradient:\n"
    "Ipopt (L-BFGS, [solver] tol and max_iter) with the gradient by CVODES forward\n"
    "sensitivities; nelder-mead: GSL's nmsimplex2 without gradients.  The optimum is\n"
    "re-simulated at verify_rtol.  Writes summary.json (the keys of `railopt solve`,\n"
    "method \"shooting-...\"), simulation.csv and history.csv (accepted iterates).\n"
    "  --method NAME        gradient (default) or nelder-mead\n"
    "  --rtol X             rtol of the optimizer's simulations (default [simulation] rtol)\n"
    "  --max-evals N        simulation limit, checked per iteration (default:\n"
    "                       Nelder-Mead 4000, gradient none beyond [solver] max_iter)\n"
    "  --nm-step X          Nelder-Mead first simplex step in w (default 0.05; a unit\n"
    "                       of w is a unit L2 change of R k, docs/shooting.md 4)\n"
    "  --nm-size-tol X      Nelder-Mead stop on the simplex size in w (default 1e-6)\n"
    "  --sens-errcon        sensitivities in CVODES's error test (gradient error 9-900\n"
    "                       times smaller, each simulation 2-4 times slower)\n"
    CLI_VEHICLE_HELP
    "  --json               print the JSON summary on stdout instead of the text report\n"
    "  -o, --output DIR     output folder (default: [output] dir of the problem)\n"
    "  --quiet              no progress log\n"
    "Exit status: 0 converged, 1 not converged or verification failed, 2 bad input or\n"
    "unsupported problem (path bounds, objectives other than mean_abs and mean_square,\n"
    "families other than polynomial), 3 input/output or internal error.  Ctrl-C stops\n"
    "at the next iteration; the best iterate is written.\n";

static void on_sigint(int sig)
{
  (void)sig;
  ro_shoot_request_stop();
}

static void progress(void *ctx, const ro_iter *it)
{
  FILE *fp = ctx;
  if (it->iter == 0)
    fprintf(fp, "%5s %17s %10s %10s %8s\n", "iter", "objective", "inf_du", "step/size",
            "time/s");
  fprintf(fp, "%5d %17.10e %10.3e %10.3e %8.2f\n", it->iter, it->obj, it->inf_du, it->d_norm,
          it->wall_s);
  fflush(fp);
}

static void print_report(const ro_problem *p, const ro_design_result *r, double rtol)
{
  printf("\nmethod      %s\n", r->method);
  printf("status      %s (%s), %d iterations\n",
         r->converged ? "converged" : ro_solve_status_name(r->info.status),
         r->info.ipopt_status_name, r->info.iterations);
  printf("simulations %ld (%ld with sensitivities), %.3f s of %.3f s\n", r->n_sim,
         r->n_sim_sens, r->t_sim, r->t_total);
  printf("objective   %s of %s = %.10g (CVODES, rtol %g, optimizer)\n",
         ro_objective_name(p->objective.kind), p->objective.output, r->objective, rtol);
  printf("            %.10g (CVODES, rtol %g), relative difference %.2e\n", r->objective_sim,
         p->verify_rtol, r->objective_rel_diff);
  printf("            starting curve: %.10g (CVODES)\n", r->objective_init_sim);
  printf("coefficients\n");
  for (ro_int i = r->ncoef - 1; i >= 0; i--) {
    char name[16];
    printf("  %-3s = %+.12f\n", ro_curve_coef_name(&p->route.curve, i, name, sizeof name), r->A[i]);
  }
  for (ro_int k = 0; k < r->nbc; k++)
    printf("boundary condition %-9s %.2e\n", r->bc_name[k], r->bc_res[k]);
  if (isfinite(r->info.kkt_dual))
    printf("gradient    max |dJ/dw| %.3e at the last iterate (w: docs/shooting.md 4)\n",
           r->info.kkt_dual);
  cli_print_resim(p, &r->sim_opt, "");
  printf("timings/s   setup %.3f, initial simulation %.3f, sensitivity setup %.3f,\n"
         "            optimizer %.3f, verification %.3f, total %.3f\n",
         r->t_setup, r->t_guess, r->t_transcription, r->t_solve, r->t_verify, r->t_total);
}

/* Numeric options into o; returns CLI_GO or an exit code. */
static int read_options(const char *method, const char *rtol, const char *evals,
                        const char *step, const char *size, ro_shoot_options *o)
{
  double v;
  int rc = CLI_GO;
  if (method && (int)(o->method = ro_shoot_method_from_name(method)) < 0)
    return cli_usage_error("shoot", "--method %s: unknown (allowed gradient, nelder-mead)", method);
  if (rtol && (rc = cli_number("shoot", "rtol", rtol, ro_range_closed(1e-14, 1e-2), &o->rtol)) != CLI_GO)
    return rc;
  if (evals && (rc = cli_number("shoot", "max-evals", evals, ro_range_closed(1, 1e9), &v)) != CLI_GO)
    return rc;
  if (evals && v != floor(v))
    return cli_usage_error("shoot", "--max-evals: %s is not an integer (allowed [1, 1e+09])", evals);
  if (evals) o->max_evals = (long)v;
  if (step && (rc = cli_number("shoot", "nm-step", step, ro_range_left_open(0, 10), &o->nm_step)) != CLI_GO)
    return rc;
  if (size && (rc = cli_number("shoot", "nm-size-tol", size, ro_range_left_open(0, 1), &o->nm_size_tol)) != CLI_GO)
    return rc;
  return CLI_GO;
}

static int report(const ro_problem *p, ro_design_result *r, const char *out, int json,
                  double rtol)
{
  ro_error err;
  const char *dir = out ? out : p->output_dir;
  ro_status wst = ro_design_write(dir, p, r, &err);
  if (json) {
    char *txt = ro_design_json(p, r, NULL);
    if (txt) printf("%s\n", txt);
    ro_free(txt);
  } else {
    print_report(p, r, rtol);
    printf("outputs     %s/{summary.json,simulation.csv,history.csv}\n", dir);
  }
  if (wst != RO_OK) return cli_fail(&err);
  return r->converged ? CLI_EXIT_OK : CLI_EXIT_FAILED;
}

int cli_cmd_shoot(int argc, char **argv)
{
  const char *pos[8], *out = NULL, *method = NULL, *rtol = NULL, *evals = NULL, *step = NULL,
             *size = NULL, *veh = NULL;
  int npos = 0, json = 0, quiet = 0, sens_errcon = 0;
  const cli_opt opts[] = {{"method", 0, &method, NULL},  {"rtol", 0, &rtol, NULL},
                          {"max-evals", 0, &evals, NULL}, {"nm-step", 0, &step, NULL},
                          {"nm-size-tol", 0, &size, NULL}, {"json", 0, NULL, &json},
                          {"output", 'o', &out, NULL},     {"quiet", 0, NULL, &quiet},
                          {"sens-errcon", 0, NULL, &sens_errcon}, {"vehicle", 0, &veh, NULL}};
  const cli_spec spec = {"shoot", usage, opts, 10, 1, 1};
  int rc = cli_parse(&spec, argc, argv, pos, &npos);
  if (rc != CLI_GO) return rc;
  ro_shoot_options o = ro_shoot_options_default();
  if ((rc = read_options(method, rtol, evals, step, size, &o)) != CLI_GO) return rc;
  o.sens_errcon = sens_errcon;
  static ro_problem p;
  ro_error err;
  if ((rc = cli_load_problem(pos[0], veh, &p)) != CLI_GO) return rc;
  int lock = -1;                                  /* held to the end of the process */
  if (ro_outdir_check(out ? out : p.output_dir, &err) != RO_OK ||
      ro_outdir_lock(out ? out : p.output_dir, &lock, &err) != RO_OK)
    return cli_fail(&err);
  signal(SIGINT, on_sigint);
  ro_design_result r;
  int saved = cli_stdout_divert();
  ro_status st = ro_shoot_solve(&p, &o, quiet || !p.solver.progress ? NULL : progress, stderr,
                                &r, &err);
  cli_stdout_restore(saved);
  signal(SIGINT, SIG_DFL);
  if (st != RO_OK) {
    ro_design_result_clear(&r);
    return cli_fail(&err);
  }
  rc = report(&p, &r, out, json, o.rtol > 0 ? o.rtol : p.sim.rtol);
  ro_design_result_clear(&r);
  return rc;
}
