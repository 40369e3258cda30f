/* Contact laws against their closed forms: Willett force at several S, the
 * 0.5 um cap, rupture distance, validity range, capped springs. */
#include <string.h>

#include "check.h"
#include "saren/contact.h"

int main(void) {
  const double R = 125e-6, V = 2e-18, gamma = 0.073, phi = 20.0 * SAREN_PI / 180.0, cphi = cos(phi);
  /* Willett et al. (2000), as in the paper's eq. 7, evaluated by hand here */
  const double S[] = {0.0, 0.1e-6, 0.5e-6, 1.0e-6, 3.0e-6};
  for (int k = 0; k < 5; k++) {
    double a = S[k] * sqrt(R / V);
    double expect = 2.0 * 3.141592653589793 * gamma * R * cphi / (1.0 + 2.1 * a + 10.0 * a * a);
    char what[64];
    snprintf(what, sizeof what, "Willett force at S = %g m", S[k]);
    CHECK_REL(saren_willett_force(R, V, gamma, cphi, S[k]), expect, 1e-12, what);
  }
  /* zero-gap force is 2 pi gamma R cos(phi) */
  CHECK_REL(saren_willett_force(R, V, gamma, cphi, 0.0), 2.0 * SAREN_PI * gamma * R * cphi, 1e-14, "f_c(0) = 2 pi gamma R cos phi");
  /* the design's remark: at V = 2e-18 the zero-gap force is ~170x the capped one */
  double ratio = saren_willett_force(R, V, gamma, cphi, 0.0) / saren_willett_force(R, V, gamma, cphi, 0.5e-6);
  CHECK(ratio > 150.0 && ratio < 190.0, "f_c(0)/f_c(0.5 um) = %.1f (design: ~170)", ratio);

  saren_bridge_law b = {V, gamma, cphi, 0.5e-6, saren_bridge_rupture(V, phi)};
  double fcap = saren_willett_force(R, V, gamma, cphi, 0.5e-6);
  CHECK_REL(saren_bridge_force(&b, R, 0.4e-6), fcap, 1e-14, "cap: 2S = 0.4 um gives f_c(S = 0.5 um)");
  CHECK_REL(saren_bridge_force(&b, R, -2e-6), fcap, 1e-14, "cap: overlapping grains give f_c(S = 0.5 um)");
  CHECK_REL(saren_bridge_force(&b, R, 1.2e-6), saren_willett_force(R, V, gamma, cphi, 0.6e-6), 1e-14,
            "above the cap: 2S = 1.2 um gives f_c(0.6 um)");
  CHECK_REL(b.rupture, (1.0 + phi / 2.0) * cbrt(V), 1e-14, "rupture 2 S_c = (1 + phi/2) V^(1/3)");
  CHECK_NEAR(b.rupture, 1.480e-6, 0.002e-6, "rupture distance at V = 2e-18 m^3 (~1.48 um)");

  saren_error err = {0};
  CHECK(saren_bridge_check(2e-18, R, &err) == SAREN_OK, "V/R^3 = 1e-6 accepted");
  CHECK(saren_bridge_check(1e-3 * R * R * R * 1.01, R, &err) == SAREN_ERANGE && strstr(err.msg, "Willett"),
        "V/R^3 > 1e-3 refused: %s", err.msg);
  CHECK(saren_bridge_check(NAN, R, &err) == SAREN_EINVAL, "NaN volume refused: %s", err.msg);
  CHECK(saren_bridge_check(-1e-18, R, &err) == SAREN_EINVAL, "negative volume refused: %s", err.msg);

  /* normal force never attractive */
  CHECK(saren_normal_force(10.0, 1.0, 1e-6, -1.0) == 0.0, "normal force clamped at 0 while separating fast");
  CHECK_REL(saren_normal_force(10.0, 0.5, 1e-6, 1e-5), 10.0 * 1e-6 + 0.5 * 1e-5, 1e-14, "normal force k d + eta v");
  /* capped spring: elastic below the limit, truncated history above */
  double xi = 0.0;
  double f = saren_capped_spring(2.0, 0.0, 1.0, 0.1, 1.0, &xi);
  CHECK(fabs(f + 0.2) < 1e-15 && fabs(xi - 0.1) < 1e-15, "spring below the limit: f = -k xi");
  f = saren_capped_spring(2.0, 0.0, 1.0, 1.0, 1.0, &xi);
  CHECK(fabs(f + 1.0) < 1e-15 && fabs(xi - 0.5) < 1e-15, "spring at the Coulomb limit: |f| = limit, xi = limit/k (%g, %g)", f, xi);
  return check_done();
}
