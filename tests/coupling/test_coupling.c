/* Event coupling against prescribed V(t) with known crossing times; no events
 * with V constant; wet redeposition only while humid; covered tracks leave the
 * RSL length. Synthetic table made here (not a calibration). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "saren/coupling.h"
#include "saren/orbit.h"

#define SOL SAREN_MARS_SOL_S

typedef struct vpar {
  double v0, tau, T, t1, t2;
} vpar;

static double v_const(double t, void *c) { (void)t; return ((vpar *)c)->v0; }
static double v_exp(double t, void *c) { vpar *p = c; return p->v0 * exp(-t / p->tau); }
static double v_lin(double t, void *c) { vpar *p = c; return p->v0 * fmax(0.0, 1.0 - t / p->T); }
static double humid_window(double t, void *c) { vpar *p = c; return t >= p->t1 && t < p->t2; }
static double ls_lin(double t, void *c) { (void)c; return 180.0 + 360.0 * t / SAREN_MARS_YEAR_S; }

static void flat_def(saren_slope_def *d, double len) {
  saren_slope_def_default(d);
  d->profile_x.n = d->profile_z.n = 2;
  d->profile_x.v[0] = 0; d->profile_x.v[1] = len;
  d->profile_z.v[0] = 0; d->profile_z.v[1] = 0;
}

int main(void) {
  saren_error err = {0};
  const double v[] = {0, 1e-19, 1e-18, 1e-17};
  const double tc[] = {34, 40, 44, 46}, tr[] = {30, 36, 40, 42};
  saren_calib cal;
  saren_calib_init(&cal, 4, v, tc, tr, NULL, NULL, &err);
  saren_season_def sd;
  saren_season_def_default(&sd);
  saren_vsource src;
  saren_season_out out;
  saren_slope s;
  saren_slope_def def;

  /* 1. V constant: no events, no flows; only the regular records */
  vpar pc = {1e-17, 0, 0, 0, 0};
  saren_slope_def_default(&def);
  saren_slope_create(&s, &def, &err);
  saren_vsource_func(&src, v_const, ls_lin, NULL, &pc, 0, 100 * SOL, SOL / 4, 1.0, &err);
  CHECK(saren_season_run(&sd, &src, &cal, &s, &out, NULL, NULL, &err) == SAREN_OK, "constant V runs (%s)", err.msg);
  CHECK(out.nevents == 0 && out.nflow == 0, "V constant: %ld events, %d flows", out.nevents, out.nflow);
  CHECK(out.nrec == 101, "V constant: 1 + 100 sol records (%d)", out.nrec);
  int unchanged = 1;
  for (int r = 1; r < out.nrec; r++)
    unchanged &= memcmp(out.thickness, out.thickness + (size_t)r * s.n, (size_t)s.n * sizeof(double)) == 0;
  CHECK(unchanged, "V constant: thickness identical in every record after the initial settling");
  saren_season_out_free(&out);
  saren_vsource_free(&src);
  saren_slope_free(&s);

  /* 2. exponential drying, fraction events off (v_frac 10): the only events are
   * θc(V) reaching the steepest slope; the first at the analytic crossing */
  vpar pe = {1e-17, 50 * SOL, 0, 0, 0};
  saren_slope_create(&s, &def, &err);
  saren_vsource_func(&src, v_exp, ls_lin, NULL, &pe, 0, 400 * SOL, SOL / 4, 1.0, &err);
  saren_season_def sd2 = sd;
  sd2.v_frac = 10.0;
  CHECK(saren_season_run(&sd2, &src, &cal, &s, &out, NULL, NULL, &err) == SAREN_OK, "exp drying runs (%s)", err.msg);
  /* settled at θr(V0) = 42: θc falls to 42 at V* with θc(V*) = 42 */
  double vstar;
  saren_calib_theta_c_falls_to(&cal, out.rec[0].steepest, 1e-17, &vstar);
  double tstar = pe.tau * log(pe.v0 / vstar);
  CHECK(out.nflow >= 2, "exp drying: %d flows, %ld events (%ld θc events)", out.nflow, out.nevents, out.ntheta_events);
  CHECK(out.nflow > 0 && fabs(out.flow[0].t - tstar) < 5.0, "first flow at the analytic crossing t* = %.1f s (got %.1f s)",
        tstar, out.nflow ? out.flow[0].t : NAN);
  CHECK(out.ntheta_events == out.nevents && out.nevents >= out.nflow,
        "every event is a θc crossing when fraction events are off (%ld of %ld)", out.ntheta_events, out.nevents);
  int before = 0;
  for (int r = 0; r < out.nrec; r++) before += out.rec[r].t < tstar - 5.0 && out.rec[r].event;
  CHECK(before == 0, "no event before t* (%d)", before);
  /* at every flow, θc(V) had fallen to the steepest slope (within 1e-5 deg) */
  int ok = 1;
  for (int r = 1; r < out.nrec; r++)
    if (out.rec[r].event) ok &= out.rec[r].theta_c <= out.rec[r - 1].steepest + 1e-5;
  CHECK(ok, "each event: θc(V) at or below the steepest slope before it");
  double mono = 1;
  for (int k = 1; k < out.nflow; k++) mono = mono && out.flow[k].t > out.flow[k - 1].t;
  CHECK(mono, "flows in time order");
  saren_season_out_free(&out);
  saren_vsource_free(&src);
  saren_slope_free(&s);

  /* 3. fraction events on a flat slope (no θc events): V = V0 (1 - t/T), v_frac
   * 0.1: events at V0 0.9^k, i.e. t_k = T (1 - 0.9^k) */
  vpar pl = {1e-17, 0, 200 * SOL, 0, 0};
  flat_def(&def, 100);
  saren_slope_create(&s, &def, &err);
  saren_vsource_func(&src, v_lin, ls_lin, NULL, &pl, 0, 100 * SOL, SOL / 4, 1e-3, &err);
  saren_season_def sd3 = sd;
  sd3.v_frac = 0.1;
  sd3.v_abs = 0;
  CHECK(saren_season_run(&sd3, &src, &cal, &s, &out, NULL, NULL, &err) == SAREN_OK, "linear drying runs (%s)", err.msg);
  /* by t = T/2, V = V0/2: k up to floor(ln 0.5 / ln 0.9) = 6 events */
  CHECK(out.nevents == 6 && out.ntheta_events == 0, "flat slope, V to V0/2: %ld fraction events (expected 6), %ld θc events",
        out.nevents, out.ntheta_events);
  int k = 1;
  double worst = 0;
  for (int r = 0; r < out.nrec; r++) {
    if (!out.rec[r].event) continue;
    double tk = pl.T * (1 - pow(0.9, k));
    worst = fmax(worst, fabs(out.rec[r].t - tk));
    k++;
  }
  CHECK(worst < 0.01, "fraction events at t_k = T (1 - 0.9^k): worst error %.3g s", worst);
  saren_season_out_free(&out);
  saren_vsource_free(&src);
  saren_slope_free(&s);

  /* 4. redeposition only while humid: flat 100 m slope, humid from sol 20 to 50 */
  vpar ph = {1e-17, 0, 0, 20 * SOL, 50 * SOL};
  saren_slope_create(&s, &def, &err);
  double vol0 = saren_slope_volume(&s);
  saren_vsource_func(&src, v_const, ls_lin, humid_window, &ph, 0, 80 * SOL, SOL / 8, 1.0, &err);
  saren_season_def sd4 = sd;
  sd4.q_dep = 1e-9; /* m/s: a test rate */
  CHECK(saren_season_run(&sd4, &src, &cal, &s, &out, NULL, NULL, &err) == SAREN_OK, "humid window runs (%s)", err.msg);
  double expect = sd4.q_dep * (ph.t2 - ph.t1) * 100.0;
  CHECK_REL(out.deposited, expect, 1e-9, "deposit = q_dep x humid time x length");
  CHECK_REL(saren_slope_volume(&s) - vol0, expect, 1e-9, "sand volume grew by the deposit");
  int dry_ok = 1;
  for (int r = 0; r < out.nrec; r++) {
    double dh = out.thickness[(size_t)r * s.n + 50] - out.thickness[50];
    if (out.rec[r].t <= ph.t1 + 1) dry_ok &= dh == 0.0;
    if (out.rec[r].t >= ph.t2) dry_ok &= fabs(dh - sd4.q_dep * (ph.t2 - ph.t1)) < 1e-15;
  }
  CHECK(dry_ok, "no deposit before the humid window, none after it");
  saren_season_out_free(&out);
  saren_vsource_free(&src);
  saren_vsource_func(&src, v_const, ls_lin, NULL, &ph, 0, 80 * SOL, SOL / 8, 1.0, &err);
  saren_season_run(&sd4, &src, &cal, &s, &out, NULL, NULL, &err);
  CHECK(out.deposited == 0.0, "never humid: no deposit (%g)", out.deposited);
  saren_season_out_free(&out);
  saren_vsource_free(&src);
  saren_slope_free(&s);

  /* 5. drying then a humid spell: tracks form, then are covered; the RSL length
   * returns to 0 once h_cover has been deposited */
  vpar pf = {1e-17, 30 * SOL, 0, 300 * SOL, 500 * SOL};
  saren_slope_def_default(&def);
  saren_slope_create(&s, &def, &err);
  saren_vsource_func(&src, v_exp, ls_lin, humid_window, &pf, 0, 500 * SOL, SOL / 4, 1.0, &err);
  saren_season_def sd5 = sd;
  sd5.q_dep = def.h_cover / (50 * SOL); /* h_cover in 50 sols */
  CHECK(saren_season_run(&sd5, &src, &cal, &s, &out, NULL, NULL, &err) == SAREN_OK, "dry then humid runs (%s)", err.msg);
  double lmax = 0, l_at_humid = 0, l_end = out.rec[out.nrec - 1].rsl_length, t_zero = NAN;
  for (int r = 0; r < out.nrec; r++) {
    lmax = fmax(lmax, out.rec[r].rsl_length);
    if (out.rec[r].t <= pf.t1) l_at_humid = out.rec[r].rsl_length;
    if (out.rec[r].t > pf.t1 && isnan(t_zero) && out.rec[r].rsl_length == 0) t_zero = out.rec[r].t;
  }
  CHECK(lmax > 0 && l_at_humid > 0, "tracks before the humid spell: max %.1f m, %.1f m at its start", lmax, l_at_humid);
  CHECK(l_end == 0.0, "after the humid spell the covered tracks no longer count (length %.1f m)", l_end);
  CHECK(fabs(t_zero - (pf.t1 + 50 * SOL)) <= SOL + 1, "length drops to 0 when h_cover is reached: %.2f sols after onset of humidity (50)",
        (t_zero - pf.t1) / SOL);
  saren_season_out_free(&out);
  saren_vsource_free(&src);
  saren_slope_free(&s);
  saren_calib_free(&cal);
  return check_done();
}
