/* Profiles: the common evaluation of every kind, the test profiles (cone, knife edge),
 * and freeing (docs/contact.md section 1). */
#include "contact/contact_impl.h"

#include "railopt/alloc.h"

void ro_profile_cone(ro_profile *p, double lambda)
{
  *p = (ro_profile){.kind = RO_PROFILE_CONE, .lo = -70.0, .hi = 60.0, .param = lambda};
}

void ro_profile_knife(ro_profile *p, double rho)
{
  *p = (ro_profile){.kind = RO_PROFILE_KNIFE, .lo = -0.5, .hi = 0.5, .param = rho};
}

void ro_profile_clear(ro_profile *p)
{
  if (!p) return;
  ro_free(p->x);
  ro_free(p->f);
  ro_free(p->m);
  p->x = p->f = p->m = NULL;
  p->n = 0;
}

int ro_profile_eval(const ro_profile *p, double x, double f[3])
{
  if (!(x >= p->lo && x <= p->hi)) return -1;
  switch (p->kind) {
  case RO_PROFILE_S1002: ro_s1002_eval(x, f); break;
  case RO_PROFILE_UIC60: ro_uic60_eval(x, f); break;
  case RO_PROFILE_CONE: f[0] = -p->param * x, f[1] = -p->param, f[2] = 0; break;
  case RO_PROFILE_KNIFE:
    f[0] = x * x / (2 * p->param), f[1] = x / p->param, f[2] = 1 / p->param;
    break;
  case RO_PROFILE_SPLINE: ro_spline_eval(p, x, f); break;
  }
  return 0;
}
