/* The V(t) source bound to the climate API: it reaches every t_stop exactly
 * (sub-steps on sample boundaries), it counts humid sols like an independent
 * sampling of the same climate, and a threshold it cannot reach fires no
 * event. Palikir site, sol-mean forcing (fast), 30 sols. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "saren/climate.h"
#include "saren/coupling.h"
#include "saren/orbit.h"

#define SOL SAREN_MARS_SOL_S
#define NSOL 30

int main(void) {
  saren_error err = {0};
  saren_site site;
  CHECK(saren_site_load("climate/palikir.ini", 0, NULL, &site, &err) == SAREN_OK, "site loads (%s)", err.msg);
  saren_climate_def def = saren_default_climate_def();
  def.forcing = SAREN_FORCING_SOL_MEAN;
  const double dt = SOL / 24;

  /* reference: the surface RH sampled at the same sub-steps, sol maxima */
  saren_climate *a = saren_climate_create(&site, &def, &err);
  CHECK(a != NULL, "climate A (%s)", err.msg);
  double solmax[NSOL + 1];
  for (int s = 0; s <= NSOL; s++) solmax[s] = -1;
  solmax[0] = saren_climate_rh_at_depth(a, 0);
  for (int k = 1; k <= 24 * NSOL; k++) {
    saren_climate_advance(a, k * dt, &err);
    int s = (int)floor(saren_climate_time(a) / SOL + 1e-9);
    if (s > NSOL) s = NSOL;
    double rh = saren_climate_rh_at_depth(a, 0);
    if (rh > solmax[s]) solmax[s] = rh;
  }
  double lo = INFINITY, hi = -INFINITY;
  for (int s = 0; s < NSOL; s++) { lo = fmin(lo, solmax[s]); hi = fmax(hi, solmax[s]); }
  double rh_min = 0.5 * (lo + hi);
  int humid_ref = 0;
  for (int s = 0; s < NSOL - 1; s++) humid_ref += solmax[s] >= rh_min;
  CHECK(hi > lo, "sol-maximum surface RH varies over the 30 sols (%.4f..%.4f); threshold %.4f, %d humid sols", lo, hi,
        rh_min, humid_ref);

  /* the binding, advanced one sol at a time with an unreachable threshold */
  saren_climate *b = saren_climate_create(&site, &def, &err);
  saren_vsource src;
  CHECK(saren_vsource_climate(&src, b, 0.03, rh_min, dt, NSOL * SOL, &err) == SAREN_OK, "binding (%s)", err.msg);
  double humid = 0, worst = 0;
  int crossed = 0;
  saren_vstate st;
  for (int s = 1; s <= NSOL; s++) {
    if (src.advance(src.self, s * SOL, NAN, 1e-3, &st, &err) != SAREN_OK) { CHECK(0, "advance: %s", err.msg); break; }
    worst = fmax(worst, fabs(st.t - s * SOL));
    humid += st.humid_s;
    crossed |= st.crossed;
  }
  CHECK(worst == 0.0, "every advance reaches t_stop exactly (worst %.3g s)", worst);
  CHECK(crossed == 0, "no event for thresholds V cannot reach (V at 3 cm = %.3g m^3)", st.v);
  int nh = (int)lround(humid / SOL);
  CHECK(fabs(humid - nh * SOL) < 1e-6 && abs(nh - humid_ref) <= 1,
        "humid sols counted in full: %d (reference %d, +-1 for the sol still open at the end)", nh, humid_ref);
  CHECK_NEAR(st.ls, saren_orbit_ls(NSOL * SOL), 1e-9, "Ls from the model orbit");
  saren_vsource_free(&src);
  saren_climate_destroy(a);
  saren_climate_destroy(b);
  saren_site_free(&site);
  return check_done();
}
