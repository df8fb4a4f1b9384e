/* railopt simulate FILE [--curve NAME] [--coefficients FILE] [--vehicle FILE] [--json] [-o DIR]
 * (docs/cli.md, docs/simulation.md): one CVODES run of the problem's vehicle along its
 * route, the trajectory as CSV and a summary. */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "railopt/alloc.h"
#include "railopt/fileio.h"
#include "railopt/model.h"
#include "railopt/pipeline.h"
#include "railopt/problem.h"
#include "railopt/report.h"
#include "railopt/sim.h"

static const char usage[] =
    "usage: railopt simulate FILE [--curve NAME] [--coefficients FILE] [--vehicle FILE]\n"
    "                        [--json] [-o DIR]\n"
    "\n"
    "Simulates the problem's vehicle along its route with CVODES ([simulation] settings)\n"
    "and prints QF1 = (1/Lc) int |a_b| ds, max |a_b|, max |u_j|, min N, max Y/Q.  Writes\n"
    "the trajectory (states, outputs incl. a_b, a_t, N, Y/Q, flange proximity, jerk,\n"
    "geometry) atomically to DIR/simulation_<curve>.csv.\n"
    "  --curve NAME          the transition: standard (standard curve of the problem's\n"
    "                        degree), parabola (or clothoid: the same, its curvature is\n"
    "                        linear), or a family: bloss, cosine, sine,\n"
    "                        helmert, viennese (default: the problem's starting curve)\n"
    "  --coefficients FILE   polynomial coefficients, one `A3 = value` line each (A3 ...\n"
    "                        An of the problem's degree n; absent ones are 0)\n"
    "  --vehicle FILE        replace the problem's vehicle by FILE (a vehicle file or a\n"
    "                        wagon2 parameter file; path from the working directory)\n"
    "  --json                print one JSON object instead of the text summary\n"
    "  -o, --output DIR      output folder (default: [output] dir of the problem)\n"
    "Exit status: 0 completed, 1 simulation failed (wheel lift, non-finite values),\n"
    "2 bad input or usage, 3 input/output error.\n";

static void print_objective(const ro_problem *p, const ro_sim_result *r)
{
  cli_print_objective(&p->objective, r->ok ? ro_sim_objective(r, &p->objective) : NAN, "");
}

/* The figures of one vehicle's run r, with p's objective line after QF1 (p NULL: none). */
static void print_figures(const ro_sim_result *r, const ro_problem *p)
{
  printf("QF1         %.10g m/s^2   (track-plane a_t: %.10g m/s^2)\n", r->qf1, r->qf1_at);
  if (p) print_objective(p, r);
  printf("max |a_b|   %.6g m/s^2, max |jerk| %.6g m/s^3, mean square a_b %.6g m^2/s^4\n",
         r->max_abs_ab, r->max_abs_jerk, r->ms_ab);
  printf("max |u_j|   %.6g m\nmin N       %.6g N\nmax Y/Q     %.6g\n", r->max_abs_u,
         r->min_wheel_load, r->max_yq);
  cli_print_pct(&r->pct);
}

static void print_cvodes(const ro_sim_result *r)
{
  printf("CVODES      %ld steps, %ld RHS, %ld Jacobians, %ld segments, %.3f s\n", r->steps,
         r->nrhs, r->njac, r->nsegments, r->wall_s);
}

/* With [scenario NAME] sections: each scenario's own run sc[i], its figures. */
static void print_scenarios(const ro_problem *p, const ro_sim_result *sc)
{
  for (ro_int i = 0; i < p->nscen; i++) {
    const ro_scenario *c = &p->scen[i];
    printf("\nscenario    %s: %s at %g m/s, %s, weight %g, a_unb %.4f m/s^2 (its own run)\n",
           c->name, c->model, c->v, c->role == RO_ROLE_OBJECTIVE ? "objective" : "constraint",
           c->weight, ro_problem_a_unb_at(p, c->v));
    printf("status      %s\n", sc[i].ok ? "completed" : sc[i].message);
    print_figures(&sc[i], NULL);
    print_cvodes(&sc[i]);
  }
}

static void print_text(const ro_problem *p, const char *curve, const ro_sim_result *r,
                       const ro_sim_result *sc, const char *csv)
{
  if (p->nscen)
    printf("problem     %s, curve %s, %d scenarios (stacked model), rtol %g\n", p->name,
           curve, (int)p->nscen, p->sim.rtol);
  else
    printf("problem     %s, curve %s, %s at %g m/s, rtol %g\n", p->name, curve, p->model,
           p->v, p->sim.rtol);
  printf("status      %s\n", r->ok ? "completed" : r->message);
  if (p->nscen) print_objective(p, r);
  else print_figures(r, p);
  print_cvodes(r);
  printf("trajectory  %s\n", csv);
  print_scenarios(p, sc);
}

static int print_json(const ro_problem *p, const char *curve, const ro_sim_result *r,
                      const ro_sim_result *sc, const char *csv)
{
  char *txt = ro_sim_json(p, curve, r, sc, csv);
  if (txt) printf("%s\n", txt);
  ro_free(txt);
  return txt != NULL;
}

/* Each scenario's own run into sc[p->nscen]: its model at its speed,
 * the problem's [simulation] settings. */
static ro_status run_scenarios(const ro_problem *p, ro_sim_result *sc, ro_error *err)
{
  ro_status st = RO_OK;
  for (ro_int i = 0; st == RO_OK && i < p->nscen; i++) {
    ro_model *m = NULL;
    st = ro_problem_scenario_model(p, i, &m, err);
    if (st == RO_OK) st = ro_sim_run(m, &p->route, &p->sim, &sc[i], err);
    ro_model_free(m);
  }
  return st;
}

/* Run and write; returns an exit code. */
static int simulate(const ro_problem *p, const char *curve, const char *dir, int json)
{
  ro_model *m = NULL;
  ro_error err;
  ro_sim_result r;
  char csv[RO_PATH_LEN + 64];
  if (ro_problem_model(p, &m, &err) != RO_OK || ro_problem_check_objective(p, m, &err) != RO_OK) {
    ro_model_free(m);
    return cli_fail(&err);
  }
  ro_sim_settings set = ro_design_sim_settings(p, m, 0.0);
  ro_sim_result sc[RO_MAX_SCENARIOS];
  memset(sc, 0, sizeof sc);
  ro_status st = ro_sim_run(m, &p->route, &set, &r, &err);
  if (st == RO_OK) st = run_scenarios(p, sc, &err);
  int ok = st == RO_OK && r.ok;
  for (ro_int i = 0; ok && i < p->nscen; i++) ok = sc[i].ok;
  snprintf(csv, sizeof csv, "%s/simulation_%s.csv", dir, curve);
  if (st == RO_OK && r.traj.n > 0) st = ro_mkdir_p(dir, &err);
  if (st == RO_OK && r.traj.n > 0)
    st = ro_sim_write_csv(csv, m->state_names, m->output_names, &r, &err);
  if (st == RO_OK && r.traj.n == 0) snprintf(csv, sizeof csv, "(none: [simulation] ds_out = 0)");
  int rc = st != RO_OK ? cli_fail(&err) : ok ? CLI_EXIT_OK : CLI_EXIT_FAILED;
  if (st == RO_OK && json && !print_json(p, curve, &r, sc, csv)) rc = CLI_EXIT_ERROR;
  if (st == RO_OK && !json) print_text(p, curve, &r, sc, csv);
  for (ro_int i = 0; i < p->nscen; i++) ro_sim_result_clear(&sc[i]);
  ro_sim_result_clear(&r);
  ro_model_free(m);
  return rc;
}

int cli_cmd_simulate(int argc, char **argv)
{
  const char *curve = NULL, *coef = NULL, *dir = NULL, *veh = NULL, *pos[1];
  int json = 0, npos;
  const cli_opt opts[] = {{"curve", 0, &curve, NULL}, {"coefficients", 0, &coef, NULL},
                          {"json", 0, NULL, &json}, {"output", 'o', &dir, NULL},
                          {"vehicle", 0, &veh, NULL}};
  const cli_spec spec = {"simulate", usage, opts, 5, 1, 1};
  int rc = cli_parse(&spec, argc, argv, pos, &npos);
  if (rc != CLI_GO) return rc;
  if (curve && coef)
    return cli_usage_error("simulate", "--curve and --coefficients exclude each other");
  ro_problem *p = ro_malloc(sizeof *p);  /* large: not on the stack */
  ro_error err;
  if (!p) return CLI_EXIT_ERROR;
  if ((rc = cli_load_problem(pos[0], veh, p)) != CLI_GO) ;
  else if (curve && ro_curve_by_name(curve, p->route.curve.degree, &p->route.curve, &err) != RO_OK)
    rc = cli_usage_error("simulate", "--curve %s", err.msg);
  else if (coef && ro_curve_read_coefficients(coef, &p->route.curve, &err) != RO_OK)
    rc = cli_fail(&err);
  if (rc == CLI_GO)
    rc = simulate(p, curve ? curve : coef ? "coefficients" : "initial",
                  dir ? dir : p->output_dir, json);
  ro_free(p);
  return rc;
}
