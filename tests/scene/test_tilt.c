/* The tilt scene on a small layer (4 grains x 30 d_mean, ~150 grains, soft
 * default k = 10 N/m, dt = t_c/50):
 * - a dry layer fails, comes to rest, loses no grain; theta_c is above the
 *   rolling threshold atan(mu_r) of a single grain and below 90;
 * - the glued bed grains never move (exactly);
 * - theta_c >= theta_r (an avalanche lowers the surface) within the surface
 *   fit's noise, dry and wet;
 * - cohesion raises theta_c: wet (V = 2e-18 m^3) above dry for the same seed;
 * - the failure criterion does not fire on elastic creep: with k 100x softer
 *   (overlaps ~100x larger) a dry layer tilted to 15 deg does not fail;
 * - same seed, same bits;
 * - bad definitions are refused with a message naming the key. */
#include <string.h>

#include "check.h"
#include "saren/scene.h"

/* the free-surface line fit's slope error over ~20 bins of a rough surface (docs/tilt.md) */
#define FIT_NOISE_DEG 1.0

static saren_tilt_def small_def(double V) {
  saren_tilt_def d = saren_default_tilt_def();
  d.world.k = 10.0;
  d.world.bridge_volume = V;
  d.thickness = 4.0;
  d.length = 30.0;
  d.seed = 3;
  return d;
}

int main(void) {
  saren_error err = {0};
  saren_tilt_def d = small_def(0.0);
  saren_tilt_result dry, dry2, wet, soft;
  CHECK(saren_tilt_run(&d, &dry, &err) == SAREN_OK, "dry run: %s", err.msg);
  printf("dry: theta_c = %.2f (bed %.2f), theta_r = %.2f, %d slips, %d + %d grains, wall %.1f s\n", dry.theta_c,
         dry.theta_c_bed, dry.theta_r, dry.slips, dry.n_mobile, dry.n_bed, dry.wall_time);
  CHECK(dry.failed && dry.settled && dry.at_rest && dry.lost == 0, "dry layer failed, settled, at rest, no grain lost");
  double th_roll = atan(d.world.mu_r) * 180.0 / SAREN_PI;
  CHECK(dry.theta_c > th_roll && dry.theta_c < 90.0, "dry theta_c %.2f in (atan(mu_r) = %.2f, 90)", dry.theta_c, th_roll);
  CHECK(dry.bed_max_move == 0.0, "glued bed grains never move (dry: %g m)", dry.bed_max_move);
  CHECK(dry.theta_c >= dry.theta_r - FIT_NOISE_DEG, "dry theta_c %.2f >= theta_r %.2f", dry.theta_c, dry.theta_r);
  CHECK(dry.disp_final >= d.fail_displacement, "the failure moved the layer (%.2f d >= %.2f d)", dry.disp_final,
        d.fail_displacement);

  CHECK(saren_tilt_run(&d, &dry2, &err) == SAREN_OK, "dry rerun");
  CHECK(memcmp(&dry.theta_c, &dry2.theta_c, sizeof(double)) == 0 && memcmp(&dry.theta_r, &dry2.theta_r, sizeof(double)) == 0,
        "same seed, bit-identical theta_c and theta_r");

  saren_tilt_def dw = small_def(2e-18);
  CHECK(saren_tilt_run(&dw, &wet, &err) == SAREN_OK, "wet run: %s", err.msg);
  printf("wet: theta_c = %.2f (bed %.2f), theta_r = %.2f, %d slips, wall %.1f s\n", wet.theta_c, wet.theta_c_bed,
         wet.theta_r, wet.slips, wet.wall_time);
  CHECK(wet.failed && wet.lost == 0, "wet layer failed below 90 deg without losing grains");
  CHECK(wet.theta_c > dry.theta_c, "cohesion raises theta_c: wet %.2f > dry %.2f (same seed)", wet.theta_c, dry.theta_c);
  CHECK(wet.bed_max_move == 0.0, "glued bed grains never move (wet: %g m)", wet.bed_max_move);
  CHECK(!isfinite(wet.theta_r) || wet.theta_c >= wet.theta_r - FIT_NOISE_DEG, "wet theta_c %.2f >= theta_r %.2f",
        wet.theta_c, wet.theta_r);

  saren_tilt_def ds = small_def(0.0);
  ds.world.k = 0.1;
  ds.tilt_max = 15.0;
  CHECK(saren_tilt_run(&ds, &soft, &err) == SAREN_OK, "soft run: %s", err.msg);
  CHECK(!soft.failed && soft.theta_c == 15.0, "k = 0.1 N/m, tilted to 15 deg: no failure reported (%d slips)", soft.slips);
  CHECK(soft.max_overlap > 10.0 * dry.max_overlap, "... and the spring was really softer (overlap %.3g vs %.3g m)",
        soft.max_overlap, dry.max_overlap);

  /* refusals */
  struct { const char *key; saren_tilt_def d; } bad[6];
  for (int k = 0; k < 6; k++) bad[k].d = small_def(0.0);
  bad[0].key = "tilt.length"; bad[0].d.length = 5.0;
  bad[1].key = "tilt.max"; bad[1].d.tilt_start = 20.0; bad[1].d.tilt_max = 10.0;
  bad[2].key = "bridge.volume"; bad[2].d.world.bridge_volume = 1e-12;
  bad[3].key = "bridge.volume"; bad[3].d.world.bridge_volume = -1e-18;
  bad[4].key = "tilt.rate"; bad[4].d.tilt_rate = NAN;
  bad[5].key = "tilt.thickness"; bad[5].d.thickness = 0.5;
  for (int k = 0; k < 6; k++) {
    saren_error e = {0};
    saren_status s = saren_tilt_check(&bad[k].d, &e);
    CHECK(s != SAREN_OK && strstr(e.msg, bad[k].key), "refused, names '%s': %s", bad[k].key, e.msg);
  }
  saren_tilt_result_free(&dry); saren_tilt_result_free(&dry2); saren_tilt_result_free(&wet); saren_tilt_result_free(&soft);
  return check_done();
}
