/* railopt compare FILE (docs/cli.md, docs/shooting.md section 6): parabola, standard
 * curve, collocation optimum and shooting optimum of one problem, re-simulated at
 * verify_rtol, with the seed's ratios and the agreement of the two optima. */
#include "cli.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "railopt/alloc.h"
#include "railopt/compare.h"
#include "railopt/problem.h"
#include "railopt/report.h"

static const char usage[] =
    "usage: railopt compare FILE [--method gradient|nelder-mead] [--no-mesh-check] [--json]\n"
    "                       [--vehicle FILE] [-o FILE]\n"
    "\n"
    "Computes, on one problem, the 3rd-degree parabola of the same length, the standard\n"
    "curve, the collocation optimum (`railopt solve`) and the shooting optimum\n"
    "(`railopt shoot`), re-simulates each by CVODES at verify_rtol and prints QF1,\n"
    "max |a_b|, max jerk, max |u_j|, min N, coefficients, iterations and wall time; the\n"
    "seed's ratios optimum/parabola and optimum/standard; and whether the two optima agree\n"
    "to the collocation's discretisation error (docs/shooting.md section 6).\n"
    "  --method NAME     the shooting optimizer: gradient (default) or nelder-mead\n"
    "  --no-mesh-check   skip the collocation on the mesh halved (then the coefficients\n"
    "                    are not judged, only the objective)\n"
    "  --vehicle FILE    replace the problem's vehicle by FILE (a vehicle file or a\n"
    "                    wagon2 parameter file; path from the working directory)\n"
    "  --json            print one JSON object instead of the table\n"
    "  -o, --output FILE write the JSON object to FILE as well (atomically)\n"
    "Exit status: 0 the optima agree, 1 they do not (or an optimizer did not converge),\n"
    "2 bad input or unsupported problem, 3 input/output or internal error.\n";

static void on_sigint(int sig)
{
  (void)sig;
  ro_shoot_request_stop();
}

static void print_table(const ro_problem *p, const ro_compare_result *r)
{
  printf("%s (%s of %s, CVODES rtol %g)\n", p->name, ro_objective_name(p->objective.kind),
         p->objective.output, p->verify_rtol);
  printf("%-12s %14s %11s %11s %10s %10s %6s %6s %8s  %s\n", "curve", "QF1 m/s^2",
         "max|a_b|", "max jerk", "max|u| m", "min N", "iter", "sims", "wall/s", "status");
  for (int k = 0; k < RO_CMP_N; k++) {
    const ro_compare_curve *c = &r->curve[k];
    printf("%-12s %14.10f %11.6f %11.6f %10.6f %10.1f %6d %6ld %8.2f  %s\n", c->name, c->qf1,
           c->max_abs_ab, c->max_abs_jerk, c->max_abs_u, c->min_wheel_load, c->iterations,
           c->simulations, c->wall_s, c->status[0] ? c->status : (c->sim_ok ? "" : "FAILED"));
  }
  printf("\ncoefficients %14s %14s %14s %14s %12s\n", "parabola", "standard", "collocation",
         "shooting", "colloc-shoot");
  const ro_compare_curve *c = r->curve;
  for (ro_int i = c[RO_CMP_COLLOCATION].ncoef - 1; i >= 0; i--)
    printf("  A%-2d        %+14.9f %+14.9f %+14.9f %+14.9f %+12.3e\n", (int)i + 3,
           c[RO_CMP_PARABOLA].A[i], c[RO_CMP_STANDARD].A[i], c[RO_CMP_COLLOCATION].A[i],
           c[RO_CMP_SHOOTING].A[i], r->coef_diff[i]);
  printf("\nratios (objective by CVODES)  collocation/parabola %.4f  collocation/standard %.4f\n"
         "                              shooting/parabola    %.4f  shooting/standard    %.4f\n",
         r->ratio_opt_parabola, r->ratio_opt_standard, r->ratio_shoot_parabola,
         r->ratio_shoot_standard);
  printf("optima      J_c - J_s = %.3e (%.2e relative); e_h = %.3e, e_sim = %.3e\n",
         r->obj_diff, r->obj_rel_diff, r->disc_error, r->sim_error);
  if (r->mesh_checked)
    printf("            mesh check h_max = %g: J = %.10f; max|A_c - A_s| = %.4g, 2 max|A(h) - "
           "A(h/2)| = %.4g\n", r->h_fine, r->obj_fine, r->coef_diff_max, r->coef_tol);
  printf("verdict     %s\n", r->verdict);
}

static int write_json(const char *path, const char *txt)
{
  FILE *fp;
  ro_afile *af;
  ro_error err;
  if (cli_output_open(path, &fp, &af, &err) != RO_OK) return cli_fail(&err);
  fprintf(fp, "%s\n", txt);
  if (cli_output_close(fp, af, &err) != RO_OK) return cli_fail(&err);
  return CLI_EXIT_OK;
}

int cli_cmd_compare(int argc, char **argv)
{
  const char *pos[8], *out = NULL, *method = NULL, *veh = NULL;
  int npos = 0, json = 0, no_mesh = 0;
  const cli_opt opts[] = {{"method", 0, &method, NULL}, {"no-mesh-check", 0, NULL, &no_mesh},
                          {"json", 0, NULL, &json}, {"output", 'o', &out, NULL},
                          {"vehicle", 0, &veh, NULL}};
  const cli_spec spec = {"compare", usage, opts, 5, 1, 1};
  int rc = cli_parse(&spec, argc, argv, pos, &npos);
  if (rc != CLI_GO) return rc;
  ro_compare_options o = ro_compare_options_default();
  o.mesh_check = !no_mesh;
  if (method && (int)(o.shoot.method = ro_shoot_method_from_name(method)) < 0)
    return cli_usage_error("compare", "--method %s: unknown (allowed gradient, nelder-mead)", method);
  static ro_problem p;
  static ro_compare_result r;
  ro_error err;
  if ((rc = cli_load_problem(pos[0], veh, &p)) != CLI_GO) return rc;
  signal(SIGINT, on_sigint);
  int saved = cli_stdout_divert();
  ro_status st = ro_compare_run(&p, &o, &r, &err);
  cli_stdout_restore(saved);
  signal(SIGINT, SIG_DFL);
  if (st != RO_OK) return cli_fail(&err);
  char *txt = ro_compare_json(&p, &r);
  if (!txt) {
    ro_error_set(&err, RO_ERR_NOMEM, "compare: out of memory");
    return cli_fail(&err);
  }
  rc = CLI_EXIT_OK;
  if (json) printf("%s\n", txt);
  else print_table(&p, &r);
  if (out) rc = write_json(out, txt);
  ro_free(txt);
  if (rc != CLI_EXIT_OK) return rc;
  return r.agree ? CLI_EXIT_OK : CLI_EXIT_FAILED;
}
