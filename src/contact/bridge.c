/* Liquid-bridge validity (Willett et al. 2000): V/R^3 < 1e-3. */
#include <math.h>

#include "saren/contact.h"

saren_status saren_bridge_check(double V, double R, saren_error *err) {
  if (!isfinite(V) || V < 0.0) return saren_fail(err, SAREN_EINVAL, "bridge volume %g m^3 must be >= 0 and finite", V);
  if (!(R > 0.0)) return saren_fail(err, SAREN_EINVAL, "effective radius %g m must be > 0", R);
  double ratio = V / (R * R * R);
  if (ratio >= SAREN_WILLETT_MAX_V_R3)
    return saren_fail(err, SAREN_ERANGE,
                      "bridge volume %g m^3 gives V/R^3 = %.3g >= %g for R = %g m: outside the Willett et al. (2000) "
                      "validity range",
                      V, ratio, SAREN_WILLETT_MAX_V_R3, R);
  return SAREN_OK;
}
