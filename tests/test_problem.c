/* Tests of problem files (problem.h, docs/problem-file.md): defaults, every key, every
 * class of bad input (status and `file:line: key:` message), the 24 seed cases against
 * the printed Table 1 (problems/zboinski2021/table1.csv), allocation failures. */
#include "testkit.h"
#include "pkit.h"
#include "bad_problems.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "railopt/alloc.h"
#include "railopt/geometry.h"
#include "railopt/problem.h"

static const char *dir; /* temporary folder of this run */

static int init(void)
{
  dir = pk_tmpdir("problem");
  return dir ? 0 : 1;
}

static int cleanup(void) { return pk_rmtree(dir) == 0 ? 0 : 1; }

/* Load text written as dir/name.  */
static ro_status load_text(const char *name, const char *text, ro_problem *p, ro_error *err,
                           char *path, size_t len)
{
  const char *f = pk_write(dir, name, text);
  snprintf(path, len, "%s", f ? f : "");
  return ro_problem_load(path, p, err);
}

static void test_minimal_defaults(void)
{
  ro_problem p;
  ro_error err;
  char path[1024];
  CU_ASSERT_EQUAL_FATAL(load_text("minimal.ini", OK, &p, &err, path, sizeof path), RO_OK);
  CU_ASSERT_STRING_EQUAL(p.name, "minimal");
  CU_ASSERT_STRING_EQUAL(p.output_dir, "out/minimal");
  CU_ASSERT_STRING_EQUAL(p.model, "wagon2");
  CU_ASSERT_STRING_EQUAL(p.vehicle_file, "");
  CU_ASSERT_EQUAL(p.case_number, 0);
  CU_ASSERT_DOUBLE_EQUAL(p.l0_printed, 0.0, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.route.R, 600.0, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.route.H, 0.15, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.route.Ls, 50.0, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.route.La, 100.0, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.route.b0, 0.75, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.v, 24.26, 0.0);
  /* rule with c_9 = 35/16 (PAPER.md): 35/16 * 0.15 * 24.26 / 0.056 */
  CU_ASSERT_TRUE(p.length_from_rule);
  CU_ASSERT_DOUBLE_EQUAL(p.route.l0, 35.0 / 16.0 * 0.15 * 24.26 / 0.056, 1e-9);
  CU_ASSERT_DOUBLE_EQUAL(p.l0_rule, p.route.l0, 0.0);
  CU_ASSERT_EQUAL(p.route.curve.family, RO_FAM_POLY);
  CU_ASSERT_EQUAL(p.route.curve.degree, 9);
  CU_ASSERT_EQUAL(p.route.curve.ncoef, 7);
  /* standard 9th (seed eq. 9): A9 = -5/18, A8 = 5/4, A7 = -2, A6 = 7/6 */
  CU_ASSERT_DOUBLE_EQUAL(p.route.curve.A[6], -5.0 / 18.0, 1e-12);
  CU_ASSERT_DOUBLE_EQUAL(p.route.curve.A[5], 5.0 / 4.0, 1e-12);
  CU_ASSERT_DOUBLE_EQUAL(p.route.curve.A[4], -2.0, 1e-12);
  CU_ASSERT_DOUBLE_EQUAL(p.route.curve.A[3], 7.0 / 6.0, 1e-12);
  CU_ASSERT_EQUAL(p.nbc, 1);
  CU_ASSERT_EQUAL(p.bc[0].order, 0);
  CU_ASSERT_EQUAL(p.bc[0].at_end, 1);
  CU_ASSERT_DOUBLE_EQUAL(p.bc[0].value, 1.0 / 600.0, 1e-18);
  CU_ASSERT_EQUAL(p.bc_line[0], 0);
  CU_ASSERT_EQUAL(p.objective.kind, RO_OBJ_MEAN_ABS);
  CU_ASSERT_STRING_EQUAL(p.objective.output, "a_b");
  CU_ASSERT_EQUAL(p.nbounds, 0);
  CU_ASSERT_EQUAL(p.mesh.scheme, RO_MESH_SCHEME_DEFAULT);
  CU_ASSERT_DOUBLE_EQUAL(p.mesh.h_max, RO_MESH_HMAX_DEFAULT, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.mesh.h_min, p.mesh.h_max, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.mesh.h_first, 0.0, 0.0); /* the first mesh is h_max's */
  CU_ASSERT_DOUBLE_EQUAL(p.solver.tol, 1e-9, 0.0);
  CU_ASSERT_EQUAL(p.solver.nopt, 0);
  CU_ASSERT_STRING_EQUAL(p.solver.option_file, "");
  CU_ASSERT_DOUBLE_EQUAL(p.sim.rtol, 1e-8, 0.0);
  CU_ASSERT_EQUAL(p.sim.linsol, RO_LINSOL_DENSE);
  CU_ASSERT_DOUBLE_EQUAL(p.verify_rtol, 1e-10, 0.0);
}

static const char full_text[] =
    "[problem]\nname = full-test\ncase = 7\nl0_printed = 82.41\ntype_printed = 3\n"
    "description = every key\n"
    "[route]\nradius = 1200\ncant = 0.07\nlength = 90.5\nf_adm = 0.05\nstraight = 20\n"
    "arc = 30\nrail_spacing = 1.435\n"
    "[curve]\nfamily = polynomial\ndegree = 11\ninitial = coefficients\nA3 = 0.1\n"
    "A11 = -0.25\n"
    "[boundary]\nk_end = free\ndk_start = 0\nddk_end = 1e-6\nd3k_end = free\nd4k_start = 2.5\n"
    "k_start = 0\n"
    "[vehicle]\nmodel = wagon2\nparameters = params/w.ini\nspeed = 30.14\n"
    "[objective]\nkind = max_abs\noutput = a_t\n"
    "[constraints]\nu_1 = -0.006, 0.006\nYQ_1p = -inf, 0.8\ndk = 0, +inf\n"
    "[collocation]\nscheme = hermite-simpson\nh_max = 2\nh_min = 0.25\nh_first = 6\ngrowth = 1.2\n"
    "abs_quadrature = slacks\nmesh_tol = 1e-6\nmesh_max_refine = 3\n"
    "[solver]\ntol = 1e-8\nmax_iter = 50\ntime_limit = 60\nhessian = limited-memory\n"
    "print_level = 5\nprogress = 0\noption_file = my.opt\n"
    "[ipopt]\nmu_strategy = adaptive\nbound_push = 1e-6\n"
    "[simulation]\nrtol = 1e-9\natol = 1e-10\nlinsol = klu\nds_out = 0\nmax_steps = 5000\n"
    "verify_rtol = 1e-11\n"
    "[output]\ndir = results/here\n";

static void test_every_key(void)
{
  ro_problem p;
  ro_error err;
  char path[1024], sub[1024];
  snprintf(sub, sizeof sub, "%s/params", dir);
  CU_ASSERT_EQUAL_FATAL(mkdir(sub, 0777), 0);
  CU_ASSERT_PTR_NOT_NULL(pk_write(sub, "w.ini", "[wagon2]\nb0 = 0.7175\n"));
  CU_ASSERT_PTR_NOT_NULL(pk_write(dir, "my.opt", "tol 1e-8\n"));
  snprintf(path, sizeof path, "%s", pk_write(dir, "full.ini", full_text));
  /* [solver] option_file: only with the flag (issue 11, 14) */
  ro_status st = ro_problem_load_flags(path, RO_LOAD_ALLOW_IPOPT_FILES, &p, &err);
  if (st != RO_OK) fprintf(stderr, "%s\n", err.msg);
  CU_ASSERT_EQUAL_FATAL(st, RO_OK);
  CU_ASSERT_STRING_EQUAL(p.name, "full-test");
  CU_ASSERT_EQUAL(p.case_number, 7);
  CU_ASSERT_DOUBLE_EQUAL(p.l0_printed, 82.41, 0.0);
  CU_ASSERT_EQUAL(p.type_printed, 3);
  CU_ASSERT_STRING_EQUAL(p.description, "every key");
  CU_ASSERT_FALSE(p.length_from_rule);
  CU_ASSERT_DOUBLE_EQUAL(p.route.l0, 90.5, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.l0_rule, 315.0 / 128.0 * 0.07 * 30.14 / 0.05, 1e-9);
  CU_ASSERT_DOUBLE_EQUAL(p.f_adm, 0.05, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.route.Ls, 20.0, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.route.La, 30.0, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.route.b0, 1.435 / 2, 1e-15);
  /* --vehicle with the shipped wagon2 (2 b0 = 1.5 m) against this rail_spacing: refused */
  ro_problem q = p;
  CU_ASSERT_EQUAL(ro_problem_set_vehicle(&q, tk_path("problems/vehicles/wagon2.ini"), &err),
                  RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "b0: 2 b0 = 1.5 m but the problem's rail_spacing is "
                                         "1.435 m"));
  CU_ASSERT_EQUAL(p.initial, RO_INIT_COEFFICIENTS);
  CU_ASSERT_EQUAL(p.route.curve.ncoef, 9);
  CU_ASSERT_DOUBLE_EQUAL(p.route.curve.A[0], 0.1, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.route.curve.A[8], -0.25, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.route.curve.A[4], 0.0, 0.0);
  /* k_end free, d3k_end free, k_start = 0 structural: three conditions in file order */
  CU_ASSERT_EQUAL_FATAL(p.nbc, 3);
  const int order[] = {1, 2, 4}, at_end[] = {0, 1, 0};
  const double val[] = {0.0, 1e-6, 2.5};
  for (int i = 0; i < 3; i++) {
    CU_ASSERT_EQUAL(p.bc[i].order, order[i]);
    CU_ASSERT_EQUAL(p.bc[i].at_end, at_end[i]);
    CU_ASSERT_DOUBLE_EQUAL(p.bc[i].value, val[i], 0.0);
  }
  CU_ASSERT_EQUAL(p.bc_line[0], pk_line_of(full_text, "dk_start"));
  CU_ASSERT_EQUAL(p.bc_line[2], pk_line_of(full_text, "d4k_start"));
  char want[1100];
  snprintf(want, sizeof want, "%s/params/w.ini", dir);
  CU_ASSERT_STRING_EQUAL(p.vehicle_file, want);
  CU_ASSERT_DOUBLE_EQUAL(p.v, 30.14, 0.0);
  CU_ASSERT_EQUAL(p.objective.kind, RO_OBJ_MAX_ABS);
  CU_ASSERT_STRING_EQUAL(p.objective.output, "a_t");
  CU_ASSERT_EQUAL(p.objective_line, pk_line_of(full_text, "output = a_t"));
  CU_ASSERT_EQUAL_FATAL(p.nbounds, 3);
  CU_ASSERT_STRING_EQUAL(p.bounds[0].name, "u_1");
  CU_ASSERT_DOUBLE_EQUAL(p.bounds[0].lo, -0.006, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.bounds[0].hi, 0.006, 0.0);
  CU_ASSERT_EQUAL(p.bounds[0].line, pk_line_of(full_text, "u_1"));
  CU_ASSERT_TRUE(isinf(p.bounds[1].lo) && p.bounds[1].lo < 0);
  CU_ASSERT_DOUBLE_EQUAL(p.bounds[1].hi, 0.8, 0.0);
  CU_ASSERT_TRUE(isinf(p.bounds[2].hi) && p.bounds[2].hi > 0);
  CU_ASSERT_EQUAL(p.mesh.scheme, RO_SCHEME_HERMITE_SIMPSON);
  CU_ASSERT_DOUBLE_EQUAL(p.mesh.h_max, 2.0, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.mesh.h_min, 0.25, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.mesh.h_first, 6.0, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.mesh.growth, 1.2, 0.0);
  CU_ASSERT_EQUAL(p.mesh.abs_quad, RO_ABS_SLACKS);
  CU_ASSERT_DOUBLE_EQUAL(p.mesh.tol, 1e-6, 0.0);
  CU_ASSERT_EQUAL(p.mesh.max_refine, 3);
  CU_ASSERT_DOUBLE_EQUAL(p.solver.tol, 1e-8, 0.0);
  CU_ASSERT_EQUAL(p.solver.max_iter, 50);
  CU_ASSERT_DOUBLE_EQUAL(p.solver.time_limit, 60.0, 0.0);
  CU_ASSERT_EQUAL(p.solver.hessian, RO_HESSIAN_LIMITED_MEMORY);
  CU_ASSERT_EQUAL(p.solver.print_level, 5);
  CU_ASSERT_EQUAL(p.solver.progress, 0);
  snprintf(want, sizeof want, "%s/my.opt", dir);
  CU_ASSERT_STRING_EQUAL(p.solver.option_file, want);
  CU_ASSERT_EQUAL_FATAL(p.solver.nopt, 2);
  CU_ASSERT_STRING_EQUAL(p.solver.opt[0].key, "mu_strategy");
  CU_ASSERT_STRING_EQUAL(p.solver.opt[0].value, "adaptive");
  CU_ASSERT_EQUAL(p.solver.opt[0].line, pk_line_of(full_text, "mu_strategy"));
  CU_ASSERT_STRING_EQUAL(p.solver.opt[1].value, "1e-6");
  CU_ASSERT_DOUBLE_EQUAL(p.sim.rtol, 1e-9, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.sim.atol, 1e-10, 0.0);
  CU_ASSERT_EQUAL(p.sim.linsol, RO_LINSOL_KLU);
  CU_ASSERT_DOUBLE_EQUAL(p.sim.ds_out, 0.0, 0.0);
  CU_ASSERT_EQUAL(p.sim.max_steps, 5000);
  CU_ASSERT_DOUBLE_EQUAL(p.verify_rtol, 1e-11, 0.0);
  snprintf(want, sizeof want, "%s/results/here", dir);  /* from the problem's folder */
  CU_ASSERT_STRING_EQUAL(p.output_dir, want);
}

/* Issue 11, 14: with RO_LOAD_ALLOW_IPOPT_FILES, Ipopt's file options are taken from the
 * problem file's folder (an absolute path as given); a missing option file is refused. */
static void test_ipopt_file_paths(void)
{
  ro_problem p;
  ro_error err;
  char path[1024], want[1100];
  snprintf(path, sizeof path, "%s", pk_write(dir, "files.ini", OK "[ipopt]\noutput_file = i.log\n"
                                             "option_file_name = /abs/x.opt\n"));
  CU_ASSERT_EQUAL_FATAL(ro_problem_load_flags(path, RO_LOAD_ALLOW_IPOPT_FILES, &p, &err), RO_OK);
  CU_ASSERT_EQUAL_FATAL(p.solver.nopt, 2);
  snprintf(want, sizeof want, "%s/i.log", dir);
  CU_ASSERT_STRING_EQUAL(p.solver.opt[0].value, want);
  CU_ASSERT_STRING_EQUAL(p.solver.opt[1].value, "/abs/x.opt");
  CU_ASSERT_EQUAL(ro_problem_load(path, &p, &err), RO_ERR_INPUT);
  snprintf(path, sizeof path, "%s", pk_write(dir, "miss.ini", OK "[solver]\noption_file = no.opt\n"));
  CU_ASSERT_EQUAL(ro_problem_load_flags(path, RO_LOAD_ALLOW_IPOPT_FILES, &p, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "cannot read"));
}

static void test_initial_curves(void)
{
  ro_problem p;
  ro_error err;
  char path[1024];
  CU_ASSERT_EQUAL_FATAL(load_text("par.ini", OK "[curve]\ninitial = parabola\ndegree = 11\n",
                                  &p, &err, path, sizeof path), RO_OK);
  CU_ASSERT_EQUAL(p.route.curve.ncoef, 9);
  CU_ASSERT_DOUBLE_EQUAL(p.route.curve.A[0], 1.0 / 6.0, 1e-15);
  for (int i = 1; i < 9; i++) CU_ASSERT_DOUBLE_EQUAL(p.route.curve.A[i], 0.0, 0.0);
  /* standard 11th (seed eq. 10): A11 = 7/11, A10 = -7/2, A9 = 15/2, A8 = -15/2, A7 = 3 */
  CU_ASSERT_EQUAL_FATAL(load_text("s11.ini", OK "[curve]\ndegree = 11\n", &p, &err, path,
                                  sizeof path), RO_OK);
  const double s11[] = {0, 0, 0, 0, 3.0, -7.5, 7.5, -3.5, 7.0 / 11.0};
  for (int i = 0; i < 9; i++) CU_ASSERT_DOUBLE_EQUAL(p.route.curve.A[i], s11[i], 1e-12);
  CU_ASSERT_DOUBLE_EQUAL(p.l0_rule, 315.0 / 128.0 * 0.15 * 24.26 / 0.056, 1e-9);
  /* even degree with coefficients: allowed, and the rule does not apply */
  CU_ASSERT_EQUAL(load_text("even.ini", OK "length = 100\n[curve]\ndegree = 10\n"
                            "initial = coefficients\nA3 = 0.16\n", &p, &err, path, sizeof path),
                  RO_OK);
  CU_ASSERT_DOUBLE_EQUAL(p.l0_rule, 0.0, 0.0);
  CU_ASSERT_DOUBLE_EQUAL(p.route.l0, 100.0, 0.0);
  CU_ASSERT_FALSE(ro_problem_l0_flagged(&p));
  /* other families carry no coefficients and no boundary conditions */
  CU_ASSERT_EQUAL(load_text("std.ini", OK "[curve]\nfamily = standard\ndegree = 7\n", &p,
                            &err, path, sizeof path), RO_OK);
  CU_ASSERT_EQUAL(p.route.curve.family, RO_FAM_STANDARD);
  CU_ASSERT_EQUAL(p.route.curve.ncoef, 0);
  CU_ASSERT_EQUAL(p.nbc, 0);
}

/* Every family loads, is built by the geometry (k(l0) R = 1), and gets the rule length
 * with its analytic peak slope (docs/geometry.md: parabola 1, Bloss 3/2, cosine pi/2,
 * sine 2, Helmert 2, Viennese base 35/16; standard 7th: f' = 30 x^2 (1-x)^2, 15/8). */
static void test_families(void)
{
  static const struct { const char *text; ro_family fam; double c; } fams[] = {
      {"family = parabola\n", RO_FAM_PARABOLA, 1.0},
      {"family = standard\ndegree = 7\n", RO_FAM_STANDARD, 15.0 / 8.0},
      {"family = bloss\n", RO_FAM_BLOSS, 1.5},
      {"family = cosine\n", RO_FAM_COSINE, RO_PI / 2},
      {"family = sine\n", RO_FAM_SINE, 2.0},
      {"family = helmert\n", RO_FAM_HELMERT, 2.0},
      {"family = viennese\nh_cg = 1.5\n", RO_FAM_VIENNESE, 35.0 / 16.0},
  };
  for (size_t i = 0; i < sizeof fams / sizeof fams[0]; i++) {
    char text[256], path[1024];
    snprintf(text, sizeof text, OK "[curve]\n%s", fams[i].text);
    ro_problem p;
    ro_error err;
    ro_status st = load_text("fam.ini", text, &p, &err, path, sizeof path);
    if (st != RO_OK) fprintf(stderr, "\n%s\n", err.msg);
    CU_ASSERT_EQUAL(st, RO_OK);
    if (st != RO_OK) continue;
    CU_ASSERT_EQUAL(p.route.curve.family, fams[i].fam);
    CU_ASSERT_EQUAL(p.nbc, 0);
    CU_ASSERT_DOUBLE_EQUAL(p.l0_rule, fams[i].c * 0.15 * 24.26 / 0.056, 1e-8);
    ro_geom g;
    ro_route_eval(&p.route, p.route.Ls + p.route.l0, -1, &g);
    CU_ASSERT_DOUBLE_EQUAL(g.k * p.route.R, 1.0, 1e-12);
  }
  ro_problem p;
  ro_error err;
  char path[1024];
  CU_ASSERT_EQUAL(load_text("vb.ini", OK "[curve]\nfamily = viennese\n", &p, &err, path,
                            sizeof path), RO_OK);
  CU_ASSERT_DOUBLE_EQUAL(p.route.curve.h_cg, RO_HCG_DEFAULT, 0.0);
}

/* Every bad-input class: RO_ERR_INPUT, one line `file:line: key: ...` naming what. */
static void test_bad_inputs(void)
{
  for (size_t i = 0; i < N_BAD_PROBLEMS; i++) {
    const bad_problem *b = &bad_problems[i];
    ro_problem p;
    ro_error err;
    char path[1024], prefix[1200];
    ro_status st = load_text("bad.ini", b->text, &p, &err, path, sizeof path);
    int line = b->marker ? pk_line_of(b->text, b->marker) : 0;
    if (line) snprintf(prefix, sizeof prefix, "%s:%d: %s%s", path, line, b->key ? b->key : "",
                       b->key ? ": " : "");
    else snprintf(prefix, sizeof prefix, "%s: %s: ", path, b->key);
    int ok = st == RO_ERR_INPUT && err.status == RO_ERR_INPUT &&
             strncmp(err.msg, prefix, strlen(prefix)) == 0 && strstr(err.msg, b->what) &&
             !strchr(err.msg, '\n');
    if (!ok) fprintf(stderr, "\nbad case %zu: status %d, message '%s', wanted '%s' ... '%s'\n",
                     i, (int)st, err.msg, prefix, b->what);
    CU_ASSERT_TRUE(ok);
  }
}

static void test_io_error(void)
{
  ro_problem p;
  ro_error err;
  CU_ASSERT_EQUAL(ro_problem_load("/nonexistent/problem.ini", &p, &err), RO_ERR_IO);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "/nonexistent/problem.ini: cannot open"));
}

/* A directory, a FIFO and a device are refused as such, at once (a FIFO without a writer
 * must not block the open). */
static void test_not_regular(void)
{
  ro_problem p;
  ro_error err;
  CU_ASSERT_EQUAL(ro_problem_load(dir, &p, &err), RO_ERR_IO);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "is a directory (allowed: a regular file)"));
  char fifo[1024];
  snprintf(fifo, sizeof fifo, "%s/fifo.ini", dir);
  CU_ASSERT_EQUAL_FATAL(mkfifo(fifo, 0600), 0);
  CU_ASSERT_EQUAL(ro_problem_load(fifo, &p, &err), RO_ERR_IO);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "is a FIFO"));
  CU_ASSERT_EQUAL(ro_problem_load("/dev/zero", &p, &err), RO_ERR_IO);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "/dev/zero: cannot read: is a character device"));
  /* a regular file whose read fails (EIO at offset 0): a read error, not an empty file */
  CU_ASSERT_EQUAL(ro_problem_load("/proc/self/mem", &p, &err), RO_ERR_IO);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "/proc/self/mem:1: read error: "));
}

/* A file of OK with one more line of n characters: '; ' and n - 2 'x's. */
static char *with_comment_line(size_t n)
{
  const char *head = OK;
  size_t h = strlen(head);
  char *t = malloc(h + n + 2);
  if (!t) return NULL;
  memcpy(t, head, h);
  t[h] = ';', t[h + 1] = ' ';
  memset(t + h + 2, 'x', n - 2);
  t[h + n] = '\n', t[h + n + 1] = '\0';
  return t;
}

/* The documented limit (docs/problem-file.md, "Syntax"): a line of 4094 characters is
 * read, with "\n" or "\r\n"; one of 4095 is refused naming its line; so is a 199-character
 * key line (libinih's own buffer is 200 bytes) accepted with its whole value. */
static void test_line_limit(void)
{
  ro_problem p;
  ro_error err;
  char path[1024], want[1200];
  char *t = with_comment_line(4094);
  CU_ASSERT_EQUAL(load_text("limit.ini", t, &p, &err, path, sizeof path), RO_OK);
  t[strlen(t) - 1] = '\r';
  char *crlf = malloc(strlen(t) + 2);
  snprintf(crlf, strlen(t) + 2, "%s\n", t);
  CU_ASSERT_EQUAL(load_text("limit.ini", crlf, &p, &err, path, sizeof path), RO_OK);
  free(crlf);
  free(t);
  t = with_comment_line(4095);
  CU_ASSERT_EQUAL(load_text("over.ini", t, &p, &err, path, sizeof path), RO_ERR_INPUT);
  snprintf(want, sizeof want, "%s:6: line too long (allowed up to 4094 characters)", path);
  CU_ASSERT_STRING_EQUAL(err.msg, want);
  free(t);
  char text[512], desc[200];
  memset(desc, 'd', 185);
  desc[185] = '\0';
  snprintf(text, sizeof text, OK "[problem]\ndescription = %s\n", desc); /* 199 characters */
  CU_ASSERT_EQUAL(load_text("desc.ini", text, &p, &err, path, sizeof path), RO_OK);
  CU_ASSERT_STRING_EQUAL(p.description, desc);
}

/* A NUL byte is refused naming its line, not read as the end of the value. */
static void test_nul_byte(void)
{
  char path[1024], want[1200];
  snprintf(path, sizeof path, "%s/nul.ini", dir);
  FILE *fp = fopen(path, "wb");
  CU_ASSERT_PTR_NOT_NULL_FATAL(fp);
  static const char text[] = OK "arc = 10\0" "0\n";
  fwrite(text, 1, sizeof text - 1, fp);
  fclose(fp);
  ro_problem p;
  ro_error err;
  CU_ASSERT_EQUAL(ro_problem_load(path, &p, &err), RO_ERR_INPUT);
  snprintf(want, sizeof want, "%s:6: NUL byte in the line (allowed: text)", path);
  CU_ASSERT_STRING_EQUAL(err.msg, want);
}

/* One row of table1.csv. */
typedef struct t1row { int c, n; double R, H_mm, l0, v; int type; } t1row;

static int read_table1(t1row *rows, int max)
{
  char *text = pk_read(tk_path("problems/zboinski2021/table1.csv"));
  int n = 0;
  for (char *line = text ? strtok(text, "\n") : NULL; line && n < max; line = strtok(NULL, "\n")) {
    t1row r;
    if (line[0] == '#' || !strncmp(line, "case", 4)) continue;
    if (sscanf(line, "%d,%d,%lf,%lf,%lf,%lf,%d", &r.c, &r.n, &r.R, &r.H_mm, &r.l0, &r.v,
               &r.type) == 7)
      rows[n++] = r;
  }
  free(text);
  return n;
}

/* The 24 case files load and carry Table 1's printed values; only case 19's printed
 * length is flagged against the rule (the bound from the printed precision is checked
 * in test_cli.c). */
static void test_seed_cases(void)
{
  t1row rows[32];
  CU_ASSERT_EQUAL_FATAL(read_table1(rows, 32), 24);
  char tree[1024];
  snprintf(tree, sizeof tree, "%s/seed", dir);
  CU_ASSERT_EQUAL_FATAL(mkdir(tree, 0777), 0);
  CU_ASSERT_EQUAL_FATAL(pk_case_tree(tree), 0);
  for (int i = 0; i < 24; i++) {
    const t1row *r = &rows[i];
    char path[1200];
    ro_problem p;
    ro_error err;
    snprintf(path, sizeof path, "%s/zboinski2021/case%02d.ini", tree, r->c);
    ro_status st = ro_problem_load(path, &p, &err);
    if (st != RO_OK) fprintf(stderr, "%s\n", err.msg);
    CU_ASSERT_EQUAL_FATAL(st, RO_OK);
    CU_ASSERT_EQUAL(p.case_number, r->c);
    CU_ASSERT_EQUAL(p.route.curve.degree, r->n);
    CU_ASSERT_DOUBLE_EQUAL(p.route.R, r->R, 0.0);
    CU_ASSERT_DOUBLE_EQUAL(p.route.H, r->H_mm / 1000.0, 1e-15);
    CU_ASSERT_DOUBLE_EQUAL(p.v, r->v, 0.0);
    CU_ASSERT_DOUBLE_EQUAL(p.l0_printed, r->l0, 0.0);
    CU_ASSERT_EQUAL(p.type_printed, r->type);
    CU_ASSERT_TRUE(p.length_from_rule);
    CU_ASSERT_DOUBLE_EQUAL(p.route.l0, p.l0_rule, 0.0);
    CU_ASSERT_STRING_EQUAL(p.model, "wagon2");
    double rel = fabs(p.l0_rule - r->l0) / r->l0;
    if (r->c == 19) {
      CU_ASSERT_TRUE(ro_problem_l0_flagged(&p));
      CU_ASSERT_TRUE(rel > 0.1);
    } else {
      CU_ASSERT_FALSE(ro_problem_l0_flagged(&p));
      CU_ASSERT_TRUE(rel < RO_L0_FLAG_RTOL);
    }
  }
}

/* Allocation failures anywhere in a load give exactly RO_ERR_NOMEM (never "bad input"),
 * never a crash or a leak; with every allocation granted the file loads (issue 11; it
 * names the files test_full wrote beside it: params/w.ini, my.opt). */
static void test_nomem(void)
{
  char path[1024];
  const char *f = pk_write(dir, "nomem.ini", full_text);
  CU_ASSERT_PTR_NOT_NULL_FATAL(f);
  snprintf(path, sizeof path, "%s", f);
  long nomem = 0, k = 0;
  ro_status st = RO_ERR_NOMEM;
  for (; k < 1000 && st != RO_OK; k++) {
    ro_problem p;
    ro_error err;
    ro_alloc_fail_after(k);
    st = ro_problem_load_flags(path, RO_LOAD_ALLOW_IPOPT_FILES, &p, &err);
    ro_alloc_fail_after(-1);
    CU_ASSERT(st == RO_ERR_NOMEM || st == RO_OK);
    if (st != RO_ERR_NOMEM && st != RO_OK) printf("\n    allocation %ld: %s ", k, err.msg);
    nomem += st == RO_ERR_NOMEM;
  }
  CU_ASSERT_EQUAL(st, RO_OK);
  CU_ASSERT_EQUAL(nomem, k - 1);
  CU_ASSERT(nomem > 100);
}

/* A vehicle file against the route (issue 11, point 18): every contact law's b0 is half
 * the rail spacing, and the straight holds the front wheelset (coach4: x = 10.78 m). */
static void test_vehicle_route(void)
{
  char text[1024];
  const char *coach = tk_path("problems/vehicles/coach4-soft.ini");
  const char *fmt = "[vehicle]\nfile = %s\nspeed = 30\n[route]\nradius = 600\ncant = 0.15\n%s";
  struct { const char *route, *what; } rows[] = {
      {"", NULL},
      {"rail_spacing = 1.435\n", "coach4-soft.ini:15: [contact profile] b0: 0.75 m but "},
      {"straight = 10\n", "vr.ini:7: straight: 10 m is shorter than the vehicle's front offset "
                           "10.78 m"},
  };
  for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
    ro_problem p;
    ro_error err;
    snprintf(text, sizeof text, fmt, coach, rows[i].route);
    ro_status st = ro_problem_load(pk_write(dir, "vr.ini", text), &p, &err);
    CU_ASSERT_EQUAL(st, rows[i].what ? RO_ERR_INPUT : RO_OK);
    if (rows[i].what) CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, rows[i].what));
    if (rows[i].what && !strstr(err.msg, rows[i].what)) fprintf(stderr, "%s\n", err.msg);
  }
  /* --vehicle: the same checks against a loaded problem */
  ro_problem p;
  ro_error err;
  snprintf(text, sizeof text, fmt, coach, "straight = 20\nrail_spacing = 1.435\n");
  CU_ASSERT_EQUAL_FATAL(ro_problem_load(pk_write(dir, "vr.ini", text), &p, &err), RO_ERR_INPUT);
  snprintf(text, sizeof text, "%s", "[vehicle]\nspeed = 30\n[route]\nradius = 600\ncant = 0.15\n"
           "straight = 10\n");
  CU_ASSERT_EQUAL_FATAL(ro_problem_load(pk_write(dir, "vr.ini", text), &p, &err), RO_OK);
  CU_ASSERT_EQUAL(ro_problem_set_vehicle(&p, coach, &err), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "front offset 10.78 m is longer than"));
}

/* The comfort wrapper's outputs (docs/comfort.md section 9) on a model without a_p (the
 * element vehicle wagon2c): the error names the file, the line and the key that asked
 * for them (before: `FILE: [objective] / [constraints]: comfort: ...`, no line); a term
 * that is no output names `terms`, not `output`. */
static void test_comfort_keys(void)
{
  static const char fmt[] = "[vehicle]\nfile = %s\nspeed = 24.26\n[route]\nradius = 600\n"
                            "cant = 0.15\n[objective]\n%s\n";
  const char *veh = tk_path("problems/vehicles/wagon2c.ini");
  const char *rows[][2] = {
      {"output = jerk_b", "ck.ini:8: [objective] output: 'jerk_b' is an output of the comfort "
                          "wrapper: comfort: model wagon2c has no output a_p"},
      {"terms = a_b + 0.1*max_abs(roll_f)", "ck.ini:8: [objective] terms: 'roll_f' is an "
                                            "output of the comfort wrapper"},
      {"[constraints]\njerk_b = -1, 1", "ck.ini:9: jerk_b: 'jerk_b' is an output of the "
                                        "comfort wrapper"},
      {"terms = a_b + 0.1*max_abs(a_q)", "ck.ini:8: [objective] terms: 'a_q' is not an output"},
  };
  for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
    char text[1024];
    ro_problem p;
    ro_error err;
    ro_model *m = NULL;
    snprintf(text, sizeof text, fmt, veh, rows[i][0]);
    CU_ASSERT_EQUAL_FATAL(ro_problem_load(pk_write(dir, "ck.ini", text), &p, &err), RO_OK);
    ro_status st = ro_problem_model(&p, &m, &err);
    if (st == RO_OK) st = ro_problem_check_objective(&p, m, &err);
    CU_ASSERT_EQUAL(st, RO_ERR_INPUT);
    CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, rows[i][1]));
    if (!strstr(err.msg, rows[i][1])) fprintf(stderr, "\n    %s\n", err.msg);
    ro_model_free(m);
  }
}

static void test_derived(void)
{
  ro_problem p;
  ro_problem_default(&p);
  p.route.R = 600;
  p.route.H = 0.15;
  p.v = 30;
  /* a_unb = v^2/R - g H / (2 b0) = 1.5 - 0.981 */
  CU_ASSERT_DOUBLE_EQUAL(ro_problem_a_unb(&p), 900.0 / 600.0 - 9.81 * 0.15 / 1.5, 1e-15);
  p.l0_rule = 100.0;
  p.l0_printed = 100.09;
  CU_ASSERT_FALSE(ro_problem_l0_flagged(&p));
  p.l0_printed = 100.11;
  CU_ASSERT_TRUE(ro_problem_l0_flagged(&p));
  p.l0_printed = 0.0;
  CU_ASSERT_FALSE(ro_problem_l0_flagged(&p));
}

/* Scenarios of different speeds (docs/problem-file.md, "[scenario NAME]"): the length
 * rule and cant_rate take the highest speed (30 m/s, the second scenario), the same as
 * one vehicle at 30 m/s; a_unb at each speed; a positive lower cant_rate that no dh/ds
 * meets at both speeds is refused. */
static void test_scenario_speeds(void)
{
  static const char fmt[] = "[route]\nradius = 600\ncant = 0.15\nf_adm = 0.056\n"
                            "straight = 50\narc = 30\n%s\n[constraints]\ncant_rate = %s\n";
  static const char two[] = "[scenario slow]\nspeed = 24.26\n"
                            "[scenario fast]\nspeed = 30\nrole = constraint\n";
  char text[1024], path[1024];
  ro_problem p, one;
  ro_error err;
  snprintf(text, sizeof text, fmt, "[vehicle]\nspeed = 30", "-0.07, 0.07");
  CU_ASSERT_EQUAL_FATAL(load_text("one.ini", text, &one, &err, path, sizeof path), RO_OK);
  snprintf(text, sizeof text, fmt, two, "-0.07, 0.07");
  CU_ASSERT_EQUAL_FATAL(load_text("two.ini", text, &p, &err, path, sizeof path), RO_OK);
  CU_ASSERT_EQUAL(p.v, 30.0);
  CU_ASSERT_DOUBLE_EQUAL(p.route.l0, ro_standard_peak_slope(p.route.curve.degree) * 0.15 * 30 / 0.056, 1e-9);
  CU_ASSERT_EQUAL(p.route.l0, one.route.l0);
  CU_ASSERT_EQUAL(p.bounds[0].hi, 0.07 / 30); /* |v dh/ds| <= 0.07 at both speeds */
  CU_ASSERT_EQUAL(p.bounds[0].lo, -0.07 / 30);
  CU_ASSERT_DOUBLE_EQUAL(ro_problem_a_unb_at(&p, 24.26), 24.26 * 24.26 / 600 - 0.981, 1e-15);
  CU_ASSERT_EQUAL(ro_problem_a_unb(&p), ro_problem_a_unb(&one));
  snprintf(text, sizeof text, fmt, two, "0.05, 0.06"); /* 0.05 / 24.26 > 0.06 / 30 */
  CU_ASSERT_EQUAL(load_text("two.ini", text, &p, &err, path, sizeof path), RO_ERR_INPUT);
  CU_ASSERT_PTR_NOT_NULL(strstr(err.msg, "two.ini:14: cant_rate: 0.05, 0.06 as dh/ds is empty"));
  snprintf(text, sizeof text, fmt, two, "0.05, 0.07"); /* 0.05 / 24.26 <= 0.07 / 30 */
  CU_ASSERT_EQUAL_FATAL(load_text("two.ini", text, &p, &err, path, sizeof path), RO_OK);
  CU_ASSERT_EQUAL(p.bounds[0].lo, 0.05 / 24.26);
}

int main(void)
{
  static CU_TestInfo tests[] = {
      {"minimal file and defaults", test_minimal_defaults},
      {"every key", test_every_key},
      {"Ipopt file options: from the problem folder, only if allowed", test_ipopt_file_paths},
      {"initial curves and families", test_initial_curves},
      {"every family", test_families},
      {"every class of bad input", test_bad_inputs},
      {"unreadable file", test_io_error},
      {"directory, FIFO, device", test_not_regular},
      {"line length limit", test_line_limit},
      {"NUL byte", test_nul_byte},
      {"the 24 seed cases vs Table 1", test_seed_cases},
      {"allocation failures", test_nomem},
      {"a_unb and the length flag", test_derived},
      {"scenarios of different speeds: rule, cant_rate, a_unb", test_scenario_speeds},
      {"a vehicle file against the route", test_vehicle_route},
      {"comfort outputs and terms: the key and line in errors", test_comfort_keys},
      CU_TEST_INFO_NULL,
  };
  static CU_SuiteInfo suites[] = {
      {"problem files", init, cleanup, NULL, NULL, tests},
      CU_SUITE_INFO_NULL,
  };
  return tk_run(suites);
}
