/* The angle measurement on synthetic piles of known angle. */
#include "check.h"
#include "saren/scene.h"

int main(void) {
  const double dmax = 300e-6, L = 20 * dmax;
  const double angles[] = {25.0, 30.0, 38.0, 45.0};
  for (int a = 0; a < 4; a++) {
    double t = tan(angles[a] * SAREN_PI / 180.0);
    /* columns of grain centres just under the line y = t (L - x) (the top 2 d_max of each) */
    double x[4000], y[4000];
    int n = 0;
    for (double xx = -5 * dmax; xx < L && n < 4000; xx += 0.25 * dmax)
      for (double yy = fmax(0.5 * dmax, t * (L - xx) - 2.0 * dmax); yy <= t * (L - xx) && n < 4000; yy += 0.1 * dmax) { x[n] = xx; y[n] = yy; n++; }
    double th0 = saren_pile_angle(x, y, n, 0.0, 0.5 * dmax, L);
    double th10 = saren_pile_angle(x, y, n, 10 * dmax, 0.5 * dmax, L);
    char what[64];
    snprintf(what, sizeof what, "theta(0) of a %.0f deg pile", angles[a]);
    /* discretisation: the highest centre lies up to 0.1 d_max below the line */
    CHECK_NEAR(th0, angles[a], 0.1 * 180.0 / SAREN_PI * dmax / (L - 0.5 * dmax) + 1e-9, what);
    snprintf(what, sizeof what, "theta(10 d_max) of a %.0f deg pile", angles[a]);
    CHECK_NEAR(th10, angles[a], 0.1 * 180.0 / SAREN_PI * dmax / (10 * dmax - 0.5 * dmax) + 1e-9, what);
  }
  double xs[1] = {5.0};
  double ys[1] = {1.0};
  CHECK(isnan(saren_pile_angle(xs, ys, 1, 0.0, 0.5 * dmax, L)), "no grain in reach gives NaN");
  return check_done();
}
