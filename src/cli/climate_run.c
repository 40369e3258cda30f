/* climate_run.c — keys of `saren climate`, the one-year runner shared by the
 * command, `saren bench climate` and its tolerance sweep. */
#include "climate_run.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "saren/orbit.h"

int climate_keys(climate_opts *o, saren_key *keys, int max) {
  memset(o, 0, sizeof *o);
  int n = saren_site_keys(&o->site, keys, max);
  if (n < 0) return -1;
  o->def = saren_default_climate_def();
  o->years = 1;
  o->output_interval = SAREN_MARS_SOL_S / 10.0;
  o->spinup_max = 10;
  o->spinup_tol = 0.1;
  o->bench_runs = 3;
  o->bench_mode = 0;
  o->bench_check = 1;
  o->bench_baseline = 1;
  o->bench_ref_rtol = 1e-8;
  o->bench_cap_s = 20.0;
  o->bench_sols = 67;
  o->bench_atol_ratio = 10.0; /* the default run.atol / run.rtol */
  saren_climate_def *d = &o->def;
  const saren_key own[] = {
      {"run.output", SAREN_KEY_STRING, o->output, 0, 0, NULL, "", "output NetCDF file (default runs/out/climate_<site file name>.nc)", 0},
      {"run.years", SAREN_KEY_INT, &o->years, 1, 20, NULL, "Mars years", "years written after the spin-up", 0},
      {"run.output_interval", SAREN_KEY_DOUBLE, &o->output_interval, 60, 1e7, NULL, "s", "interval of the NetCDF records (a tenth of a sol)", 0},
      {"run.forcing", SAREN_KEY_ENUM, &d->forcing, 0, 0, "diurnal|sol-mean", "", "diurnal cycle, or sol-averaged insolation", 0},
      {"run.rtol", SAREN_KEY_DOUBLE, &d->rtol, 1e-12, 1e-1, NULL, "", "CVODE relative tolerance (docs/climate-numerics.md)", 0},
      {"run.atol", SAREN_KEY_DOUBLE, &d->atol, 1e-14, 1e-1, NULL, "", "CVODE absolute tolerance, fraction of the scales 100 K (T) and phi rho_sat,ice(210 K) (water; docs/climate-numerics.md)", 0},
      {"run.solver", SAREN_KEY_ENUM, &d->solver, 0, 0, "band|dense", "", "linear solver of the Newton iteration", 0},
      {"run.nonlin_coef", SAREN_KEY_DOUBLE, &d->nonlin_coef, 1e-4, 1, NULL, "", "Newton convergence coefficient of CVODE's corrector (CVODE's own default 0.1; docs/climate-numerics.md)", 0},
      {"run.tangent_roots", SAREN_KEY_BOOL, &d->tangent_roots, 0, 1, NULL, "", "stop at extrema of RH - DRH (a_w - ERH) near 0, so no brief crossing inside one step is missed (equilibrium exchange)", 0},
      {"run.linalg", SAREN_KEY_ENUM, &d->linalg, 0, 0, "saren|sundials", "", "vector and band kernels: saren's (-O3) or the SUNDIALS library's (same arithmetic but for the band solve's last bits)", 0},
      {"run.layers", SAREN_KEY_INT, &d->layers, 3, 200, NULL, "", "number of layers (geometric grid)", 0},
      {"run.dz_top", SAREN_KEY_DOUBLE, &d->dz_top, 1e-5, 0.1, NULL, "m", "thickness of the top layer", 0},
      {"run.depth", SAREN_KEY_DOUBLE, &d->depth, 0.05, 20, NULL, "m", "depth of the column bottom (annual skin depth ~1 m)", 0},
      {"run.max_step", SAREN_KEY_DOUBLE, &d->max_step, 0, 1e7, NULL, "s", "largest CVODE step (0: none)", 0},
      {"run.flat_column", SAREN_KEY_BOOL, &d->flat_column, 0, 1, NULL, "", "integrate the flat surroundings for the terrain IR (design §2)", 0},
      {"run.spinup_max", SAREN_KEY_INT, &o->spinup_max, 1, 50, NULL, "Mars years", "most spin-up years", 0},
      {"run.spinup_tol", SAREN_KEY_DOUBLE, &o->spinup_tol, 1e-6, 10, NULL, "K", "spin-up ends when the sol-mean bottom temperature of the last sol repeats within this", 0},
      {"run.v_init", SAREN_KEY_DOUBLE, &d->v_init, 0, 1e-15, NULL, "m^3", "initial bridge volume in every layer", 0},
      {"bridge.coordination", SAREN_KEY_DOUBLE, &d->coordination, 1, 14, NULL, "", "contacts per grain (6: random packing, German 2014)", 0},
      {"bridge.exchange", SAREN_KEY_ENUM, &d->exchange, 0, 0, "equilibrium|kinetic", "", "bridges in equilibrium with their pore, or a finite diffusion-limited exchange rate (docs/climate-numerics.md)", 0},
      {"bridge.exchange_factor", SAREN_KEY_DOUBLE, &d->exchange_factor, 1e-9, 1e3, NULL, "", "factor on the diffusion-limited exchange rate", 0},
      {"bridge.a_min", SAREN_KEY_DOUBLE, &d->a_min, 1e-9, 1e-4, NULL, "m", "smallest exchange radius of a bridge (roughness scale)", 0},
      {"bridge.surface_tension", SAREN_KEY_DOUBLE, &d->surface_tension, 0.01, 0.2, NULL, "N/m", "water surface tension for the Kelvin radius", 0},
      {"bridge.capillary_freeze", SAREN_KEY_DOUBLE, &d->capillary_freeze, 150, 280, NULL, "K", "capillary mode: freezing temperature of the bridges", 0},
      {"vapour.diffusivity", SAREN_KEY_DOUBLE, &d->diffusivity, 1e-6, 1, NULL, "m^2/s", "H2O-CO2 diffusion coefficient at 200 K, 600 Pa (parameters.md)", 0},
      {"bench.runs", SAREN_KEY_INT, &o->bench_runs, 1, 50, NULL, "", "bench: timed runs (the median is reported)", 0},
      {"bench.mode", SAREN_KEY_ENUM, &o->bench_mode, 0, 0, "time|sweep", "", "bench: time the default, or the tolerance/solver sweep of docs/climate-numerics.md", 0},
      {"bench.check", SAREN_KEY_BOOL, &o->bench_check, 0, 1, NULL, "", "bench: compare with a tight reference run", 0},
      {"bench.baseline", SAREN_KEY_BOOL, &o->bench_baseline, 0, 1, NULL, "", "bench: time each run also with run.linalg=sundials (the baseline) and compare", 0},
      {"bench.ref_rtol", SAREN_KEY_DOUBLE, &o->bench_ref_rtol, 1e-12, 1e-4, NULL, "", "bench: rtol of the reference run", 0},
      {"bench.cap", SAREN_KEY_DOUBLE, &o->bench_cap_s, 1, 3600, NULL, "s", "sweep: wall-time cap of a GSL rkf45 run", 0},
      {"bench.atol_ratio", SAREN_KEY_DOUBLE, &o->bench_atol_ratio, 1e-6, 1e6, NULL, "", "sweep: atol = ratio x rtol (default 10, as run.atol = 10 run.rtol)", 0},
      {"bench.sols", SAREN_KEY_INT, &o->bench_sols, 1, 2000, NULL, "sols", "sweep: length of each run", 0},
  };
  int nown = (int)(sizeof own / sizeof own[0]);
  if (n + nown > max) return -1;
  memcpy(keys + n, own, sizeof own);
  return n + nown;
}

void year_record_free(year_record *r) {
  free(r->v1);
  free(r->v5);
  free(r->q1);
  free(r->q5);
  free(r->dry1.ls);
  free(r->dry5.ls);
  free(r->wet1.ls);
  free(r->wet5.ls);
  free(r->y_end);
  free(r->tol_end);
  memset(r, 0, sizeof *r);
}

double climate_wall_now(void) { return saren_wall_seconds(); }

double climate_cpu_now(void) { return saren_process_cpu_seconds(); }

int climate_layer_of_depth(const saren_climate *c, double z) {
  double top = 0;
  for (int j = 0; j < saren_climate_layers(c); j++) {
    top += saren_climate_layer_thickness(c, j);
    if (z < top) return j;
  }
  return saren_climate_layers(c) - 1;
}

int year_record_alloc(year_record *rec, int n) {
  rec->n = n;
  rec->v1 = calloc((size_t)n + 1, sizeof(double));
  rec->v5 = calloc((size_t)n + 1, sizeof(double));
  rec->q1 = calloc((size_t)n + 1, 1);
  rec->q5 = calloc((size_t)n + 1, 1);
  return !rec->v1 || !rec->v5 || !rec->q1 || !rec->q5;
}

void year_record_sample(year_record *rec, int i, const saren_climate *c) {
  rec->v1[i] = saren_climate_volume_at_depth(c, 0.01);
  rec->v5[i] = saren_climate_volume_at_depth(c, 0.05);
  rec->q1[i] = (signed char)saren_climate_phase_at_depth(c, 0.01);
  rec->q5[i] = (signed char)saren_climate_phase_at_depth(c, 0.05);
}

static void push_event(event_list *e, double x) {
  if (e->n >= e->cap) {
    int nc = e->cap ? 2 * e->cap : 64;
    double *p = realloc(e->ls, sizeof(double) * (size_t)nc);
    if (!p) return;
    e->ls = p;
    e->cap = nc;
  }
  e->ls[e->n++] = x;
}

static void record_one(event_list *dry, event_list *wet, int p, int q, double ls) {
  if (p == SAREN_PHASE_LIQUID && saren_phase_is_dry(q)) push_event(dry, ls);
  if (saren_phase_is_dry(p) && q == SAREN_PHASE_LIQUID) push_event(wet, ls);
}

void climate_record_switch(year_record *rec, int p1, int q1, int p5, int q5, double ls) {
  record_one(&rec->dry1, &rec->wet1, p1, q1, ls);
  record_one(&rec->dry5, &rec->wet5, p5, q5, ls);
}

#include "climate/column.h" /* saren_climate_set_state */

int climate_run_span(const saren_site *site, const saren_climate_def *def, double t0, const double *y,
                     const signed char *phase, double dt, double span, year_record *rec, saren_error *err) {
  memset(rec, 0, sizeof *rec);
  saren_climate_def d = *def;
  d.t_start = t0;
  saren_climate *c = saren_climate_create(site, &d, err);
  if (!c) return 1;
  if (y && saren_climate_set_state(c, y, phase, err) != SAREN_OK) { saren_climate_destroy(c); return 1; }
  int n = (int)floor(span / dt + 1e-9);
  if (year_record_alloc(rec, n)) {
    saren_climate_destroy(c);
    saren_fail(err, SAREN_ENOMEM, "climate: out of memory for %d samples", n);
    return 1;
  }
  int j1 = climate_layer_of_depth(c, 0.01), j5 = climate_layer_of_depth(c, 0.05);
  signed char ph[256];
  saren_climate_profiles(c, NULL, NULL, NULL, ph);
  int p1 = ph[j1], p5 = ph[j5];
  double w0 = climate_wall_now(), c0 = climate_cpu_now();
  int rc = 0;
  for (int i = 0; i < n && !rc; i++) {
    double tt = t0 + (i + 1) * dt;
    while (saren_climate_time(c) < tt) {
      double te;
      int kind;
      if (saren_climate_advance_to_event(c, tt, &te, &kind, err) != SAREN_OK) { rc = 1; break; }
      if (kind != SAREN_EVENT_NONE) {
        int q1 = saren_climate_phase_at_depth(c, 0.01), q5 = saren_climate_phase_at_depth(c, 0.05);
        climate_record_switch(rec, p1, q1, p5, q5, saren_climate_ls(c));
        p1 = q1;
        p5 = q5;
      }
    }
    year_record_sample(rec, i, c);
  }
  rec->wall_s = climate_wall_now() - w0;
  rec->cpu_s = climate_cpu_now() - c0;
  rec->t_reached = saren_climate_time(c);
  rec->stats = saren_climate_get_stats(c);
  rec->n_state = saren_climate_state_length(c);
  rec->y_end = malloc(sizeof(double) * (size_t)rec->n_state);
  if (rec->y_end) memcpy(rec->y_end, saren_climate_state(c), sizeof(double) * (size_t)rec->n_state);
  rec->tol_end = malloc(sizeof(double) * (size_t)rec->n_state);
  if (rec->tol_end) saren_climate_tolerance(c, rec->tol_end);
  saren_climate_destroy(c);
  return rc;
}

/* deg of Ls: under half the shortest sol in Ls (~0.44 deg near aphelion), so an
 * event is never paired with the next sol's */
#define EVENT_MATCH_LS 0.2

static double ls_diff(double a, double b) {
  double d = fmod(a - b + 540.0, 360.0) - 180.0;
  return fabs(d);
}

/* distance in Ls from x to the nearest of the n events ev (1e9 if there are none) */
static double nearest_event(const double *ev, int n, double x) {
  double best = 1e9;
  for (int m = 0; m < n; m++)
    if (ls_diff(ev[m], x) < best) best = ls_diff(ev[m], x);
  return best;
}

/* largest |ΔLs| of the events of a and b paired within EVENT_MATCH_LS; *unpaired += the rest */
static double pair_events(const event_list *a, const event_list *b, int *unpaired) {
  double worst = 0;
  for (int i = 0; i < b->n; i++) {
    double best = nearest_event(a->ls, a->n, b->ls[i]);
    if (best <= EVENT_MATCH_LS) worst = fmax(worst, best);
    else (*unpaired)++;
  }
  for (int m = 0; m < a->n; m++) /* events of a without a partner in b */
    if (nearest_event(b->ls, b->n, a->ls[m]) > EVENT_MATCH_LS) (*unpaired)++;
  return worst;
}

/* V errors at one depth: the reference's maximum, all samples, samples in the same phase,
 * straddling samples, samples off by more than 1 % of the maximum */
static void v_errors(const double *v, const double *vr, const signed char *q, const signed char *qr, int n,
                     double *vmax_out, double *all, double *same, int *straddle, int *off) {
  double vmax = 0, e = 0, es = 0;
  int ns = 0, no = 0;
  for (int i = 0; i < n; i++) vmax = fmax(vmax, vr[i]);
  for (int i = 0; i < n; i++) {
    double d = fabs(v[i] - vr[i]);
    e = fmax(e, d);
    if (q[i] == qr[i]) es = fmax(es, d);
    else ns++;
    if (vmax > 0 && d > 0.01 * vmax) no++;
  }
  *vmax_out = vmax;
  *all = vmax > 0 ? e / vmax : e;
  *same = vmax > 0 ? es / vmax : es;
  *straddle = ns;
  *off = no;
}

climate_errors climate_compare(const year_record *rec, const year_record *ref) {
  climate_errors r;
  memset(&r, 0, sizeof r);
  int n = rec->n < ref->n ? rec->n : ref->n;
  v_errors(rec->v1, ref->v1, rec->q1, ref->q1, n, &r.vmax1, &r.v1, &r.v1_same, &r.straddle1, &r.off1);
  v_errors(rec->v5, ref->v5, rec->q5, ref->q5, n, &r.vmax5, &r.v5, &r.v5_same, &r.straddle5, &r.off5);
  r.ls_dry = fmax(pair_events(&rec->dry1, &ref->dry1, &r.unmatched), pair_events(&rec->dry5, &ref->dry5, &r.unmatched));
  r.ls_wet = fmax(pair_events(&rec->wet1, &ref->wet1, &r.unmatched), pair_events(&rec->wet5, &ref->wet5, &r.unmatched));
  return r;
}
