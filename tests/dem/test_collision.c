/* Two grains head-on: coefficient of restitution and contact duration
 * against the analytic linear spring-dashpot solution, under- and over-damped.
 * Reduced mass m* = m/2: m* d'' + eta d' + k d = 0, d(0) = 0, d'(0) = v0; the
 * force k d + eta d' is clamped at 0, so contact ends at the first root t* of
 * k d + eta d' (found with GSL Brent); e = -d'(t*)/v0. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include "check.h"
#include "saren/dem.h"

typedef struct osc { double g, w0, v0, k, eta; } osc;

static void solution(const osc *o, double t, double *d, double *v) {
  double g = o->g, w0 = o->w0;
  if (g < w0) {
    double w = sqrt(w0 * w0 - g * g), e = exp(-g * t);
    *d = o->v0 / w * e * sin(w * t);
    *v = o->v0 * e * (cos(w * t) - g / w * sin(w * t));
  } else {
    double W = sqrt(g * g - w0 * w0), e = exp(-g * t);
    *d = o->v0 / W * e * sinh(W * t);
    *v = o->v0 * e * (cosh(W * t) - g / W * sinh(W * t));
  }
}

static double force(double t, void *p) {
  const osc *o = p;
  double d, v;
  solution(o, t, &d, &v);
  return o->k * d + o->eta * v;
}

static void run_case(double damping, const char *label) {
  saren_world_def def = saren_default_world_def();
  def.gravity_y = 0.0;
  def.k = 10.0;
  def.mu = 0.0;
  def.mu_r = 0.0;
  def.damping = damping;
  def.dt_fraction = 1.0 / 200.0;
  saren_error err = {0};
  saren_world *w = saren_world_create(&def, 2, &err);
  const double r = 125e-6, v0 = 0.05;
  saren_world_add_grain(w, 0.0, 0.0, r, 0);
  saren_world_add_grain(w, 2.0 * r + 1e-7, 0.0, r, 0);
  saren_world_set_velocity(w, 0, v0, 0.0, 0.0);
  CHECK(saren_world_prepare(w, &err) == SAREN_OK, "%s: prepare (%s)", label, err.msg);
  saren_grains g = saren_world_grains(w);
  double m = g.m[0], k = def.k, eta = damping * sqrt(m * k), ms = 0.5 * m;
  osc o = {eta / (2.0 * ms), sqrt(k / ms), v0, k, eta};
  /* analytic end of contact */
  gsl_function F = {force, &o};
  /* bracket the FIRST sign change of the force by scanning forward */
  double w0 = o.w0, lo = 1e-6 / w0, hi = lo;
  while (force(hi, &o) > 0.0 && hi < 100.0 / w0) { lo = hi; hi += 1e-3 / w0; }
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &F, lo, hi);
  double tstar = 0.0;
  for (int it = 0; it < 200; it++) {
    gsl_root_fsolver_iterate(s);
    tstar = gsl_root_fsolver_root(s);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0, 1e-14) == GSL_SUCCESS) break;
  }
  gsl_root_fsolver_free(s);
  double d_end, v_end;
  solution(&o, tstar, &d_end, &v_end);
  double e_analytic = -v_end / v0;
  /* simulate step by step: contact time = steps in which the velocity changed */
  saren_world_stats st = saren_world_get_stats(w);
  double dt = st.dt, vrel_prev = v0;
  long in_contact = 0;
  for (long step = 0; step < 200000; step++) {
    saren_world_step(w, 1, &err);
    g = saren_world_grains(w);
    double vrel = g.vx[0] - g.vx[1];
    if (fabs(vrel - vrel_prev) > 1e-12 * v0) in_contact++;
    vrel_prev = vrel;
    if (g.x[1] - g.x[0] > 2.0 * r + 1e-6) break;
  }
  double e_sim = -(g.vx[0] - g.vx[1]) / v0;
  printf("%s: gamma/omega0 = %.3f, t* = %.6g s, e analytic %.6f, simulated %.6f, contact %ld steps of %.3g s\n", label,
         o.g / o.w0, tstar, e_analytic, e_sim, in_contact, dt);
  /* the dashpot sees the half-kick velocity, lagging by dt/2: a relative error
   * of order gamma dt in e (plus the step's resolution of the contact end) */
  double tol = fmax(o.g * dt, 0.005) * e_analytic + 1e-4;
  CHECK_NEAR(e_sim, e_analytic, tol, "restitution coefficient");
  CHECK_NEAR(in_contact * dt, tstar, 2.5 * dt, "contact duration");
  /* momentum is conserved exactly by pairwise forces */
  CHECK_NEAR(g.vx[0] + g.vx[1], v0, 1e-12 * v0, "momentum conserved");
  saren_world_destroy(w);
}

int main(void) {
  gsl_set_error_handler_off();
  run_case(0.3, "under-damped (damping 0.3)");
  run_case(1.8, "over-damped (paper: damping 1.8, smallest pair)");
  return check_done();
}
