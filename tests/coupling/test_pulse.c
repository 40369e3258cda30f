/* Pulse detector on synthetic length series (steps, ramps, noise, wrap at
 * Ls 360), Ls differences, and season metrics. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "saren/coupling.h"

#define N 2000

/* deterministic uniform noise in [-1, 1] (LCG), so the test is reproducible */
static double noise(unsigned *s) {
  *s = *s * 1664525u + 1013904223u;
  return 2.0 * ((*s >> 8) / 16777216.0) - 1.0;
}

int main(void) {
  static double ls[N], len[N];
  saren_pulse p[16];
  saren_pulse_def d = {5.0, 10.0, 0.0};

  /* Ls wrap and differences */
  CHECK_NEAR(saren_ls_diff(10, 350), 20, 1e-12, "diff 10 - 350 = +20 across the wrap");
  CHECK_NEAR(saren_ls_diff(350, 10), -20, 1e-12, "diff 350 - 10 = -20");
  CHECK_NEAR(saren_ls_diff(180, 0), 180, 1e-12, "diff 180 - 0 = 180 (in (-180, 180])");
  CHECK_NEAR(saren_ls_diff(0, 180), 180, 1e-12, "diff 0 - 180 = 180, not -180");
  CHECK_NEAR(saren_ls_diff(245, 245), 0, 1e-12, "diff of equal Ls");
  CHECK(isnan(saren_ls_diff(NAN, 3)), "diff with NaN is NaN");

  /* three steps of 20, 15, 30 m at Ls 250, 275, 300 on Ls 180..360 (0.09 deg spacing) */
  const double st_ls[3] = {250, 275, 300}, st_h[3] = {20, 15, 30};
  for (int i = 0; i < N; i++) {
    ls[i] = 180.0 + 180.0 * i / N;
    len[i] = 0;
    for (int k = 0; k < 3; k++) if (ls[i] >= st_ls[k]) len[i] += st_h[k];
  }
  int np = saren_pulses_detect(&d, ls, len, N, p, 16);
  CHECK(np == 3, "three steps: %d pulses", np);
  for (int k = 0; k < 3 && k < np; k++) {
    CHECK_NEAR(p[k].ls, st_ls[k], 0.1, "step pulse Ls");
    CHECK_NEAR(p[k].rise, st_h[k], 1e-9, "step pulse rise");
  }
  /* a step smaller than min_step is not a pulse */
  for (int i = 0; i < N; i++) len[i] = ls[i] >= 250 ? 4.0 : 0.0;
  CHECK(saren_pulses_detect(&d, ls, len, N, p, 16) == 0, "a 4 m step (min 5 m) is not a pulse");

  /* slow ramp: 0.3 m/deg -> 3 m per 10 deg window < 5 m: no pulse, over 180 deg */
  for (int i = 0; i < N; i++) len[i] = 0.3 * (ls[i] - 180.0);
  CHECK(saren_pulses_detect(&d, ls, len, N, p, 16) == 0, "slow ramp (3 m per window, 54 m in all): no pulse");
  /* ramp plus two steps: the steps are found, at the right Ls */
  for (int i = 0; i < N; i++) len[i] = 0.3 * (ls[i] - 180.0) + (ls[i] >= 220 ? 10 : 0) + (ls[i] >= 320 ? 12 : 0);
  np = saren_pulses_detect(&d, ls, len, N, p, 16);
  CHECK(np == 2 && fabs(p[0].ls - 220) < 0.5 && fabs(p[1].ls - 320) < 0.5, "ramp + steps: %d pulses at %.2f, %.2f", np,
        np > 0 ? p[0].ls : NAN, np > 1 ? p[1].ls : NAN);
  /* fast ramp 2 m/deg from 250 to 270: one episode, rise 40 m, Ls at half rise 260 */
  for (int i = 0; i < N; i++) len[i] = ls[i] < 250 ? 0 : ls[i] < 270 ? 2.0 * (ls[i] - 250) : 40;
  np = saren_pulses_detect(&d, ls, len, N, p, 16);
  CHECK(np == 1 && fabs(p[0].rise - 40) < 0.5 && fabs(p[0].ls - 260) < 0.5, "fast ramp: one pulse (%d), rise %.2f, Ls %.2f",
        np, np ? p[0].rise : NAN, np ? p[0].ls : NAN);
  /* fading (decrease) is no pulse */
  for (int i = 0; i < N; i++) len[i] = ls[i] < 300 ? 60 : 0;
  CHECK(saren_pulses_detect(&d, ls, len, N, p, 16) == 0, "a drop in length is not a pulse");

  /* noise: +-2 m uniform on the steps; raw detection may split or invent pulses,
   * the median (+-1.5 deg) restores exactly three */
  unsigned seed = 12345u;
  for (int i = 0; i < N; i++) {
    len[i] = 0;
    for (int k = 0; k < 3; k++) if (ls[i] >= st_ls[k]) len[i] += st_h[k];
    len[i] += 2.0 * noise(&seed) + (i % 97 == 0 ? 25.0 : 0.0); /* plus isolated 25 m spikes */
  }
  int raw = saren_pulses_detect(&d, ls, len, N, p, 16);
  saren_pulse_def ds = {5.0, 10.0, 1.5};
  np = saren_pulses_detect(&ds, ls, len, N, p, 16);
  CHECK(np == 3, "noise + spikes with median smoothing: %d pulses (raw: %d)", np, raw);
  CHECK(raw != 3, "without smoothing the spikes corrupt the detection (raw %d pulses): the test can tell", raw);
  for (int k = 0; k < 3 && k < np; k++) CHECK_NEAR(p[k].ls, st_ls[k], 1.0, "noisy step pulse Ls");
  /* pure noise: nothing */
  for (int i = 0; i < N; i++) len[i] = 50 + 2.0 * noise(&seed);
  CHECK(saren_pulses_detect(&ds, ls, len, N, p, 16) == 0, "pure +-2 m noise: no pulse");

  /* wrap: Ls 300 -> 360 -> 60 with a step at Ls 10 */
  for (int i = 0; i < N; i++) {
    double u = 300.0 + 120.0 * i / N;
    ls[i] = fmod(u, 360.0);
    len[i] = u >= 370.0 ? 25.0 : 0.0;
  }
  np = saren_pulses_detect(&d, ls, len, N, p, 16);
  CHECK(np == 1 && fabs(p[0].ls - 10.0) < 0.1, "step across the wrap: %d pulse at Ls %.3f", np, np ? p[0].ls : NAN);
  /* bad input */
  ls[5] = ls[4] - 10;
  CHECK(saren_pulses_detect(&d, ls, len, N, p, 16) == -1, "Ls going backwards refused");

  /* metrics: onset 250, max reached at 300, fade below 10% at 20 (after the wrap) */
  for (int i = 0; i < N; i++) {
    double u = 200.0 + 200.0 * i / N;
    ls[i] = fmod(u, 360.0);
    len[i] = u < 250 ? 0 : u < 300 ? (u - 250) * 2 : u < 340 ? 100 : u < 380 ? 100 - (u - 340) * 2.5 : 0;
  }
  saren_season_metrics m;
  saren_season_metrics_compute(ls, len, N, 0.1, &m);
  CHECK_NEAR(m.onset_ls, 250, 0.2, "metrics: onset Ls");
  CHECK_NEAR(m.stop_ls, 299.5, 0.3, "metrics: lengthening stops at 99% of max");
  CHECK_NEAR(saren_ls_diff(m.fade_ls, 16), 0, 0.3, "metrics: fade (<= 10%) at Ls 16, after the wrap");
  CHECK_NEAR(m.max_length, 100, 1e-9, "metrics: max length");
  return check_done();
}
