/* Bad problem files, one per class of input error (docs/problem-file.md, "Errors"),
 * shared by test_problem.c (library API) and test_cli.c (exit status 2, one line).
 * Each row: the file text; a marker: the expected line is the first line containing
 * it (NULL: the message has no line, e.g. a missing section); the key the message
 * names; and a fragment of what it says. */
#ifndef RAILOPT_BAD_PROBLEMS_H
#define RAILOPT_BAD_PROBLEMS_H

#include <stddef.h>

typedef struct bad_problem {
  const char *text;    /* whole file */
  const char *marker;  /* text on the offending line, NULL: no line */
  const char *key;     /* key (or [section]) the message names */
  const char *what;    /* fragment of the message */
} bad_problem;

/* The smallest valid file: 5 lines. */
#define VEH "[vehicle]\nspeed = 24.26\n"
#define ROUTE "[route]\nradius = 600\ncant = 0.15\n"
#define OK VEH ROUTE

static const bad_problem bad_problems[] = {
    /* syntax and structure */
    {OK "radius 600\n", "radius 600", NULL, "syntax error"},
    {OK "[routes]\nx = 1\n", "[routes]", "[routes]", "unknown section"},
    {OK "colour = red\n", "colour", "colour", "unknown key in [route]"},
    {VEH ROUTE "cant = 0.1\n", "cant = 0.1\n", "cant", "duplicate key"},
    /* [scenario NAME] sections (docs/problem-file.md, "[scenario NAME]") */
    {ROUTE "[scenario a]\nspeed = 20\nrole = constraint\n", "[scenario a]", "role",
     "no scenario has role = objective"},
    {ROUTE "[scenario a]\nspeed = 20\nrole = both\n", "role = both", "role", "allowed"},
    {ROUTE "[scenario a]\nspeed = 20\nweight = 0\n", "weight", "weight", "out of range"},
    {ROUTE "[scenario a]\nspeed = 200\n", "speed", "speed", "out of range"},
    {ROUTE "[scenario a]\nspeed = 20\ncolour = red\n", "colour", "colour",
     "unknown key in [scenario a]"},
    {ROUTE "[scenario a-b]\nspeed = 20\n", "[scenario a-b]", "[scenario a-b]",
     "not a scenario name"},
    {OK "[scenario a]\nspeed = 20\n", "[vehicle]", "[vehicle]", "not used with [scenario"},
    {ROUTE "[scenario a]\nspeed = 20\n[constraints]\nb.x-y = -1, 1\n", "b.x-y", "b.x-y",
     "not a quantity name"},
    /* missing required keys */
    {VEH "[route]\ncant = 0.15\n", "[route]", "radius", "missing in [route]"},
    {VEH "[route]\nradius = 600\n", "[route]", "cant", "missing in [route]"},
    {ROUTE, NULL, "speed", "missing, and no [vehicle] section"},
    /* non-numeric and out-of-range numbers */
    {VEH "[route]\nradius = abc\ncant = 0.15\n", "radius", "radius", "is not a number"},
    {VEH "[route]\nradius = 600 m\ncant = 0.15\n", "radius", "radius", "is not a number"},
    {VEH "[route]\nradius = 0\ncant = 0.15\n", "radius", "radius", "out of range (allowed [10, 1000000])"},
    {VEH "[route]\nradius = 0x258\ncant = 0.15\n", "radius", "radius", "is not a number"},
    {VEH "[route]\nradius = 1e9\ncant = 0.15\n", "radius", "radius", "out of range"},
    {VEH "[route]\nradius = -5\ncant = 0.15\n", "radius", "radius", "out of range"},
    {VEH "[route]\nradius = 600\ncant = -0.01\n", "cant", "cant", "out of range (allowed [0, 0.2])"},
    {VEH "[route]\nradius = 600\ncant = 0.25\n", "cant", "cant", "out of range (allowed [0, 0.2])"},
    {VEH "[route]\nradius = 600\ncant = nan\n", "cant", "cant", "is not a number"},
    {"[vehicle]\nspeed = 0\n" ROUTE, "speed", "speed", "out of range (allowed (0, 150])"},
    {"[vehicle]\nspeed = 200\n" ROUTE, "speed", "speed", "out of range"},
    {OK "length = 0\n", "length", "length", "out of range (allowed [0.001, 10000])"},
    {OK "length = 1e12\n", "length", "length", "out of range"},
    {OK "f_adm = 1e-9\n", "f_adm", "f_adm", "length = rule gives"},
    {OK "length = -3\n", "length", "length", "out of range"},
    {OK "length = long\n", "length", "length", "is not a number"},
    {VEH "[route]\nradius = 600\ncant = 0\n", "cant", "cant", "length = rule: the rule gives 0 for cant = 0"},
    {OK "rail_spacing = 0.1\n", "cant", "cant", "cant / rail_spacing = 1.5 (allowed < 1)"},
    {OK "rail_spacing = 0\n", "rail_spacing", "rail_spacing", "out of range"},
    {OK "rail_spacing = 1.435\n", "rail_spacing", "rail_spacing",
     "rail_spacing = 1.435 m but the wagon2 parameters have 2 b0 = 1.5 m (allowed: equal"},
    {OK "straight = -1\n", "straight", "straight", "out of range (allowed (0, 10000])"},
    {OK "straight = 0\n", "straight", "straight", "out of range (allowed (0, 10000])"},
    {OK "straight = 1e12\n", "straight", "straight", "out of range"},
    /* wagon2's front wheelset (+a = 4.5 m) must start on the straight (issue 11, 18) */
    {OK "straight = 4\n", "straight", "straight",
     "4 m is shorter than the vehicle's front offset 4.5 m (allowed >= 4.5 m"},
    {OK "arc = -1\n", "arc", "arc", "out of range"},
    {OK "arc = 1e7\n", "arc", "arc", "out of range (allowed [0, 10000])"},
    /* sizes the numbers imply (docs/problem-file.md, "Sizes") */
    {OK "[simulation]\nds_out = 1e-9\n", "ds_out", "ds_out", "would need 2.92e+11 trajectory rows"},
    {OK "[collocation]\nh_max = 0.001\n", "h_max", "h_max", "would need 2.92e+05 intervals"},
    {OK "[collocation]\nh_max = 2\nh_min = 1e-300\ngrowth = 1.0000000001\n", "h_min", "h_min",
     "intervals (allowed at most 50000)"},
    {OK "f_adm = 0\n", "f_adm", "f_adm", "out of range (allowed (0, 1])"},
    /* [curve] */
    {OK "[curve]\ndegree = 2\n", "degree", "degree", "out of range (allowed integer in [3, 15])"},
    {OK "[curve]\ndegree = 16\n", "degree", "degree", "out of range"},
    {OK "[curve]\ndegree = 9.5\n", "degree", "degree", "is not an integer"},
    {OK "[curve]\ndegree = 10\n", "degree", "degree", "has no standard curve"},
    {OK "[curve]\nfamily = standard\ndegree = 8\n", "degree", "degree", "needs an odd degree"},
    {OK "[curve]\nfamily = spiral\n", "family", "family", "is not allowed (allowed: polynomial"},
    {OK "[curve]\nfamily = bloss\ndegree = 9\n", "degree", "degree", "not used by family = bloss"},
    {OK "[curve]\ninitial = best\n", "initial", "initial", "is not allowed (allowed: standard, parabola, coefficients)"},
    {OK "[curve]\ninitial = coefficients\nA11 = 0.5\n", "A11", "A11", "above the degree n = 9 (allowed A3 .. A9)"},
    {OK "[curve]\nA5 = 0.5\n", "A5", "A5", "only with initial = coefficients"},
    {OK "[curve]\ninitial = coefficients\nA3 = x\n", "A3", "A3", "is not a number"},
    {OK "[curve]\nA16 = 1\n", "A16", "A16", "unknown key in [curve]"},
    {OK "[curve]\nh_cg = 1.5\n", "h_cg", "h_cg", "allowed only with family = viennese"},
    {OK "[curve]\nfamily = viennese\nh_cg = 6\n", "h_cg", "h_cg", "out of range (allowed [0, 5])"},
    {OK "[curve]\nfamily = sine\ninitial = standard\n", "initial", "initial", "allowed only with family = polynomial"},
    {VEH "[route]\nradius = 600\ncant = 1e-9\n", "cant", "cant", "length = rule: the rule gives"},
    /* [boundary] */
    {OK "[boundary]\nk_start = 0.001\n", "k_start", "k_start", "k(0) = 0 holds by construction"},
    {OK "[boundary]\nk_start = free\n", "k_start", "k_start", "k(0) = 0 holds by construction"},
    {OK "[boundary]\ndk_middle = 0\n", "dk_middle", "dk_middle", "unknown key in [boundary]"},
    {OK "[boundary]\nd2k_end = 0\n", "d2k_end", "d2k_end", "unknown key in [boundary]"},
    {OK "[boundary]\nd8k_end = 0\n", "d8k_end", "d8k_end", "order 8 exceeds n - 2 = 7"},
    {OK "[boundary]\ndk_end = abc\n", "dk_end", "dk_end", "is not a number"},
    {OK "[boundary]\ndk_end = 1/R\n", "dk_end", "dk_end", "is not a number"},
    {OK "[curve]\ndegree = 3\n[boundary]\ndk_start = 0\n", "dk_start", "dk_start", "too many conditions"},
    {OK "length = 100\n[curve]\nfamily = cosine\n[boundary]\nk_end = 1/R\n", "[boundary]", "[boundary]", "not used by family = cosine"},
    /* [vehicle] */
    {OK "[vehicle]\nspeed = 30\n", "speed = 30", "speed", "duplicate key in [vehicle] (first given at line 2)"},
    {"[vehicle]\nspeed = 24.26\nmodel = tram\n" ROUTE, "model", "model", "is not allowed (allowed: wagon2, vehicle)"},
    {"[vehicle]\nspeed = 24.26\nparameters = no_such_file.ini\n" ROUTE, "parameters", "parameters", "cannot read"},
    {"[vehicle]\nspeed = 24.26\nparameters = .\n" ROUTE, "parameters", "parameters", "cannot read"},
    {"[vehicle]\nspeed = 24.26\nfile = no_such_file.ini\n" ROUTE, "file", "file", "cannot read"},
    {"[vehicle]\nspeed = 24.26\nfile = bad.ini\n" ROUTE, "file", "file", "is not a vehicle file"},
    {"[vehicle]\nspeed = 24.26\nmodel = vehicle\n" ROUTE, "[vehicle]", "file", "missing in [vehicle]"},
    {"[vehicle]\nspeed = 24.26\nfile = bad.ini\nparameters = bad.ini\n" ROUTE, "parameters", "parameters", "not used with file"},
    /* [objective], [constraints] */
    {OK "[objective]\nkind = median\n", "kind", "kind", "is not allowed (allowed: mean_abs"},
    {OK "[objective]\noutput = a-b\n", "output", "output", "is not a name"},
    {OK "[objective]\nterms = mean_abs(a_b) + 0.1*mean_cube(a_b)\n", "terms", "terms",
     "'0.1*mean_cube(a_b)' is not a term (allowed: at most 8 terms W*KIND(NAME)"},
    {OK "[objective]\ncombine = worst\n", "combine", "combine",
     "worst of 1 term (allowed: with at least 2 terms or objective scenarios"},
    {OK "[objective]\ncombine = best\n", "combine", "combine", "allowed"},
    {OK "[constraints]\nu_1 = 0.006\n", "u_1", "u_1", "is not a bound"},
    {OK "[constraints]\nu_1 = 0.006, -0.006\n", "u_1", "u_1", "empty bound"},
    {OK "[constraints]\nu_1 = -inf, inf\n", "u_1", "u_1", "bounds nothing"},
    {OK "[constraints]\nu_1 = a, 1\n", "u_1", "u_1", "is not a bound"},
    {OK "[constraints]\nu_1 = 0, 1, 2\n", "u_1", "u_1", "is not a bound"},
    {OK "[constraints]\n1u = 0, 1\n", "1u", "1u", "not a quantity name"},
    /* numerics */
    {OK "[collocation]\nscheme = euler\n", "scheme", "scheme", "is not allowed (allowed: trapezoidal"},
    {OK "[collocation]\nh_max = 0\n", "h_max", "h_max", "out of range (allowed (0, 50])"},
    {OK "[collocation]\nh_max = 0.5\nh_min = 1\n", "h_min", "h_min", "out of range (allowed (0, 0.5])"},
    {OK "[collocation]\nh_max = 2\nh_first = 1\n", "h_first", "h_first", "out of range (allowed [2, 50])"},
    {OK "[collocation]\ngrowth = 1\n", "growth", "growth", "out of range (allowed (1, 10])"},
    {OK "[collocation]\nabs_quadrature = exact\n", "abs_quadrature", "abs_quadrature",
     "is not allowed (allowed: interpolant, slacks, auto"},
    {OK "[collocation]\nmesh_tol = 0.1\n", "mesh_tol", "mesh_tol", "out of range (allowed [0, 0.01])"},
    {OK "[collocation]\nmesh_max_refine = -1\n", "mesh_max_refine", "mesh_max_refine", "out of range"},
    {OK "[solver]\ntol = 0\n", "tol", "tol", "out of range (allowed (0, 0.01])"},
    {OK "[solver]\ntol = 0.1\n", "tol", "tol", "out of range"},
    {OK "[solver]\nmax_iter = -1\n", "max_iter", "max_iter", "out of range"},
    {OK "[solver]\nhessian = bfgs\n", "hessian", "hessian", "is not allowed (allowed: exact, limited-memory, forward, differences)"},
    {OK "[solver]\nprint_level = 13\n", "print_level", "print_level", "out of range (allowed integer in [0, 12])"},
    {OK "[solver]\nprogress = 2\n", "progress", "progress", "out of range"},
    /* Ipopt's file options: refused without --allow-ipopt-files (issue 11, 14) */
    {OK "[solver]\noption_file = missing.opt\n", "option_file", "option_file", "refused"},
    {OK "[ipopt]\noutput_file = /tmp/x.log\n", "output_file", "output_file", "refused"},
    {OK "[ipopt]\noption_file_name = x.opt\n", "option_file_name", "option_file_name", "refused"},
    {OK "[ipopt]\nBad-Key = 1\n", "Bad-Key", "Bad-Key", "not an Ipopt option name"},
    {OK "[ipopt]\nmu_strategy =\n", "mu_strategy", "mu_strategy", "empty value"},
    {OK "[simulation]\nrtol = 1e-2\n", "rtol", "rtol", "out of range (allowed [1e-12, 0.001])"},
    {OK "[simulation]\nlinsol = lapack\n", "linsol", "linsol", "is not allowed (allowed: dense, klu)"},
    {OK "[simulation]\nmax_steps = 0\n", "max_steps", "max_steps", "out of range"},
    {OK "[simulation]\nverify_rtol = 1\n", "verify_rtol", "verify_rtol", "out of range"},
    /* [problem], [output] */
    {OK "[problem]\nname = a b\n", "name", "name", "is not a valid name"},
    {OK "[problem]\ncase = -1\n", "case", "case", "out of range"},
    {OK "[problem]\ntype_printed = 6\n", "type_printed", "type_printed", "out of range (allowed integer in [1, 5])"},
    {OK "[problem]\nl0_printed = 0\n", "l0_printed", "l0_printed", "out of range (allowed (0, inf))"},
    {OK "[output]\ndir =\n", "dir", "dir", "empty folder name"},
};

#define N_BAD_PROBLEMS (sizeof bad_problems / sizeof bad_problems[0])

#endif
