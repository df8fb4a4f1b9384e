/* railopt solve FILE (docs/cli.md, docs/collocation.md): the collocation optimum of a problem
 * file, with the progress log, the verification block and the outputs. */
#include "cli.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>


#include "railopt/alloc.h"
#include "railopt/pipeline.h"
#include "railopt/problem.h"
#include "railopt/report.h"
#include "railopt/sensitivity.h"
#include "railopt/shoot.h"
#include "railopt/solver.h"

static const char usage[] =
    "usage: railopt solve FILE [--vehicle FILE] [--json] [-o DIR]\n"
    "                     [--check-derivatives [--all | --columns N]]\n"
    "                     [--mesh-study] [--polish] [--warm-start DIR] [--quiet]\n"
    "                     [--multistart N [--seed S]] [--allow-ipopt-files]\n"
    "                     [--sensitivity NAMES]\n"
    "\n"
    "Solves the problem by direct collocation and Ipopt, then verifies the optimum:\n"
    "residuals recomputed from the raw problem, boundary conditions, KKT residuals, and\n"
    "the objective re-simulated by CVODES.  Prints the Ipopt progress (stderr), the\n"
    "status, the optimum coefficients, the verification block and timings; writes\n"
    "summary.json, solution.csv, simulation.csv and history.csv to the output folder.\n"
    CLI_VEHICLE_HELP
    "  --json               print the JSON summary on stdout instead of the text report\n"
    "  -o, --output DIR     output folder (default: [output] dir of the problem)\n"
    "  --check-derivatives  compare the NLP Jacobian and Hessian with central differences\n"
    "                       at the initial point and stop: PASS (exit 0) if every entry is\n"
    "                       within 1e-6 (Jacobian) and 1e-4 (Hessian) relative, else FAIL\n"
    "                       (exit 1), with the worst entries named; by default on the\n"
    "                       parameters' columns and 300 others drawn with a fixed seed,\n"
    "                       every entry of each; progress on stderr\n"
    "  --all                with --check-derivatives: every column (slow on big meshes)\n"
    "  --columns N          with --check-derivatives: N sampled columns instead of 300\n"
    "  --mesh-study         solve at h, h/2, h/4 and print objective, coefficients and the\n"
    "                       observed order of convergence\n"
    "  --polish             then gradient shooting from the optimum (docs/shooting.md\n"
    "                       section 9): the optimum of the CVODES objective itself, free of\n"
    "                       the mesh's error; its outputs in DIR/polish/\n"
    "  --warm-start DIR     start from the solution in DIR (an earlier solve's output\n"
    "                       folder: its curve, mesh and multipliers; a neighbouring case on\n"
    "                       the same route topology will do; docs/collocation.md 14)\n"
    "  --multistart N       solve from N starting curves (1..64): standard, parabola,\n"
    "                       N-2 random; the distinct local optima; writes the best one\n"
    "                       (docs/collocation.md 16)\n"
    "  --seed S             seed of the random starts (integer, default 1)\n"
    "  --quiet              no progress log\n"
    "  --allow-ipopt-files  let the problem file name Ipopt's files ([ipopt] output_file,\n"
    "                       option_file_name, [solver] option_file; refused otherwise)\n"
    "  --sensitivity NAMES  d(optimum)/d(parameter) from the KKT system, for each of the\n"
    "                       comma-separated NAMES, e.g. vehicle.speed,route.radius\n"
    "                       (docs/sensitivity.md)\n"
    "--check-derivatives and --mesh-study write no files and take none of --json, -o,\n"
    "--polish, --warm-start (nor each other).  Ipopt's own output (print_level, messages\n"
    "on rejected options) goes to stderr: stdout holds the report or the JSON only.\n"
    "Exit status: 0 converged (and polished), 1 not converged or verification failed,\n"
    "2 bad input (also a problem --polish cannot shoot: path bounds, other objectives),\n"
    "3 input/output or internal error (also an output folder that cannot be written,\n"
    "found before solving, and a failed write to standard output).  Ctrl-C, and\n"
    "[solver] time_limit, stop Ipopt; if it is still busy 2 s later (inside one long\n"
    "iteration) the last iterate is written without waiting: marked not converged,\n"
    "exit 1.  A second Ctrl-C ends at once.\n";

static void on_sigint(int sig)
{
  (void)sig;
  ro_solver_request_stop();
}

static void progress(void *ctx, const ro_iter *it)
{
  FILE *fp = ctx;
  if (it->iter == 0)
    fprintf(fp, "%4s %15s %9s %9s %6s %9s %9s %9s %8s\n", "iter", "objective", "inf_pr",
            "inf_du", "lg(mu)", "||d||", "alpha_pr", "alpha_du", "time/s");
  fprintf(fp, "%4d%c %14.9e %9.2e %9.2e %6.1f %9.2e %9.2e %9.2e %8.2f\n", it->iter,
          it->restoration ? 'r' : ' ', it->obj, it->inf_pr, it->inf_du,
          it->mu > 0 ? log10(it->mu) : -99.0, it->d_norm, it->alpha_pr, it->alpha_du,
          it->wall_s);
  fflush(fp);
}

static void print_coeffs(const ro_problem *p, const char *title, const double *A, ro_int n)
{
  printf("%s\n", title);
  for (ro_int i = n - 1; i >= 0; i--) {
    char name[16];
    printf("  %-3s = %+.12f\n", ro_curve_coef_name(&p->route.curve, i, name, sizeof name), A[i]);
  }
}

static const char *const form_names[] = {"slacks", "band", "exact"}; /* ro_mesh_form */

/* The estimated errors beside the true one and every NLP of the solve (docs/cli.md). */
/* With [scenario NAME] sections: each scenario's QF1 on the collocation solution and by
 * its own CVODES run (docs/cli.md, "scenarios"), in place of the one vehicle's QF1; under
 * the worst case the active one, of largest weight x QF1 (docs/collocation.md 5.7). */
static void print_scenarios(const ro_problem *p, const ro_design_result *r)
{
  ro_int act = -1;
  for (ro_int i = 0; p->objective.worst && i < p->nscen && i < r->nscen; i++)
    if (p->scen[i].role == RO_ROLE_OBJECTIVE &&
        (act < 0 || p->scen[i].weight * r->scen[i].qf1 > p->scen[act].weight * r->scen[act].qf1))
      act = i;
  for (ro_int i = 0; i < p->nscen && i < r->nscen; i++) {
    const ro_scenario *c = &p->scen[i];
    printf("scenario    %s (%s, weight %g, %g m/s): QF1 %.10g m/s^2 (collocation), %.10g "
           "(its own CVODES run, rtol %g)%s\n", c->name,
           c->role == RO_ROLE_OBJECTIVE ? "objective" : "constraint", c->weight, c->v,
           r->scen[i].qf1, r->scen[i].qf1_sim, p->verify_rtol,
           i == act ? ", active (worst case)" : "");
  }
}

static void print_mesh(const ro_problem *p, const ro_design_result *r)
{
  if (r->nmesh == 0) return;
  printf("            estimated error %.2e relative (collocation's own estimate, "
          "docs/collocation.md 13), true %.2e (CVODES)\n", r->err_objective, r->objective_rel_diff);
  printf("mesh        %s, %d intervals; mesh_tol %g: %s; estimated state error %.2e\n",
          ro_scheme_name(p->mesh.scheme), r->sizes.nintervals, r->mesh_tol,
          !(r->mesh_tol > 0) ? "no refinement" : r->mesh_reached ? "reached" : "NOT reached",
          r->err_state);
  printf("            %-3s %9s %8s %-6s %-4s %-10s %5s %16s %10s %10s %8s\n", "NLP",
          "intervals", "vars", "|y|", "warm", "status", "iter", "objective", "est. error",
          "est. state", "time/s");
  for (int k = 0; k < r->nmesh; k++) {
    const ro_mesh_record *m = &r->mesh[k];
    printf("            %-3d %9d %8d %-6s %-4s %-10s %5d %16.10g %10.2e %10.2e %8.2f\n", k + 1,
            m->nintervals, m->nvar, form_names[m->form], m->warm ? "yes" : "no",
            ro_solve_status_name(m->status), m->iterations, m->objective, m->err_objective,
            m->err_state, m->wall_s);
  }
}

/* The problem solved: file, route, speed, transition and its family. */
static void print_problem(const ro_problem *p)
{
  const ro_route *rt = &p->route;
  printf("problem     %s (%s): R = %g m, H = %g m, v = %g m/s, l0 = %g m, %s", p->path,
         p->name, rt->R, rt->H, p->v, rt->l0, ro_family_name(rt->curve.family));
  if (rt->curve.family == RO_FAM_POLY || rt->curve.family == RO_FAM_STANDARD)
    printf(" of degree %d", rt->curve.degree);
  if (rt->curve.family == RO_FAM_SPLINE) printf(" on %d knots", (int)rt->curve.nknot);
  printf(", vehicle %s\n", p->model);
}

/* What the objective's output measures, and in which frame (docs/model.md section 10). */
static void print_measure(const ro_problem *p)
{
  static const char *const what[][2] = {
      {"a_b", "car-body lateral acceleration y_b'' relative to the track frame F(s), "
              "which follows the heading but not the cant"},
      {"a_t", "car-body lateral acceleration in the canted track plane"},
      {"a_p", "lateral specific force felt by passengers, in the rolled body axes"}};
  const char *o = p->objective.output, *d = "a model output";
  for (size_t k = 0; k < sizeof what / sizeof what[0]; k++)
    if (strcmp(o, what[k][0]) == 0) d = what[k][1];
  printf("comfort     measure %s: %s (docs/model.md 10); QF1 is mean |a_b|\n", o, d);
}

/* The feasibility phase's line (docs/collocation.md 15), when it ran. */
static void print_feasibility(const ro_feasibility *F)
{
  if (!F->ran) return;
  printf("feasibility %s: %s, %d iterations, %.2f s on a %g m mesh\n",
         F->conflict ? "CONFLICT" : "ok", ro_solve_status_name(F->status), F->iterations,
         F->wall_s, F->h);
  if (F->conflict) printf("            %s\n", F->message);
}

/* Shadow prices of the active bounds and, when asked for, the parameter derivatives
 * (docs/sensitivity.md). */

/* "objective   sum|worst of N terms W*KIND(NAME) + ... = J". */
static void print_terms(const ro_objective_spec *o, const ro_design_result *r)
{
  if (o->pct) { /* the NLP's upper bound; CVODES: the standard's (docs/comfort.md 10) */
    printf("objective   P_CT %s %% (EN 12299, NLP's upper bound) = %.10g (collocation)\n",
           o->pct == 1 ? "standing" : "seated", r->objective);
    return;
  }
  printf("objective   %s of %d terms", o->worst ? "worst case" : "sum", o->nterm);
  for (int t = 0; t < o->nterm; t++)
    printf("%s%g*%s(%s)", t ? " + " : " ", o->term[t].weight, ro_objective_name(o->term[t].kind),
           o->term[t].output);
  printf(" = %.10g (collocation)\n", r->objective);
}

static void print_sensitivity(const ro_problem *p, const ro_design_result *r)
{
  const ro_sens_result *S = &r->sens;
  for (ro_int k = 0; k < S->nshadow; k++) {
    const ro_shadow_price *P = &S->shadow[k];
    printf("%s %s:%d: %s %s bound %g: d objective / d bound = %+.6e (%d active points)\n",
           k ? "           " : "shadow     ", p->path, P->line, P->name,
           P->upper ? "upper" : "lower", P->bound, P->price, (int)P->nactive);
  }
  if (S->message[0]) printf("sensitivity %s\n", S->message);
  if (!S->computed) return;
  const ro_nlp_sens_info *I = &S->kkt;
  printf("sensitivity KKT order %d (%d nonzeros), %d active inequality rows, %d weakly active, "
         "rcond %.1e, residual %.1e; %.3f s (KLU %.3f s)\n", (int)I->dim, (int)I->nnz,
         (int)I->n_rows_active, (int)I->n_weak, I->rcond, I->resid, S->wall_s, I->wall_s);
  for (ro_int k = 0; k < S->np; k++) {
    const ro_sens_param *q = &S->p[k];
    printf("  d/d %s (= %g, step %.2e): objective %+.9e, dL/dp %+.9e (NLP objective %+.9e)\n",
           q->name, q->value, q->h, q->qf1, q->dl, q->objective_nlp);
    for (ro_int i = r->ncoef - 1; i >= 0; i--) printf("    dA%-2d %+.9e\n", (int)i + 3, q->coef[i]);
    if (q->l0 != 0) printf("    dl0  %+.9e (length = rule)\n", q->l0);
  }
}

void cli_solve_print_report(const ro_problem *p, const ro_design_result *r)
{
  printf("\n");
  print_problem(p);
  print_measure(p);
  printf("status      %s (Ipopt: %s), %d iterations\n",
         r->converged ? "converged" : ro_solve_status_name(r->info.status),
         r->info.ipopt_status_name, r->info.iterations);
  if (r->hint[0]) printf("hint        %s\n", r->hint);
  print_feasibility(&r->feas);
  const ro_objective_spec *o = &p->objective;
  if (o->nterm > 0) /* the weighted sum or worst case (docs/problem-file.md, "[objective]") */
    print_terms(o, r);
  else
    printf("objective   %s of %s = %.10g (collocation)\n", ro_objective_name(o->kind),
           o->output, r->objective);
  printf("            %.10g (CVODES, rtol %g), relative difference %.2e\n", r->objective_sim,
         p->verify_rtol, r->objective_rel_diff);
  printf("            starting curve: %.10g (CVODES)\n", r->objective_init_sim);
  if (p->nscen) print_scenarios(p, r);
  else if (!(p->objective.kind == RO_OBJ_MEAN_ABS && strcmp(p->objective.output, "a_b") == 0))
    printf("QF1         %.10g m/s^2 = mean |a_b| (CVODES, rtol %g); starting curve %.10g\n",
           r->sim_opt.ok ? r->sim_opt.qf1 : NAN, p->verify_rtol,
           r->sim_init.ok ? r->sim_init.qf1 : NAN);
  print_mesh(p, r);
  if (r->length_free) /* docs/problem-file.md, "Free length" */
    printf("length      l0 = %.9g m (free in [%g, %g] m; arc %.6g m; length cost %g per m: "
           "%.6g, not in the objective above)\n", r->l0, p->l0_min, p->l0_max,
           p->route.La - (r->l0 - p->route.l0), p->length_cost, r->length_cost);
  print_coeffs(p, "coefficients", r->A, r->ncoef);
  print_sensitivity(p, r);
  printf("verification (recomputed from the raw problem)\n");
  printf("  max |defect| / state scale  %.2e\n", r->check.defect_max);
  printf("  path bound violation         %.2e\n", r->check.bound_viol);
  printf("  variable bound violation     %.2e\n", r->check.var_bound_viol);
  for (ro_int k = 0; k < r->nbc; k++)
    printf("  boundary condition %-9s %.2e\n", r->bc_name[k], r->bc_res[k]);
  printf("  KKT: primal %.2e, dual %.2e, complementarity %.2e (unscaled)\n",
         r->info.kkt_primal, r->info.kkt_dual, r->info.kkt_compl);
  printf("  Ipopt's last scaled inf_pr %.2e, inf_du %.2e (objective scaled by %.3g)\n",
         r->info.inf_pr, r->info.inf_du, r->info.obj_scaling);
  cli_print_resim(p, &r->sim_opt, "  ");
  if (r->sizes.ncon > 0)
    printf("NLP         %d variables, %d constraints, %d Jacobian and %d Hessian nonzeros\n",
           r->sizes.nvar, r->sizes.ncon, r->sizes.nnz_jac, r->sizes.nnz_hess);
  else printf("NLP         %d variables (the solve did not return: no more known)\n", r->sizes.nvar);
  int fallback = strcmp(r->hessian_used, "exact") != 0 && strcmp(r->hessian_used, "not known") != 0;
  printf("Hessian     %s%s\n", r->hessian_used, p->solver.hessian == RO_HESSIAN_EXACT &&
         fallback ? " (no analytic second derivatives of the "
         "model: hessian = exact falls back to central differences of the Jacobian)" : "");
  printf("timings/s   setup %.3f, initial simulation %.3f, transcription %.3f, Ipopt %.3f\n"
         "            (callbacks %.3f of which Hessian %.3f; Ipopt and linear solver %.3f),\n"
         "            verification %.3f, total %.3f; peak memory %.1f MB\n",
         r->t_setup, r->t_guess, r->t_transcription, r->t_solve, r->info.t_callbacks,
         r->info.t_hess, r->info.t_solver, r->t_verify, r->t_total, r->peak_rss_kb / 1024.0);
}

/* Progress of the derivative check on stderr: a line every 2 s and at the end. */
static void check_progress(void *ctx, ro_int done, ro_int total, double t)
{
  double *next = ctx;
  if (t < *next && done < total) return;
  *next = t + 2.0;
  fprintf(stderr, "derivative check: %d of %d columns, %.1f s", (int)done, (int)total, t);
  if (done < total) fprintf(stderr, " (about %.0f s left)", t / done * (total - done));
  fprintf(stderr, "\n");
}

/* One matrix's block of the check's report: counts, verdict and worst entries. */
static void print_check_part(const char *what, const char *rows, ro_int checked,
                             ro_int failed, ro_int missing, double worst, double tol,
                             const ro_deriv_entry *top, int ntop)
{
  int ok = worst <= tol && missing == 0;
  printf("%-9s %s: %d entries compared, worst relative error %.2e (tolerance %.0e); "
         "%d above it, %d difference entries outside the pattern\n", what, ok ? "PASS" : "FAIL",
         (int)checked, worst, tol, (int)failed, (int)missing);
  for (int k = 0; k < ntop; k++)
    printf("  %.2e  %s %d: %s\n           column %d: %s\n           analytic %+.10e, "
           "difference %+.10e\n", top[k].rel, rows, (int)top[k].row, top[k].row_name,
           (int)top[k].col, top[k].col_name, top[k].analytic, top[k].fd);
}

static int run_check(const ro_problem *p, int all, ro_int ncols, int quiet)
{
  double next = 0.0;
  ro_design_options opt = {.check_derivatives = 1, .deriv_atol = 1e-9, .no_solve = 1,
                           .deriv_columns = all ? 0 : ncols,
                           .deriv_progress = quiet ? NULL : check_progress,
                           .deriv_progress_ctx = &next};
  ro_design_result r;
  ro_error err;
  int saved = cli_stdout_divert();
  ro_status st = ro_design_solve(p, &opt, NULL, NULL, &r, &err);
  cli_stdout_restore(saved);
  if (st != RO_OK) {
    ro_design_result_clear(&r);
    return cli_fail(&err);
  }
  const ro_deriv_check *d = &r.deriv;
  printf("derivative check at the initial point (docs/collocation.md section 6): %d of %d "
         "columns differenced, each in full", (int)d->ncols, (int)d->n);
  if (d->ncols < d->n)
    printf(" (the parameters' and %d drawn with seed %llu; --all: every column)",
           (int)ncols, RO_DERIV_SEED);
  printf("\n");
  print_check_part("Jacobian", "row", d->jac_checked, d->jac_failed, d->jac_missing,
                   d->jac_worst, RO_DERIV_JAC_TOL, d->jac_top, d->njac_top);
  print_check_part("Hessian", "variable", d->hess_checked, d->hess_failed, d->hess_missing,
                   d->hess_worst, RO_DERIV_HESS_TOL, d->hess_top, d->nhess_top);
  int ok = ro_deriv_check_passed(d);
  printf("verdict   %s\n", ok ? "PASS" : "FAIL");
  ro_design_result_clear(&r);
  return ok ? CLI_EXIT_OK : CLI_EXIT_FAILED;
}

/* An observed order in a column of width w, "-" where none could be computed. */
static void print_order(double q, int w)
{
  if (isnan(q)) printf(" %*s", w, "-");
  else printf(" %*.2f", w, q);
}

static int run_mesh_study(const ro_problem *p)
{
  ro_mesh_level lev[3];
  ro_error err;
  int saved = cli_stdout_divert();
  ro_status st = ro_design_mesh_study(p, 3, lev, &err);
  cli_stdout_restore(saved);
  if (st != RO_OK) return cli_fail(&err);
  printf("%8s %8s %8s %-10s %5s %16s %16s %11s %13s %8s\n", "h_max", "h_min", "vars", "status",
         "iter", "objective", "CVODES", "order(coll)", "order(CVODES)", "time/s");
  for (int k = 0; k < 3; k++) {
    printf("%8.4g %8.4g %8d %-10s %5d %16.10g %16.10g", lev[k].h_max, lev[k].h_min,
           lev[k].nvar, ro_solve_status_name(lev[k].status), lev[k].iterations, lev[k].objective,
           lev[k].objective_sim);
    print_order(lev[k].order, 11), print_order(lev[k].order_sim, 13);
    printf(" %8.2f\n", lev[k].wall_s);
  }
  printf("order(coll): log2(|J(h) - J(h/2)| / |J(h/2) - J(h/4)|) of the collocation objective;"
         "\norder(CVODES): the same of the CVODES objective of each level's curve (verify_rtol);"
         "\n'-': not computable (fewer than three levels, or a difference at the rounding floor;"
         "\ndocs/collocation.md section 5.4)\n");
  for (int k = 0; k < 3; k++) {
    char t[64];
    snprintf(t, sizeof t, "coefficients at h_max = %g", lev[k].h_max);
    print_coeffs(p, t, lev[k].A, p->route.curve.ncoef);
  }
  for (int k = 0; k < 3; k++)
    if (lev[k].status != RO_SOLVE_CONVERGED) return CLI_EXIT_FAILED;
  return CLI_EXIT_OK;
}

/* The polish block of the text report: the shooting result against the collocation's. */
static void print_polish(const ro_problem *p, const ro_design_result *c,
                         const ro_design_result *r, const char *dir)
{
  double dA, rel;
  ro_shoot_polish_change(c, r, &dA, &rel);
  printf("polish      gradient shooting from the collocation optimum (docs/shooting.md "
         "section 9)\n");
  printf("status      %s (%s), %d iterations, %ld simulations, %.2f s\n",
         r->converged ? "converged" : ro_solve_status_name(r->info.status),
         r->info.ipopt_status_name, r->info.iterations, r->n_sim, r->t_total);
  printf("objective   %.12f (CVODES, verify_rtol), collocation optimum %.12f: relative "
         "change %+.2e\n", r->objective_sim, c->objective_sim, rel);
  print_coeffs(p, "coefficients (polished)", r->A, r->ncoef);
  printf("            max |A_polished - A_collocation| = %.3e\n", dA);
  printf("outputs     %s/polish/{summary.json,simulation.csv,history.csv}\n", dir);
}

/* Shooting from the collocation optimum r; its outputs in dir/polish. */
static int run_polish(const ro_problem *p, const ro_design_result *r, const char *dir,
                      int quiet, ro_design_result *pol)
{
  ro_error err;
  char sub[RO_PATH_LEN + 16];
  snprintf(sub, sizeof sub, "%s/polish", dir);
  ro_shoot_options o = ro_shoot_options_default();
  signal(SIGINT, on_sigint);
  int saved = cli_stdout_divert();
  ro_status st = ro_shoot_polish(p, r, &o, quiet || !p->solver.progress ? NULL : progress,
                                 stderr, pol, &err);
  cli_stdout_restore(saved);
  signal(SIGINT, SIG_DFL);
  if (st != RO_OK) return cli_fail(&err);
  if (ro_design_write(sub, p, pol, &err) != RO_OK) return cli_fail(&err);
  return CLI_EXIT_OK;
}

/* --check-derivatives and --mesh-study print their own tables and write no files: the
 * options they would ignore are refused rather than dropped (docs/cli.md). */
static int refuse_ignored(int check, int study, int json, const char *out, int polish,
                          const char *warm, const char *sens)
{
  if (!check && !study) return CLI_GO;
  const char *mode = check ? "--check-derivatives" : "--mesh-study";
  const struct { int given; const char *name; } other[] = {
      {check && study, "--mesh-study"}, {json, "--json"}, {out != NULL, "-o/--output"},
      {polish, "--polish"}, {warm != NULL, "--warm-start"}, {sens != NULL, "--sensitivity"}};
  for (size_t k = 0; k < sizeof other / sizeof other[0]; k++)
    if (other[k].given)
      return cli_usage_error("solve", "%s cannot be combined with %s (it would be ignored)",
                             mode, other[k].name);
  return CLI_GO;
}

/* --sensitivity NAMES: split at commas into names[], each checked against the problem
 * before solving (exit 2 naming the allowed ones). */
static int sens_names(const ro_problem *p, const char *text, char *buf, size_t len,
                      const char **names, ro_design_options *o)
{
  ro_error err;
  double v;
  if (strlen(text) >= len || !text[0])
    return cli_usage_error("solve", "--sensitivity: give 1 to %d comma-separated names (at most %d "
                           "characters)", RO_SENS_MAX_PARAMS, (int)len - 1);
  snprintf(buf, len, "%s", text);
  o->nsens = 0;
  for (char *save = NULL, *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
    if (o->nsens == RO_SENS_MAX_PARAMS)
      return cli_usage_error("solve", "--sensitivity: more than %d names", RO_SENS_MAX_PARAMS);
    if (ro_problem_param_get(p, t, &v, &err) != RO_OK) return cli_fail(&err);
    names[o->nsens++] = t;
  }
  o->sens_names = names;
  return CLI_GO;
}

/* The solve of `railopt solve`, run by the worker thread (cli_watch); static, since a
 * worker the watchdog gave up on still writes into it. */
static struct {
  const ro_problem *p;
  ro_design_options opt;
  ro_progress_fn progress;
  void *progress_ctx;
  ro_design_result r;
  ro_error err;
  ro_status st;
} run;

static void run_solve(void *unused)
{
  (void)unused;
  run.st = ro_design_solve(run.p, &run.opt, run.progress, run.progress_ctx, &run.r, &run.err);
}

/* The outputs of a solve r: files (summary.json last), the polish, the report; r cleared. */
static int finish(const ro_problem *p, ro_design_result *r, const char *dir, int json,
                  int polish, int quiet)
{
  ro_error err;
  ro_design_result pol;
  memset(&pol, 0, sizeof pol);
  ro_status wst = ro_design_write_files(dir, r, &err);  /* summary.json last */
  if (wst == RO_OK && r->warm) wst = ro_warm_start_write(dir, r->warm, &err);
  if (wst == RO_OK) wst = ro_design_write_summary(dir, p, r, &err);
  int conv = r->converged && r->sim_opt.ok, prc = CLI_EXIT_OK, polished = 0;
  if (wst == RO_OK && polish && conv) {
    prc = run_polish(p, r, dir, quiet, &pol);
    polished = prc == CLI_EXIT_OK;
  }
  if (json) {
    char *txt = ro_design_json(p, r, polished ? &pol : NULL);
    if (txt) printf("%s\n", txt);
    ro_free(txt);
  } else {
    cli_solve_print_report(p, r);
    printf("outputs     %s/{summary.json,solution.csv,simulation.csv,history.csv}\n", dir);
    if (polished) print_polish(p, r, &pol, dir);
    if (polish && !conv) printf("polish      skipped: the collocation did not converge\n");
  }
  int ok = conv && (!polish || (polished && pol.converged && pol.sim_opt.ok));
  ro_design_result_clear(r);
  ro_design_result_clear(&pol);
  if (wst != RO_OK) return cli_fail(&err);
  if (prc != CLI_EXIT_OK) return prc;
  return ok ? CLI_EXIT_OK : CLI_EXIT_FAILED;
}

/* The watchdog gave up on the worker (status st, why): the outputs from the solver's
 * snapshot of the last iterate, built from the read-only problem only. */
static int report_abandoned(const ro_problem *p, const ro_design_options *opt, int st,
                            const char *why, double t0, const char *dir, int json, int polish)
{
  ro_design_result r;
  ro_error err;
  fprintf(stderr, "railopt solve: %s: writing the last iterate\n", why);
  if (ro_design_result_snapshot(p, opt, (ro_solve_status)st, why, &r, &err) != RO_OK) {
    ro_design_result_clear(&r);
    return cli_fail(&err);
  }
  r.t_total = cli_now() - t0;
  return finish(p, &r, dir, json, polish, 1);
}

/* --multistart N (an integer in [1, RO_MULTISTART_MAX]) and --seed S (an integer in
 * [0, 2^53]); neither with the options that run another mode or start (other). */
static int multistart_args(const char *ms_text, const char *seed_text, int other,
                           double *nstarts, unsigned long long *seed)
{
  if (!ms_text && seed_text) return cli_usage_error("solve", "--seed belongs to --multistart");
  if (!ms_text) return CLI_GO;
  if (other)
    return cli_usage_error("solve", "--multistart cannot be combined with --check-derivatives, "
                           "--mesh-study, --polish, --warm-start or --sensitivity");
  int rc = cli_number("solve", "multistart", ms_text, (ro_range){1, RO_MULTISTART_MAX, 0, 0},
                      nstarts);
  if (rc != CLI_GO) return rc;
  if (*nstarts != floor(*nstarts))
    return cli_usage_error("solve", "--multistart: %s is not an integer (allowed [1, %d])",
                           ms_text, RO_MULTISTART_MAX);
  double s = (double)*seed;
  if (seed_text && (rc = cli_number("solve", "seed", seed_text, (ro_range){0, 0x1p53, 0, 0},
                                    &s)) != CLI_GO)
    return rc;
  if (s != floor(s))
    return cli_usage_error("solve", "--seed: %s is not an integer (allowed [0, 2^53])", seed_text);
  *seed = (unsigned long long)s;
  return CLI_GO;
}

int cli_cmd_solve(int argc, char **argv)
{
  const char *pos[8], *out = NULL, *veh = NULL, *warm_dir = NULL, *cols_text = NULL;
  const char *sens = NULL;
  const char *ms_text = NULL, *seed_text = NULL;
  int npos = 0, json = 0, check = 0, study = 0, quiet = 0, polish = 0, all = 0;
  const cli_opt opts[] = {{"json", 0, NULL, &json},
                          {"vehicle", 0, &veh, NULL},
                          {"output", 'o', &out, NULL},
                          {"check-derivatives", 0, NULL, &check},
                          {"mesh-study", 0, NULL, &study},
                          {"polish", 0, NULL, &polish},
                          {"warm-start", 0, &warm_dir, NULL},
                          {"quiet", 0, NULL, &quiet},
                          {"all", 0, NULL, &all},
                          {"columns", 0, &cols_text, NULL},
                          {"sensitivity", 0, &sens, NULL},
                          {"multistart", 0, &ms_text, NULL},
                          {"seed", 0, &seed_text, NULL}};
  const cli_spec spec = {"solve", usage, opts, 13, 1, 1};
  int rc = cli_parse(&spec, argc, argv, pos, &npos);
  if (rc != CLI_GO) return rc;
  double ncols = RO_DERIV_SAMPLE;
  if ((all || cols_text) && !check)
    return cli_usage_error("solve", "--all and --columns belong to --check-derivatives");
  if (cols_text && (rc = cli_number("solve", "columns", cols_text, (ro_range){1, 1e7, 0, 0},
                                    &ncols)) != CLI_GO)
    return rc;
  if (ncols != floor(ncols))
    return cli_usage_error("solve", "--columns: %s is not an integer (allowed [1, 1e+07])", cols_text);
  if ((rc = refuse_ignored(check, study, json, out, polish, warm_dir, sens)) != CLI_GO) return rc;
  double nstarts = 0;
  unsigned long long seed = RO_MULTISTART_SEED;
  if ((rc = multistart_args(ms_text, seed_text, check || study || polish || warm_dir || sens,
                            &nstarts, &seed)) != CLI_GO)
    return rc;
  static ro_problem p;
  ro_error err;
  if ((rc = cli_load_problem(pos[0], veh, &p)) != CLI_GO) return rc;
  if (check) return run_check(&p, all, (ro_int)ncols, quiet);
  if (study) return run_mesh_study(&p);
  if (polish && ro_shoot_check(&p, &err) != RO_OK) return cli_fail(&err);  /* before solving */
  static char names_buf[1024];
  const char *names[RO_SENS_MAX_PARAMS];
  ro_design_options sopt = {0};                   /* the names, checked before solving */
  if (sens && (rc = sens_names(&p, sens, names_buf, sizeof names_buf, names, &sopt)) != CLI_GO)
    return rc;
  const char *dir = out ? out : p.output_dir;
  int lock = -1;                                  /* held to the end of the process */
  if (ro_outdir_check(dir, &err) != RO_OK || ro_outdir_lock(dir, &lock, &err) != RO_OK)
    return cli_fail(&err);                                               /* before solving */
  if (ms_text) return cli_solve_multistart(&p, dir, (int)nstarts, seed, json, quiet);
  ro_warm_start *warm = NULL;
  if (warm_dir && ro_warm_start_load(warm_dir, &warm, &err) != RO_OK) return cli_fail(&err);
  run.p = &p, run.opt = (ro_design_options){.warm = warm, .warm_mesh = 1, .nsens = sopt.nsens,
                                           .sens_names = sopt.sens_names};
  run.progress = quiet || !p.solver.progress ? NULL : progress, run.progress_ctx = stderr;
  char why[96];
  double t0 = cli_now();
  int saved = cli_stdout_divert();
  int gave_up = cli_watch(run_solve, NULL, why, sizeof why);
  cli_stdout_restore(saved);
  if (gave_up) cli_watch_exit(report_abandoned(&p, &run.opt, gave_up, why, t0, dir, json, polish));
  ro_warm_start_free(warm);
  if (run.st != RO_OK) {
    ro_design_result_clear(&run.r);
    return cli_fail(&run.err);
  }
  return finish(&p, &run.r, dir, json, polish, quiet);
}
