/* Boundary conditions: names, the default set, validation (docs/geometry.md,
 * "Boundary conditions"). */
#include "railopt/bc.h"
#include "railopt/geometry.h"

#include <math.h>
#include <stdio.h>

#include "geometry/bc_impl.h"

const char *ro_bc_cond_name(const ro_bc_cond *c, char *buf, size_t len)
{
  static const char *const primes[] = {"", "'", "''", "'''"};
  const char *at = c->at_end ? "l0" : "0";
  if (c->order >= 0 && c->order <= 3)
    snprintf(buf, len, "k%s(%s)", primes[c->order], at);
  else
    snprintf(buf, len, "k^(%d)(%s)", c->order, at);
  return buf;
}

ro_int ro_bc_default(double R, ro_bc_cond *cond)
{
  cond[0].order = 0;
  cond[0].at_end = 1;
  cond[0].value = 1.0 / R; /* k(l0) = 1/R: the curve meets the arc */
  return 1;
}

static ro_status bad_cond(ro_error *err, const ro_bc_cond *c, const char *what)
{
  char name[32];
  return ro_error_set(err, RO_ERR_INPUT, "%s = %g: %s", ro_bc_cond_name(c, name, sizeof name),
                      c->value, what);
}

/* One condition on its own: order (0..maxord, why names the limit), place, value. */
static ro_status check_one(const ro_bc_cond *c, int maxord, const char *why, ro_error *err)
{
  char what[160];
  if (c->at_end != 0 && c->at_end != 1)
    return ro_error_set(err, RO_ERR_INPUT, "condition at_end = %d: allowed 0 (l = 0) or 1 (l = l0)",
                        c->at_end);
  if (c->order < 0 || c->order > maxord) {
    snprintf(what, sizeof what, "derivative order %d is out of range (allowed 0..%d %s)",
             c->order, maxord, why);
    return bad_cond(err, c, what);
  }
  if (c->order == 0 && c->at_end == 0)
    return bad_cond(err, c, c->value == 0.0
        ? "holds by construction (the family has no constant term); remove it"
        : "impossible: the family has no constant term, so k(0) = 0 always");
  if (!isfinite(c->value)) return bad_cond(err, c, "the value is not finite");
  return RO_OK;
}

/* The checks shared by both families: ncoef coefficients, orders up to maxord; owner
 * names the coefficients ("degree 9", "the spline on 8 knots"), why the order limit. */
static ro_status validate(const ro_bc_cond *cond, ro_int ncond, int maxord, ro_int ncoef,
                          const char *owner, const char *why, double R, double l0,
                          ro_error *err)
{
  if (!(R > 0.0) || !isfinite(R))
    return ro_error_set(err, RO_ERR_INPUT, "R: %g is out of range (allowed (0, inf) m)", R);
  if (!(l0 > 0.0) || !isfinite(l0))
    return ro_error_set(err, RO_ERR_INPUT, "l0: %g is out of range (allowed (0, inf) m)", l0);
  if (ncond < 0 || ncond > RO_MAX_BC)
    return ro_error_set(err, RO_ERR_INPUT, "%d conditions: allowed 0..%d", (int)ncond, RO_MAX_BC);
  for (ro_int r = 0; r < ncond; r++) {
    ro_status st = check_one(&cond[r], maxord, why, err);
    if (st != RO_OK) return st;
    for (ro_int q = 0; q < r; q++)
      if (cond[q].order == cond[r].order && cond[q].at_end == cond[r].at_end)
        return bad_cond(err, &cond[r], "duplicate: the same condition is given twice");
    if (r >= ncoef) {
      char what[160];
      snprintf(what, sizeof what, "one condition too many: %s has %d coefficients, "
               "so at most %d conditions", owner, (int)ncoef, (int)ncoef);
      return bad_cond(err, &cond[r], what);
    }
  }
  return RO_OK;
}

ro_status ro_bc_validate_(const ro_bc_cond *cond, ro_int ncond, int degree, double R,
                          double l0, ro_error *err)
{
  if (degree < 3 || degree > RO_MAX_DEGREE)
    return ro_error_set(err, RO_ERR_INPUT, "degree: %d is out of range (allowed 3..%d)", degree,
                        RO_MAX_DEGREE);
  char owner[32], why[96];
  snprintf(owner, sizeof owner, "degree %d", degree);
  snprintf(why, sizeof why, "for degree %d: the curvature is a polynomial of degree n - 2",
           degree);
  return validate(cond, ncond, degree - 2, degree - 2, owner, why, R, l0, err);
}

ro_status ro_bc_validate_spline_(const ro_bc_cond *cond, ro_int ncond, ro_int nknot,
                                 double R, double l0, ro_error *err)
{
  char owner[40];
  snprintf(owner, sizeof owner, "the spline on %d knots", (int)nknot);
  return validate(cond, ncond, 3, nknot + 1, owner,
                  "for the spline: its curvature is cubic between knots", R, l0, err);
}
