/* Heat conduction of the column against closed forms:
 *  - steady state with a fixed skin temperature and a bottom flux G: the linear profile T = T_s + G z / k;
 *  - a sinusoidal skin temperature of period P: amplitude A e^(-z/δ), lag z/δ, δ = sqrt(κ P / π).
 * The second is checked at layer centres between 0.2 δ and 3 δ; the stated error (3 % in amplitude
 * ratio, 0.05 rad in phase) is that of the default geometric grid (32 layers, 1 mm to 1 m). */
#include "check.h"
#include "climate_fixture.h"

int main(void) {
  saren_error err = {0};
  saren_climate_def d = saren_default_climate_def();
  d.rtol = 1e-6;
  d.atol = 1e-8;
  d.t_init = 200;
  d.max_step = 0;
  /* steady linear profile: the bound (1e-4 of the 0.5 K difference) is below rtol T at
   * rtol 1e-6, so this part runs at rtol 1e-8 */
  {
    d.rtol = 1e-8;
    col_params p = fix_params(COL_HEAT_SURFACE_T, COL_VAPOUR_CLOSED);
    fix_forcing f = fix_default_forcing();
    f.t_surf_mean = 200;
    f.t_surf_amp = 0;
    f.rh_const = 0.01;
    d.geothermal_flux = 0.03; /* W m^-2 upward */
    saren_climate *c = saren_climate_create_custom(&p, &d, fix_force, &f, &err);
    CHECK(c != NULL, "column created (%s)", err.msg);
    double kappa = p.conductivity / p.heat_capacity;
    double tau = d.depth * d.depth / kappa;
    CHECK(saren_climate_advance(c, 8 * tau, &err) == SAREN_OK, "integrated 8 diffusion times (%s)", err.msg);
    double worst = 0;
    for (int j = 0; j < saren_climate_layers(c); j++) {
      double z = saren_climate_layer_depth(c, j);
      double Tex = 200 + d.geothermal_flux * z / p.conductivity;
      double T = saren_climate_temperature_at_depth(c, z);
      if (fabs(T - Tex) > worst) worst = fabs(T - Tex);
    }
    double dT = d.geothermal_flux * d.depth / p.conductivity;
    CHECK(worst < 1e-4 * dT, "steady profile linear: max error %.3g K of a %.3g K difference", worst, dT);
    saren_climate_destroy(c);
  }
  /* periodic skin temperature */
  {
    d.rtol = 1e-6;
    d.geothermal_flux = 0;
    col_params p = fix_params(COL_HEAT_SURFACE_T, COL_VAPOUR_CLOSED);
    fix_forcing f = fix_default_forcing();
    f.t_surf_mean = 200;
    f.t_surf_amp = 40;
    d.t_init = 200;
    double P = f.period;
    saren_climate *c = saren_climate_create_custom(&p, &d, fix_force, &f, &err);
    CHECK(c != NULL, "column created (%s)", err.msg);
    CHECK(saren_climate_advance(c, 6 * P, &err) == SAREN_OK, "6 periods of spin-up (%s)", err.msg);
    int N = saren_climate_layers(c), M = 96;
    double sa[64] = {0}, ca[64] = {0}, T[64];
    for (int m = 1; m <= M; m++) {
      double t = 6 * P + P * m / M;
      if (saren_climate_advance(c, t, &err) != SAREN_OK) break;
      saren_climate_profiles(c, T, NULL, NULL, NULL);
      for (int j = 0; j < N; j++) {
        sa[j] += (T[j] - 200) * sin(2 * M_PI * t / P) * 2.0 / M;
        ca[j] += (T[j] - 200) * cos(2 * M_PI * t / P) * 2.0 / M;
      }
    }
    double kappa = p.conductivity / p.heat_capacity;
    double delta = sqrt(kappa * P / M_PI);
    double ea = 0, ep = 0;
    int nchk = 0;
    for (int j = 0; j < N; j++) {
      double z = saren_climate_layer_depth(c, j);
      if (z < 0.2 * delta || z > 3 * delta) continue;
      double amp = sqrt(sa[j] * sa[j] + ca[j] * ca[j]);
      double lag = -atan2(ca[j], sa[j]); /* T = A sin(ωt − lag) */
      double ra = amp / (40 * exp(-z / delta));
      if (fabs(ra - 1) > ea) ea = fabs(ra - 1);
      double dl = fabs(lag - z / delta);
      if (dl > ep) ep = dl;
      nchk++;
    }
    printf("delta = %.4f m, %d layers checked\n", delta, nchk);
    CHECK(nchk >= 5, "at least 5 layers between 0.2 and 3 skin depths (%d)", nchk);
    CHECK(ea < 0.03, "amplitude ratio A(z)/(A0 e^(-z/delta)) within 3 %% (worst %.3g)", ea);
    CHECK(ep < 0.05, "phase lag z/delta within 0.05 rad (worst %.3g)", ep);
    saren_climate_destroy(c);
  }
  return check_done();
}
