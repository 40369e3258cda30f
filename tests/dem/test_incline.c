/* A grain on an inclined floor (gravity tilted by theta):
 * - with rolling blocked (large mu_r) it stays below tan(theta) = mu and
 *   slides above it, accelerating at g (sin - mu cos);
 * - with sliding blocked (large mu) it is held by rolling resistance below
 *   tan(theta) = mu_r (arm r at a wall, paper eq. 3) and rolls above it. */
#include "check.h"
#include "saren/dem.h"

/* returns the grain's downslope speed after t_run, and its spin */
static double run(double theta_deg, double mu, double mu_r, double t_run, double *omega) {
  saren_world_def def = saren_default_world_def();
  const double g = 3.7, th = theta_deg * SAREN_PI / 180.0;
  def.gravity_x = g * sin(th);
  def.gravity_y = -g * cos(th);
  def.k = 10.0;
  def.mu = mu;
  def.mu_r = mu_r;
  saren_error err = {0};
  saren_world *w = saren_world_create(&def, 1, &err);
  const double r = 125e-6;
  saren_world_add_grain(w, 0.0, r, r, 0);
  saren_world_add_wall(w, -1.0, 0.0, 1.0, 0.0);
  saren_world_prepare(w, &err);
  saren_world_stats st = saren_world_get_stats(w);
  saren_world_step(w, (long)(t_run / st.dt), &err);
  saren_grains gr = saren_world_grains(w);
  *omega = gr.w[0];
  double v = gr.vx[0];
  saren_world_destroy(w);
  return v;
}

int main(void) {
  const double mu = 0.6, mu_r = 0.075, g = 3.7, T = 0.05;
  double th_s = atan(mu) * 180.0 / SAREN_PI, th_r = atan(mu_r) * 180.0 / SAREN_PI, om;
  double v_below = run(th_s - 2.0, mu, 100.0, T, &om);
  CHECK(fabs(v_below) < 1e-4, "sliding: held at %.2f deg < atan(mu) (v = %.3g m/s)", th_s - 2.0, v_below);
  double v_above = run(th_s + 2.0, mu, 100.0, T, &om);
  double th = (th_s + 2.0) * SAREN_PI / 180.0, a = g * (sin(th) - mu * cos(th));
  CHECK_REL(v_above, a * T, 0.03, "sliding above atan(mu): v = g (sin - mu cos) t");
  CHECK(fabs(om) * 125e-6 < 0.01 * fabs(v_above), "sliding without rolling (w r = %.3g m/s)", om * 125e-6);
  double v_rb = run(th_r - 1.0, 10.0, mu_r, T, &om);
  CHECK(fabs(v_rb) < 1e-4, "rolling: held at %.2f deg < atan(mu_r) (v = %.3g m/s)", th_r - 1.0, v_rb);
  double v_ra = run(th_r + 1.0, 10.0, mu_r, T, &om);
  CHECK(v_ra > 1e-3, "rolling above atan(mu_r): rolls away (v = %.3g m/s)", v_ra);
  CHECK(fabs(fabs(om) * 125e-6 - v_ra) < 0.02 * v_ra, "rolls without slip (w r = %.4g, v = %.4g)", fabs(om) * 125e-6, v_ra);
  return check_done();
}
