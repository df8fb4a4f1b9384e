/* EN 12299's P_CT in the NLP (docs/comfort.md section 10): the three max_abs terms of
 * a_pf, jerk_pf and roll_f (the problem reader's, from o->pct_term on) over the
 * standard's evaluation interval, and the composite rows
 *
 *   g1 = A tau_a + B tau_j - C + D (k tau_r)^E,   g2 = D (k tau_r)^E,   k = 180/pi,
 *
 * P_CT <= P iff g1 <= P and g2 <= P: the objective's worst case (min zeta, g_r <= zeta)
 * or two bound rows (docs/collocation.md section 5.8). */
#include "solve_impl.h"
#include "railopt/comfort.h"

#include <math.h>

/* The floor of tau_r (rad/s): keeps D E (E - 1) tau_r^(E - 2) finite for E < 2; 1e-3
 * deg/s adds at most D 1e-3^E < 2e-6 to P_CT (section 10). */
#define PCT_TAU_R_LO (1e-3 * RO_PI / 180.0)

void ro_solve_pct_rows(ro_ocp *ocp, const ro_problem *p)
{
  const ro_objective_spec *o = &p->objective;
  int which = o->pct ? o->pct : o->pct_bound, t0 = o->pct_term;
  if (!which) return;
  ro_pct_consts k = which == 1 ? ro_pct_standing() : ro_pct_seated();
  double s0, s1; /* the post-hoc P_CT's interval */
  ro_pct_interval(&p->route, p->v, NULL, &s0, &s1);
  for (int t = t0; t < t0 + 3; t++)
    ocp->obj_window[t] = 1, ocp->obj_win_lo[t] = s0, ocp->obj_win_hi[t] = s1;
  ocp->obj_tau_lo[t0 + 2] = PCT_TAU_R_LO;
  double d = k.D * pow(180.0 / RO_PI, k.E);
  ro_ocp_comp g1 = {{0}, {0}, -k.C, -HUGE_VAL, o->pct_bound ? o->pct_hi : HUGE_VAL};
  g1.c[t0] = k.A, g1.c[t0 + 1] = k.B, g1.c[t0 + 2] = d;
  g1.e[t0] = g1.e[t0 + 1] = 1.0, g1.e[t0 + 2] = k.E;
  ro_ocp_comp g2 = g1;
  g2.c[t0] = g2.c[t0 + 1] = 0.0, g2.c0 = 0.0;
  ocp->obj_comp[0] = g1, ocp->obj_comp[1] = g2;
  ocp->obj_ncomp = 2;
}
