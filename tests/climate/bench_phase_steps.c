/* Benchmark (not a ctest; docs/regolith-water.md, "Where the steps go"): CVODE's work per sol
 * of the Palikir column with each combination of the phases that cost steps, pore ice in
 * equilibrium and adsorbed water (CO2 frost on throughout), over SOLS sols from local midnight
 * before Ls LS, from the column's cold start (no spin-up: the numbers compare the phases with
 * each other, not with a spun-up year). Per combination: steps per sol, Jacobians, nonlinear
 * (Newton) and error-test failures, Jacobians asked for where ice appeared or vanished, CPU.
 * With SAREN_BENCH_HOURS=1 also the steps of the last sol by local hour (24 bins).
 * usage: bench_phase_steps [LS (60)] [SOLS (3)] [RTOL (1e-7)]   (run from the source folder) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "saren/climate.h"
#include "saren/orbit.h"
#include "saren/site.h"

#define HOURS 24

static int run(const saren_site *site, double ls0, int sols, double rtol, int ice, int ads, int hours) {
  saren_error err = {0};
  saren_climate_def d = saren_default_climate_def();
  d.pore_ice = ice;
  d.adsorption = ads;
  d.rtol = rtol;
  if (ice) d.bridge_source = SAREN_SOURCE_ICE;
  d.t_start = saren_orbit_time_of_ls(ls0);
  d.t_start -= fmod(d.t_start, SAREN_MARS_SOL_S);
  saren_climate *c = saren_climate_create(site, &d, &err);
  if (!c) { fprintf(stderr, "bench_phase_steps: %s\n", err.msg); return 1; }
  long by_hour[HOURS] = {0};
  const clock_t c0 = clock();
  saren_climate_stats prev = saren_climate_get_stats(c);
  for (int s = 0; s < sols; s++)
    for (int h = 0; h < HOURS; h++) {
      if (saren_climate_advance(c, d.t_start + (s + (h + 1.0) / HOURS) * SAREN_MARS_SOL_S, &err) != SAREN_OK) {
        fprintf(stderr, "bench_phase_steps: %s\n", err.msg);
        saren_climate_destroy(c);
        return 1;
      }
      saren_climate_stats now = saren_climate_get_stats(c);
      if (s == sols - 1) by_hour[h] = now.steps - prev.steps;
      prev = now;
    }
  const double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
  saren_climate_stats st = saren_climate_get_stats(c);
  printf("pore ice %-3s adsorption %-3s  steps/sol %7.0f  Jacobians/sol %6.0f  Newton failures/sol %6.0f  "
         "error-test failures/sol %6.0f  ice Jacobians/sol %6.0f  CPU/sol %.4f s\n",
         ice ? "on" : "off", ads ? "on" : "off", (double)st.steps / sols, (double)st.jac_evals / sols,
         (double)st.nonlin_fails / sols, (double)st.err_test_fails / sols, (double)st.ice_jac_refresh / sols, cpu / sols);
  if (hours) {
    printf("  steps of the last sol by local hour:");
    for (int h = 0; h < HOURS; h++) printf(" %ld", by_hour[h]);
    printf("\n");
  }
  saren_climate_destroy(c);
  return 0;
}

int main(int argc, char **argv) {
  const double ls0 = argc > 1 ? atof(argv[1]) : 60.0, rtol = argc > 3 ? atof(argv[3]) : 1e-7;
  const int sols = argc > 2 ? atoi(argv[2]) : 3, hours = getenv("SAREN_BENCH_HOURS") != NULL;
  if (!(ls0 >= 0 && ls0 < 360) || sols < 1 || !(rtol > 0 && rtol < 1)) {
    fprintf(stderr, "usage: bench_phase_steps [LS in [0, 360)] [SOLS >= 1] [RTOL in (0, 1)]\n");
    return 2;
  }
  saren_error err = {0};
  saren_site site;
  if (saren_site_load("climate/palikir.ini", 0, NULL, &site, &err) != SAREN_OK) {
    fprintf(stderr, "bench_phase_steps: %s\n", err.msg);
    return 1;
  }
  printf("Palikir, %d sols from Ls %g (cold start), rtol %g\n", sols, ls0, rtol);
  int rc = 0;
  for (int k = 0; k < 4 && !rc; k++) rc = run(&site, ls0, sols, rtol, k < 2, k % 2 == 0, hours);
  saren_site_free(&site);
  return rc;
}
