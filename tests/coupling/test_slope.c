/* Table-mode slope model and calibration table: interpolation, file round
 * trip, inverse; settling, conservation, repose after avalanches, trigger at
 * θc, the analytic wedge, tracks and cover. The table here is synthetic (made
 * by this test), not a calibration. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "saren/ncout.h"
#include "saren/slope.h"

#define DEG (3.14159265358979323846 / 180.0)

static double max_sand_slope_deg(const saren_slope *s) { return saren_slope_steepest(s, NULL); }

/* steepest sand slope among the interfaces the last flow touched (flux scratch) */
static double max_moved_slope_deg(const saren_slope *s) {
  double m = -90;
  for (int i = 0; i + 1 < s->n; i++) {
    double d = s->zb[i] + s->h[i] - s->zb[i + 1] - s->h[i + 1];
    int hi = d >= 0 ? i : i + 1;
    if ((s->flux[i] > 0 || s->flux[i + 1] > 0) && s->h[hi] > SAREN_SLOPE_HEPS) m = fmax(m, atan(fabs(d) / s->dx) / DEG);
  }
  return m;
}

int main(void) {
  saren_error err = {0};
  /* ---- calibration table ---- */
  const double v[] = {0, 1e-19, 1e-18, 1e-17};
  const double tc[] = {34, 40, 44, 46}, tr[] = {30, 36, 40, 42}, sd[] = {1, 1.5, 2, 2};
  saren_calib cal;
  CHECK(saren_calib_init(&cal, 4, v, tc, tr, sd, sd, &err) == SAREN_OK, "synthetic table builds (%s)", err.msg);
  CHECK_NEAR(saren_calib_theta_r(&cal, 1e-18), 40.0, 1e-12, "theta_r at a node");
  CHECK_NEAR(saren_calib_theta_r(&cal, 0.0), 30.0, 1e-12, "theta_r at V = 0");
  CHECK_NEAR(saren_calib_theta_r(&cal, 5e-20), 33.0, 1e-9, "linear in V below the smallest nonzero V (30 + 6/2)");
  CHECK_NEAR(saren_calib_theta_c(&cal, 1e-15), 46.0, 1e-12, "held constant above the largest V");
  double mid = saren_calib_theta_c(&cal, sqrt(1e-19 * 1e-18));
  CHECK(mid > 40 && mid < 44, "monotone between nodes in log V (geometric midpoint %.4f in (40, 44))", mid);
  double vs;
  CHECK(saren_calib_theta_c_falls_to(&cal, 42.0, 1e-17, &vs) && fabs(saren_calib_theta_c(&cal, vs) - 42.0) < 1e-6,
        "inverse: theta_c(V*) = 42 at V* = %.6g", vs);
  CHECK(vs > 1e-19 && vs < 1e-18, "V* lies between the bracketing nodes");
  CHECK(saren_calib_theta_c_falls_to(&cal, 36.0, 1e-17, &vs) && fabs(saren_calib_theta_c(&cal, vs) - 36.0) < 1e-6,
        "inverse in the linear part: theta_c(V*) = 36 at V* = %.6g (expected %.6g)", vs, 1e-19 * 2.0 / 6.0);
  CHECK(!saren_calib_theta_c_falls_to(&cal, 30.0, 1e-17, &vs), "no V with theta_c <= 30 (table minimum 34)");
  const double bad_tr[] = {30, 41, 40, 42};
  saren_calib badc;
  CHECK(saren_calib_init(&badc, 4, v, tc, bad_tr, NULL, NULL, &err) == SAREN_EINVAL && strstr(err.msg, "theta_r"),
        "theta_r > theta_c refused: %s", err.msg);

  const char *path = "test_coupling_calib_tmp.nc";
  CHECK(saren_calib_write(&cal, path, "synthetic test table, not a calibration", &err) == SAREN_OK, "write table (%s)", err.msg);
  saren_calib rd;
  CHECK(saren_calib_read(&rd, path, &err) == SAREN_OK, "read table back (%s)", err.msg);
  int same = rd.n == 4;
  for (int i = 0; same && i < 4; i++)
    same = rd.v[i] == v[i] && rd.theta_c[i] == tc[i] && rd.theta_r[i] == tr[i] && rd.theta_r_sd[i] == sd[i];
  CHECK(same, "round trip keeps volume, theta_c, theta_r and spread exactly");
  CHECK_NEAR(saren_calib_theta_c(&rd, 3e-18), saren_calib_theta_c(&cal, 3e-18), 1e-12, "read table interpolates the same");
  saren_calib_free(&rd);
  remove(path);
  CHECK(saren_calib_read(&rd, "no/such/table.nc", &err) == SAREN_EIO && strstr(err.msg, "no/such/table.nc"),
        "missing table: %s", err.msg);

  /* a table in the layout of saren calibrate: *_sd spread, a volume without
   * valid runs (NaN fill) that the reader drops */
  {
    char *argv[] = {"test_slope"};
    saren_nc *nc = saren_nc_create(path, "calibrate-layout test table (synthetic)", 1, argv, NULL, &err);
    const char *dv[] = {"volume"};
    const double v5[] = {0, 1e-19, 3e-19, 1e-18, 1e-17}, c5[] = {34, 40, NAN, 44, 46}, r5[] = {30, 36, NAN, 40, 42};
    const double s5[] = {1, 2, NAN, 3, 4};
    int w = nc && !saren_nc_def_dim(nc, "volume", 5) && !saren_nc_def_var(nc, "volume", 'd', 1, dv, "m3", "V", NULL) &&
            !saren_nc_def_var(nc, "theta_c", 'd', 1, dv, "degree", "c", NULL) && !saren_nc_def_fill(nc, "theta_c", NAN) &&
            !saren_nc_def_var(nc, "theta_r", 'd', 1, dv, "degree", "r", NULL) && !saren_nc_def_fill(nc, "theta_r", NAN) &&
            !saren_nc_def_var(nc, "theta_c_sd", 'd', 1, dv, "degree", "c sd", NULL) &&
            !saren_nc_def_var(nc, "theta_r_sd", 'd', 1, dv, "degree", "r sd", NULL) && !saren_nc_enddef(nc) &&
            !saren_nc_put_double(nc, "volume", v5) && !saren_nc_put_double(nc, "theta_c", c5) &&
            !saren_nc_put_double(nc, "theta_r", r5) && !saren_nc_put_double(nc, "theta_c_sd", s5) &&
            !saren_nc_put_double(nc, "theta_r_sd", s5) && !saren_nc_close(nc, 1, &err);
    CHECK(w, "calibrate-layout table written (%s)", err.msg);
    CHECK(saren_calib_read(&rd, path, &err) == SAREN_OK && rd.n == 4 && rd.dropped == 1 && rd.v[2] == 1e-18 &&
              rd.theta_r_sd[3] == 4,
          "reader drops the NaN volume (n %d, dropped %d) and reads the *_sd spread", rd.n, rd.dropped);
    CHECK_NEAR(saren_calib_theta_c(&rd, 1e-18), 44, 1e-12, "calibrate-layout table interpolates at a node");
    saren_calib_free(&rd);
    remove(path);
  }

  /* ---- slope on the default RSL profile ---- */
  saren_slope_def def;
  saren_slope_def_default(&def);
  saren_slope s;
  CHECK(saren_slope_create(&s, &def, &err) == SAREN_OK && s.n == 300, "default slope: %d cells", s.n);
  double vol0 = saren_slope_volume(&s);
  saren_flow fl;
  /* settle the wet sand at theta_r(wet) = 40 */
  CHECK(saren_slope_relax(&s, 44, 40, 1, 0.0, &fl, &err) == SAREN_OK, "settle (%s)", err.msg);
  CHECK_REL(saren_slope_volume(&s), vol0, 1e-12, "settling conserves sand volume");
  CHECK(max_sand_slope_deg(&s) <= 40 + 1e-5, "after settling no sand slope steeper than theta_r: %.8f deg",
        max_sand_slope_deg(&s));
  int tracks = 0;
  for (int i = 0; i < s.n; i++) tracks += !isnan(s.track_t[i]);
  CHECK(tracks == 0, "settling marks no tracks (%d)", tracks);

  /* V constant: repeated relaxation at the same angles does nothing */
  double *h_before = malloc((size_t)s.n * sizeof *h_before);
  memcpy(h_before, s.h, (size_t)s.n * sizeof *h_before);
  int idle = 1;
  for (int k = 0; k < 10; k++) {
    saren_slope_relax(&s, 44, 40, 0, 100.0 * k, &fl, &err);
    idle &= fl.volume == 0.0;
  }
  CHECK(idle && memcmp(h_before, s.h, (size_t)s.n * sizeof *h_before) == 0,
        "V constant: 10 relaxations move nothing, thickness bit-identical");

  /* 90 deg (calibrate: did not fail / did not flow): nothing moves */
  saren_slope_relax(&s, 90, 90, 1, 0.5, &fl, &err);
  CHECK(fl.volume == 0.0 && memcmp(h_before, s.h, (size_t)s.n * sizeof *h_before) == 0, "theta = 90 deg: nothing moves (%s)", err.msg);

  /* trigger only when theta_c reaches the steepest slope */
  double smax = max_sand_slope_deg(&s);
  saren_slope_relax(&s, smax + 0.01, 34, 0, 1.0, &fl, &err);
  CHECK(fl.volume == 0.0, "theta_c = steepest + 0.01 deg (%.4f): no flow", smax + 0.01);
  saren_slope_relax(&s, smax - 0.01, 34, 0, 2.0, &fl, &err);
  CHECK(fl.volume > 0.0 && fl.mass > 0.0, "theta_c = steepest - 0.01 deg: flow of %.4g m^3/m (%.4g kg/m)", fl.volume, fl.mass);
  CHECK_REL(saren_slope_volume(&s), vol0, 1e-12, "the avalanche conserves sand volume");
  CHECK(max_sand_slope_deg(&s) <= 34 + 1e-5 || fl.volume == 0,
        "after the avalanche no cell in motion is steeper than theta_r = 34: steepest %.8f deg", max_sand_slope_deg(&s));
  CHECK(fl.i_top >= 0 && fl.i_runout >= fl.i_top && fl.x_runout > fl.x_top, "runout %.1f m below the top %.1f m",
        fl.x_runout, fl.x_top);
  double len = saren_slope_rsl_length(&s, 2.0, 0);
  CHECK(len > 0 && fabs(len - (fl.i_runout - fl.i_top + 1) * s.dx) <= s.dx * (fl.i_runout - fl.i_top + 1),
        "RSL length %.1f m after the flow", len);
  /* a second, drier avalanche runs out further or equal */
  double first_runout = fl.x_runout;
  saren_slope_relax(&s, 31, 30, 0, 3.0, &fl, &err);
  CHECK(fl.volume > 0 && fl.x_runout >= first_runout, "drier flow (theta_r 30) runs out to %.1f m >= %.1f m", fl.x_runout,
        first_runout);
  CHECK(max_sand_slope_deg(&s) <= 34 + 1e-5, "slopes below the earlier theta_r stay (steepest %.6f)", max_sand_slope_deg(&s));
  CHECK_REL(saren_slope_volume(&s), vol0, 1e-12, "second avalanche conserves sand volume");
  CHECK(max_moved_slope_deg(&s) <= 30 + 1e-5, "no interface the flow touched is steeper than theta_r = 30: %.8f deg",
        max_moved_slope_deg(&s));

  /* deposition and cover: half of h_cover keeps the track, the full h_cover erases it */
  len = saren_slope_rsl_length(&s, 3.0, 0);
  double dep = saren_slope_deposit(&s, 0.5 * s.h_cover, 40);
  CHECK(dep > 0 && saren_slope_rsl_length(&s, 3.0, 0) == len, "half the cover: track length unchanged (%.1f m)", len);
  saren_slope_deposit(&s, 0.5 * s.h_cover, 40);
  CHECK(saren_slope_rsl_length(&s, 3.0, 0) == 0.0, "h_cover of deposit: covered tracks no longer count (length %.1f m)",
        saren_slope_rsl_length(&s, 3.0, 0));
  /* deposition only below theta_max: the 60 deg cliff cell gains nothing */
  double h_cliff = s.h[2];
  saren_slope_deposit(&s, 1e-3, 40);
  CHECK(s.h[2] == h_cliff, "no deposit on the cliff (slope > theta_r wet): h %.3g m", s.h[2]);
  CHECK(fabs(s.h[s.n - 1] - h_before[s.n - 1]) > 0, "deposit on the apron");
  free(h_before);
  saren_slope_free(&s);

  /* ---- analytic wedge: a block of sand on a flat floor against the upper wall ---- */
  saren_slope_def w = def;
  w.profile_x.n = w.profile_z.n = 2;
  w.profile_x.v[0] = 0; w.profile_x.v[1] = 400;
  w.profile_z.v[0] = 0; w.profile_z.v[1] = 0;
  w.dx = 0.5;
  w.h0 = 0;
  saren_slope b;
  saren_slope_create(&b, &w, &err);
  const double H = 10.0, theta = 32.0;
  const int m = 40; /* block over the first 20 m */
  for (int i = 0; i < m; i++) b.h[i] = H;
  double vb = saren_slope_volume(&b);
  CHECK(saren_slope_relax(&b, 33, theta, 0, 0.0, &fl, &err) == SAREN_OK, "block collapses (%s)", err.msg);
  CHECK_REL(saren_slope_volume(&b), vb, 1e-12, "block: volume conserved");
  /* Sand only moves downhill, so the block keeps its height H at the wall: a
   * flat top to a, then a slope tan θ to the front a + H / tan θ, with
   * H a + H^2 / (2 tan θ) = H m dx (volume). */
  double a = m * w.dx - H / (2 * tan(theta * DEG)), L = a + H / tan(theta * DEG);
  int front = -1;
  for (int i = 0; i < b.n; i++) if (b.h[i] > 1e-6) front = i;
  double xf = b.x[front] + 0.5 * w.dx;
  CHECK_NEAR(xf, L, 2 * w.dx, "trapezoid front at the analytic a + H / tan(theta_r)");
  CHECK_NEAR(b.h[0], H, 1e-9, "height at the wall stays H");
  int ia = (int)(a / w.dx) - 2;
  CHECK_NEAR(b.h[ia], H, 1e-3, "flat top up to a");
  int ic = (int)((a + 0.5 * (L - a)) / w.dx);
  CHECK_NEAR(b.h[ic], H - (b.x[ic] - a) * tan(theta * DEG), 2 * w.dx * tan(theta * DEG), "slope section on the analytic line");
  CHECK_NEAR(max_sand_slope_deg(&b), theta, 1e-4, "wedge surface at theta_r");
  printf("wedge: %ld transfers\n", fl.transfers);

  /* hysteresis: two separate piles on the flat floor, A at 40 deg and B at
   * 36 deg; theta_c = 38, theta_r = 34: A flows to 34, B is not reached and
   * stays at 36 (steeper than theta_r, below theta_c) */
  memset(b.h, 0, (size_t)b.n * sizeof *b.h);
  for (int i = 0; i < 40; i++) b.h[100 + i] = fmax(0, (40 - i) * w.dx * tan(40 * DEG));
  for (int i = 0; i < 40; i++) b.h[500 + i] = fmax(0, (40 - i) * w.dx * tan(36 * DEG));
  for (int i = 60; i < 100; i++) b.h[i] = b.h[199 - i]; /* A symmetric: rising side */
  for (int i = 460; i < 500; i++) b.h[i] = b.h[999 - i];
  double vol_ab = saren_slope_volume(&b);
  saren_slope_relax(&b, 38, 34, 0, 0.0, &fl, &err);
  double sa = -90, sb = -90;
  for (int i = 50; i < 300; i++)
    if (b.h[i] > 0 || b.h[i + 1] > 0) sa = fmax(sa, atan(fabs(b.h[i] - b.h[i + 1]) / w.dx) / DEG);
  for (int i = 450; i < 700; i++)
    if (b.h[i] > 0 || b.h[i + 1] > 0) sb = fmax(sb, atan(fabs(b.h[i] - b.h[i + 1]) / w.dx) / DEG);
  CHECK(fl.volume > 0 && fabs(sa - 34) < 1e-5, "pile A (40 > theta_c 38) flowed to theta_r on both flanks: %.6f deg", sa);
  CHECK(fabs(sb - 36) < 1e-9, "pile B (36 < theta_c) untouched at %.6f deg although steeper than theta_r 34", sb);
  CHECK(fl.i_top >= 50 && fl.i_runout < 300, "the flow stays within pile A's reach (cells %d..%d)", fl.i_top, fl.i_runout);
  int left = -1;
  for (int i = 0; i < 300; i++) if (b.h[i] > 1e-9) { left = i; break; }
  CHECK(left < 60, "pile A also spread back upslope (first sand at cell %d, was 60)", left);
  CHECK_REL(saren_slope_volume(&b), vol_ab, 1e-12, "two piles: volume conserved");
  saren_slope_free(&b);
  saren_calib_free(&cal);
  return check_done();
}
