/* Tangency roots (run.tangent_roots, src/climate/column.c col_tangency_roots):
 * CVODE looks for a sign change of each root function between the ends of a
 * step, so a crossing of DRH and back inside one step is stepped over. Here
 * the air's RH at constant T peaks just above DRH (by 5e-5) once per sol: it
 * is above DRH for ~630 s around the peak, less than the steps CVODE takes on
 * such a smooth cosine at the default tolerances (up to sol/24 = 3700 s).
 *  - with tangency roots, at the default tolerances, the surface layer
 *    deliquesces in the peak, within its window, as in a reference at rtol
 *    1e-9 with 60 s steps (same count, times within 60 s; without tangency
 *    roots this build steps over it);
 *  - a temperature that dips just below the eutectic (by 0.01 K, ~1260 s
 *    below it) once per sol freezes a brine in every dip, as in the
 *    reference (the temperature's tangency slot: at CVODE's Newton coefficient
 *    0.01, the default since 538dee1, the steps there are longer and without
 *    that slot 2 of the 4 dips are stepped over);
 *  - without them the test prints how many were missed (not asserted: it
 *    depends on the step sizes CVODE happens to choose). */
#include <math.h>
#include <string.h>

#include "check.h"
#include "climate_fixture.h"

#define DRH 0.50
#define RH_DIP 0.40    /* depth of the daily RH cycle below its peak */
#define RH_EXCESS 5e-5 /* the peak's excess over DRH */
#define ERH 0.30       /* above the daily minimum (0.10): the bridge dries every sol */
#define T_COLUMN 230.0 /* K: above the eutectic (206 K) */

static double rh_peak(double t) { /* peak at noon of each sol */
  double ph = 2 * M_PI * (t / SAREN_MARS_SOL_S - 0.5);
  return DRH + RH_EXCESS - RH_DIP * (1 - cos(ph)) / 2;
}

#define T_EXCESS 0.01 /* K below the eutectic at the dip */
#define T_SWING 20.0  /* K */
static double t_dip(double t) {
  double ph = 2 * M_PI * (t / SAREN_MARS_SOL_S - 0.5);
  return 206.0 - T_EXCESS + T_SWING * (1 - cos(ph)) / 2;
}

static saren_climate_def thin(int tangent, double rtol, double max_step) {
  saren_climate_def d = saren_default_climate_def();
  d.layers = 3;
  d.dz_top = 1e-3;
  d.depth = 3e-3;
  d.tangent_roots = tangent;
  d.rtol = rtol;
  d.atol = 10 * rtol;
  d.max_step = max_step;
  return d;
}

/* deliquescences (or freezes) of layer 0 over sols sols; times in tw */
static int count_events(int freeze, int sols, const saren_climate_def *d, double *tw, int cap, long *steps) {
  col_params p = fix_params(COL_HEAT_SURFACE_T, COL_VAPOUR_OPEN);
  p.drh1 = p.drh2 = DRH;
  p.erh = ERH;
  fix_forcing f = fix_default_forcing();
  f.t_ref = T_COLUMN;
  f.t_surf_mean = T_COLUMN;
  saren_climate_def dd = *d;
  dd.t_init = T_COLUMN;
  if (freeze) {
    f.t_surf_fn = t_dip;
    f.rh_const = 0.7; /* the brine stays liquid (above ERH) while T is above the eutectic */
    dd.t_init = t_dip(0);
    dd.v_init = 1e-19;
  } else {
    f.rh_liq = rh_peak;
  }
  saren_error err = {0};
  saren_climate *c = saren_climate_create_custom(&p, &dd, fix_force, &f, &err);
  if (!c) {
    CHECK(0, "column created (%s)", err.msg);
    return -1;
  }
  int n = 0, want = freeze ? SAREN_EVENT_FREEZE : SAREN_EVENT_WETTING;
  const double t_end = sols * SAREN_MARS_SOL_S;
  while (saren_climate_time(c) < t_end) {
    double te;
    int kind, before = saren_climate_phase_at_depth(c, 0.5 * dd.dz_top);
    if (saren_climate_advance_to_event(c, t_end, &te, &kind, &err) != SAREN_OK) {
      CHECK(0, "run: %s", err.msg);
      break;
    }
    /* deliquescence of a dry salt (ABSENT -> LIQUID), not the re-wetting of a residue */
    if (kind == want && saren_climate_event_layer(c) == 0 && (freeze || before == SAREN_PHASE_ABSENT) && n < cap)
      tw[n++] = te;
  }
  *steps = saren_climate_get_stats(c).steps;
  saren_climate_destroy(c);
  return n;
}

static void one_case(int freeze) {
  const char *what = freeze ? "freezing in a T dip 0.01 K below the eutectic" : "deliquescence at an RH peak 5e-5 above DRH";
  double tr[16], tt[16], t0[16];
  long sr, st, s0;
  saren_climate_def dref = thin(1, 1e-9, 60.0), dtan = thin(1, 1e-6, SAREN_MARS_SOL_S / 24), doff = thin(0, 1e-6, SAREN_MARS_SOL_S / 24);
  /* the residue left by the first efflorescence keeps the layer from being a dry salt
   * again within the next sols: one RH peak; the freezing repeats every sol */
  const int sols = freeze ? 4 : 1;
  int nr = count_events(freeze, sols, &dref, tr, 16, &sr);
  int nt = count_events(freeze, sols, &dtan, tt, 16, &st);
  int n0 = count_events(freeze, sols, &doff, t0, 16, &s0);
  printf("%s: reference (rtol 1e-9, 60 s steps) %d events in %ld steps; default with tangency roots %d in %ld steps; "
         "without %d in %ld steps\n", what, nr, sr, nt, st, n0, s0);
  CHECK(nr == sols, "%s: the reference sees one per sol (%d of %d)", what, nr, sols);
  CHECK(nt == nr, "%s: with tangency roots at the default tolerances, the same count (%d, %d)", what, nt, nr);
  double worst = 0;
  for (int k = 0; k < nt && k < nr; k++)
    if (fabs(tt[k] - tr[k]) > worst) worst = fabs(tt[k] - tr[k]);
  CHECK(nt == nr && worst <= 60.0, "%s: event times within 60 s of the reference (largest %.3g s)", what, worst);
  /* the peak (dip) is at noon: the event lies inside its window (half-width < 900 s) */
  int inside = 1;
  for (int k = 0; k < nt; k++) {
    double noon = (k + 0.5) * SAREN_MARS_SOL_S;
    if (fabs(tt[k] - noon) > 900.0) inside = 0;
  }
  CHECK(inside, "%s: each event within 900 s of the sol's noon extremum", what);
}

int main(void) {
  one_case(0);
  one_case(1);
  return check_done();
}
