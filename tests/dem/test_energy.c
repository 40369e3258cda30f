/* No damping, no friction, no cohesion, no gravity: total energy (kinetic +
 * elastic) of a row of grains bouncing between two walls is conserved over many
 * collisions, to a bound that shrinks as dt^2 (velocity Verlet). */
#include <gsl/gsl_rng.h>

#include "check.h"
#include "saren/dem.h"

/* max relative energy error over the run for a given dt fraction */
static double drift(double dt_fraction, long *collisions_out) {
  saren_world_def def = saren_default_world_def();
  def.k = 10.0;
  def.damping = 0.0;
  def.mu = 0.0;
  def.mu_r = 0.0;
  def.gravity_y = 0.0;
  def.dt_fraction = dt_fraction;
  saren_error err = {0};
  const int n = 12;
  saren_world *w = saren_world_create(&def, n, &err);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 7);
  const double L = 0.004, r = 125e-6;
  for (int k = 0; k < n; k++) {
    /* a row of grains of mixed sizes between two walls: many head-on collisions */
    int i = saren_world_add_grain(w, (k + 0.5) * L / n, 0.5 * L, r * (0.8 + 0.4 * gsl_rng_uniform(rng)), 0);
    saren_world_set_velocity(w, i, 0.2 * (gsl_rng_uniform(rng) - 0.5), 0.0, 0.0);
  }
  gsl_rng_free(rng);
  saren_world_add_wall(w, 0, 0, L, 0);
  saren_world_add_wall(w, 0, L, L, L);
  saren_world_add_wall(w, 0, 0, 0, L);
  saren_world_add_wall(w, L, 0, L, L);
  saren_world_prepare(w, &err);
  double k0, g0, e0;
  saren_world_energy(w, &k0, &g0, &e0);
  double E0 = k0 + g0 + e0, worst = 0.0;
  /* fixed simulated time: 0.05 s */
  saren_world_stats st = saren_world_get_stats(w);
  long steps = (long)(0.05 / st.dt), collisions = 0;
  int prev = 0;
  for (long s = 0; s < steps; s += 10) {
    saren_world_step(w, 10, &err);
    double kk, gg, ee;
    saren_world_energy(w, &kk, &gg, &ee);
    st = saren_world_get_stats(w);
    /* compare between collisions (no overlap anywhere): the energy carried
     * out of all collisions so far, without the in-contact oscillation */
    double rel = fabs(kk + gg + ee - E0) / k0;
    if (st.contacts == 0 && rel > worst) worst = rel;
    if (st.contacts > prev) collisions += st.contacts - prev;
    prev = st.contacts;
  }
  *collisions_out = collisions;
  saren_world_destroy(w);
  return worst;
}

int main(void) {
  long c1, c2, c3;
  double e1 = drift(1.0 / 25.0, &c1), e2 = drift(1.0 / 50.0, &c2), e3 = drift(1.0 / 100.0, &c3);
  printf("max |E - E0| / KE0: dt = t_c/25: %.3g (%ld contact starts), t_c/50: %.3g, t_c/100: %.3g\n", e1, c1, e2, e3);
  CHECK(c1 > 100, "many collisions in the run (%ld)", c1);
  /* stated bound: at dt = t_c/50 the energy error stays below 1% of the initial kinetic energy */
  CHECK(e2 < 1e-2, "energy conserved to < 1%% at dt = t_c/50 (%.3g)", e2);
  /* stated second-order bound |dE|/KE0 <= 0.5 (pi dt/t_c)^2 at every dt; single
   * collisions err by O(dt^3) with a sign set by the onset phase, so the run's
   * error is a random walk under that envelope rather than an exact power law */
  const double f[3] = {25.0, 50.0, 100.0}, e[3] = {e1, e2, e3};
  for (int k = 0; k < 3; k++) {
    double bound = 0.5 * pow(SAREN_PI / f[k], 2.0);
    CHECK(e[k] <= bound, "dt = t_c/%.0f: error %.3g <= 0.5 (pi dt/t_c)^2 = %.3g", f[k], e[k], bound);
  }
  CHECK(e1 / e3 > 4.0, "4x smaller dt gives more than 4x smaller error (better than first order): %.1f", e1 / e3);
  return check_done();
}
