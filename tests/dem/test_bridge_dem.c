/* Liquid bridges in the DEM world:
 * - no bridge before first contact (two grains 1 um apart attract nothing);
 * - a bridge forms on contact and lasts until rupture at 2 S_c (hysteresis);
 * - two wet grains hanging under gravity (upper one fixed): the static overlap
 *   follows the force balance k delta = f_c(s_min) - m g; a grain heavier
 *   than f_c(s_min)/g falls off. */
#include "check.h"
#include "saren/contact.h"
#include "saren/dem.h"

static saren_world_def wet_def(double g) {
  saren_world_def def = saren_default_world_def();
  def.gravity_y = -g;
  def.k = 10.0;
  def.bridge_volume = 2e-18;
  def.mu = 0.6;
  def.mu_r = 0.075;
  return def;
}

int main(void) {
  const double r = 125e-6, V = 2e-18;
  saren_error err = {0};
  /* 1. hysteresis: gap 1 um (< rupture 1.48 um) but never touched: no force */
  saren_world_def def = wet_def(0.0);
  saren_world *w = saren_world_create(&def, 2, &err);
  saren_world_add_grain(w, 0.0, 0.0, r, 0);
  saren_world_add_grain(w, 2 * r + 1.0e-6, 0.0, r, 0);
  saren_world_prepare(w, &err);
  saren_world_step(w, 1000, &err);
  saren_grains g = saren_world_grains(w);
  CHECK(g.vx[0] == 0.0 && g.vx[1] == 0.0, "no bridge before first contact (v = %g, %g)", g.vx[0], g.vx[1]);
  /* push them into contact, then pull apart slowly: the bridge holds until 2 S_c */
  saren_world_set_velocity(w, 0, 0.0, 0, 0);
  saren_world_destroy(w);

  w = saren_world_create(&def, 2, &err);
  saren_world_add_grain(w, 0.0, 0.0, r, 1); /* fixed */
  saren_world_add_grain(w, 2 * r - 1e-8, 0.0, r, 0);
  saren_world_prepare(w, &err);
  saren_world_step(w, 10, &err);
  CHECK(saren_world_get_stats(w).bridges == 1, "bridge formed on contact");
  double rupture = saren_bridge_rupture(V, 20.0 * SAREN_PI / 180.0);
  /* drag the free grain away at constant speed by resetting its velocity */
  const double vpull = 1e-4;
  double gap_at_rupture = -1.0;
  for (int s = 0; s < 2000000; s++) {
    saren_world_set_velocity(w, 1, vpull, 0.0, 0.0);
    saren_world_step(w, 1, &err);
    g = saren_world_grains(w);
    if (saren_world_get_stats(w).bridges == 0) { gap_at_rupture = g.x[1] - g.x[0] - 2 * r; break; }
  }
  CHECK_NEAR(gap_at_rupture, rupture, 2e-8, "bridge ruptures at 2 S_c = (1 + phi/2) V^(1/3)");
  saren_world_destroy(w);

  /* 2. hanging grain under Mars gravity */
  def = wet_def(3.7);
  w = saren_world_create(&def, 2, &err);
  saren_world_add_grain(w, 0.0, 0.0, r, 1);
  saren_world_add_grain(w, 0.0, -2 * r + 1e-8, r, 0);
  CHECK(saren_world_prepare(w, &err) == SAREN_OK, "prepare hanging pair");
  saren_world_step(w, 200000, &err);
  g = saren_world_grains(w);
  double m = g.m[1], fmax = saren_willett_force(r, V, 0.073, cos(20.0 * SAREN_PI / 180.0), 0.5e-6);
  double overlap = 2 * r - (g.y[0] - g.y[1]);
  double expect = (fmax - m * 3.7) / def.k;
  printf("hanging: m g = %.4g N, f_c(s_min) = %.4g N, overlap %.6g m, force balance %.6g m\n", m * 3.7, fmax, overlap, expect);
  CHECK_REL(overlap, expect, 1e-3, "static overlap from k delta = f_c(s_min) - m g");
  saren_world_destroy(w);

  /* 3. heavier than the bridge can hold (g large): falls off */
  def = wet_def(1.2 * fmax / m);
  w = saren_world_create(&def, 2, &err);
  saren_world_add_grain(w, 0.0, 0.0, r, 1);
  saren_world_add_grain(w, 0.0, -2 * r + 1e-8, r, 0);
  saren_world_prepare(w, &err);
  saren_world_step(w, 200000, &err);
  g = saren_world_grains(w);
  CHECK(g.y[0] - g.y[1] > 2 * r + rupture && saren_world_get_stats(w).bridges == 0,
        "grain with m g = 1.2 f_c(s_min) falls off (gap %.3g m)", g.y[0] - g.y[1] - 2 * r);
  saren_world_destroy(w);

  /* 4. the world refuses V outside the Willett range */
  def = wet_def(3.7);
  def.bridge_volume = 1e-3 * r * r * r * 2.0;
  w = saren_world_create(&def, 1, &err);
  saren_world_add_grain(w, 0, 0, r, 0);
  CHECK(saren_world_prepare(w, &err) == SAREN_ERANGE, "V/R^3 > 1e-3 refused by the world: %s", err.msg);
  saren_world_destroy(w);
  return check_done();
}
