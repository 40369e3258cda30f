/* The forcing's jumps (sunrise, sunset) are CVODE stop times found ahead of the
 * integrator (src/climate/cvode.c, next_discontinuity), not root functions:
 *  - the integrator restarts exactly once per sunrise and per sunset: the count of
 *    restarts equals the sign changes of the sun's elevation found by sampling
 *    saren_sun_flux every 10 s over the same span (mid and high latitude);
 *  - the stop times do not depend on how the run is cut: 3 sols in one call and in
 *    30 calls of 0.1 sol (the output interval) restart at the same jumps and end
 *    with the same temperatures (to the tolerance). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "climate/column.h" /* saren_climate_state (internal state access) */
#include "saren/climate.h"
#include "saren/orbit.h"
#include "saren/site.h"
#include "saren/sun.h"

#define T_AGREE_K 0.02 /* K: 100 x rtol 1e-5 x 200 K, a global-error bound for 3 sols */
#define SAMPLE_DT 10.0 /* s: far below the 15 min of the search, so it sees every crossing */

static int crossings(const saren_site *site, double t0, double t1) {
  saren_sun sun;
  saren_error err = {0};
  if (saren_sun_init(&sun, site, &err) != SAREN_OK) return -1;
  int n = 0;
  double g0 = saren_sun_flux(&sun, t0, 0.0).sin_elev;
  for (double t = t0 + SAMPLE_DT; t <= t1; t += SAMPLE_DT) {
    double g = saren_sun_flux(&sun, t, 0.0).sin_elev;
    if ((g < 0) != (g0 < 0)) n++;
    g0 = g;
  }
  return n;
}

static void run_case(const char *latitude, double t0, double sols, int expect_jumps) {
  saren_error err = {0};
  saren_site site;
  char *ov[] = {(char *)latitude};
  CHECK(saren_site_load("climate/palikir.ini", 1, ov, &site, &err) == SAREN_OK, "palikir (%s) loads (%s)", latitude, err.msg);
  saren_climate_def d = saren_default_climate_def();
  d.t_start = t0;
  d.rtol = 1e-5; /* the restarts do not depend on the tolerance; keeps the test short */
  const double t1 = t0 + sols * SAREN_MARS_SOL_S;
  saren_climate *a = saren_climate_create(&site, &d, &err);
  saren_climate *b = saren_climate_create(&site, &d, &err);
  CHECK(a && b, "columns created (%s)", err.msg);
  if (!a || !b) {
    saren_climate_destroy(a);
    saren_climate_destroy(b);
    saren_site_free(&site);
    return;
  }
  CHECK(saren_climate_advance(a, t1, &err) == SAREN_OK, "%s: one call (%s)", latitude, err.msg);
  int parts = (int)lround(sols * 10);
  for (int k = 1; k <= parts; k++)
    if (saren_climate_advance(b, t0 + k * (t1 - t0) / parts, &err) != SAREN_OK) break;
  CHECK(saren_climate_time(b) == t1, "%s: %d calls reach the end (%s)", latitude, parts, err.msg);
  saren_climate_stats sa = saren_climate_get_stats(a), sb = saren_climate_get_stats(b);
  int expect = crossings(&site, t0, t1);
  printf("%s, %.0f sols from Ls %.1f: %d sunrise/sunset crossings by sampling; restarts %ld (one call), %ld (%d calls); "
         "steps %ld, %ld; error-test failures %ld; root events %ld, %ld; switches %ld, %ld; reinits %ld, %ld\n",
         latitude, sols, saren_orbit_ls(t0), expect, sa.forcing_restarts, sb.forcing_restarts, parts, sa.steps, sb.steps,
         sa.err_test_fails, sa.root_events, sb.root_events, sa.phase_switches, sb.phase_switches, sa.reinits, sb.reinits);
  if (expect_jumps) CHECK(expect >= 2 * (int)sols - 1, "%s: the sun rises and sets (%d crossings)", latitude, expect);
  else CHECK(expect == 0, "%s: polar day, no sunrise or sunset (%d crossings)", latitude, expect);
  CHECK(sa.forcing_restarts == expect, "%s: one restart per crossing (%ld, sampled %d)", latitude, sa.forcing_restarts, expect);
  CHECK(sb.forcing_restarts == sa.forcing_restarts, "%s: same restarts in %d calls (%ld vs %ld)", latitude, parts,
        sb.forcing_restarts, sa.forcing_restarts);
  /* the two runs take different steps (CVODE's step choice is not independent of the
   * output times, as measured before the stop times too: 1274 against 1202 steps here),
   * so their temperatures agree to the tolerance, not to rounding */
  int nv = saren_climate_nv(a), N = saren_climate_layers(a);
  const double *ya = saren_climate_state(a), *yb = saren_climate_state(b);
  double worst = 0;
  for (int j = 0; j < N; j++)
    if (fabs(ya[nv * j] - yb[nv * j]) > worst) worst = fabs(ya[nv * j] - yb[nv * j]);
  CHECK(worst < T_AGREE_K, "%s: same temperatures in one and in %d calls (largest difference %.3g K)", latitude, parts, worst);
  saren_climate_destroy(a);
  saren_climate_destroy(b);
  saren_site_free(&site);
}

int main(void) {
  run_case("site.latitude=-41.6", 0.0, 3, 1);                  /* Palikir itself, Ls 0 */
  run_case("site.latitude=-60", 0.3 * SAREN_MARS_YEAR_S, 3, 1); /* high southern latitude near southern winter solstice: short days */
  run_case("site.latitude=75", 0.3 * SAREN_MARS_YEAR_S, 3, 0);  /* northern summer (Ls 93) at 75 N: polar day, no jumps */
  return check_done();
}
