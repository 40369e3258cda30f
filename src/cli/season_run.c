/* A season run as a function (season_run.h): config, V source, slope,
 * coupled run, pulses and metrics. Moved out of cmd_season.c unchanged in
 * what it computes, so that `saren ensemble` runs the very same season.
 *
 * V(t) at the sensitive depth comes from (season.source):
 *   climate the climate API (saren/climate.h), integrated from event to event
 *           after a spin-up of climate.spinup_years Mars years;
 *   file    a `saren climate` output (bridge_volume(time, depth), rh(time, depth));
 *   ramp    a synthetic, clearly labelled drying/wetting cycle over Ls (for
 *           smoke tests and demonstrations, not a site climate). */
#include "season_run.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "restart_climate.h"
#include "spin_cache.h"
#include "saren/orbit.h"

void season_cfg_init(season_cfg *c) {
  memset(c, 0, sizeof *c);
  saren_season_run_def rd = saren_default_season_run_def();
  snprintf(c->output, sizeof c->output, "runs/out/season.nc");
  snprintf(c->v_var, sizeof c->v_var, "bridge_volume");
  snprintf(c->rh_var, sizeof c->rh_var, "rh");
  c->depth = rd.depth;
  c->start_ls = NAN;
  c->sols = rd.sols;
  c->output_sols = rd.output_sols;
  c->summary_sols = 30.0; /* printing only */
  saren_slope_def_default(&c->slope);
  c->settle_volume = NAN;
  c->rh_min = rd.rh_min;
  c->dep_rate = rd.dep_rate;
  saren_season_def sd;
  saren_season_def_default(&sd);
  saren_climate_def cdef = saren_default_climate_def();
  c->cphys = cdef;
  c->c_forcing = cdef.forcing == SAREN_FORCING_SOL_MEAN ? 1 : 0;
  c->c_layers = cdef.layers;
  c->c_rtol = cdef.rtol;
  c->c_dry_tol = cdef.dry_tol_factor;
  c->c_spin_tol = 1.0;
  c->c_switch_tol = cdef.switch_tol_factor;
  c->c_spinup = rd.spinup_years;
  c->c_vinit = cdef.v_init;
  c->c_sample_sols = rd.sample_sols;
  c->v_frac = sd.v_frac;
  c->v_abs = sd.v_abs;
  saren_pulse_def_default(&c->pulse);
  c->max_age_sols = rd.max_age_sols;
  c->fade_frac = rd.fade_frac;
  /* the synthetic ramp's shape (tests and demonstrations only, not a climate) */
  c->r_vwet = 2e-18; c->r_vdry = 1e-20; c->r_dry0 = 220; c->r_dry1 = 320; c->r_wet0 = 340; c->r_wet1 = 60;
  saren_slope_dem_def_default(&c->dem);
}

int season_tol_check(const cli_args *a, const season_cfg *c, char *msg, size_t cap) {
  const int ice = c->cphys.pore_ice, ads = c->cphys.adsorption;
  return cli_tol_factor_check(a, "climate.dry_tol_factor", c->c_dry_tol, c->c_rtol, c->cphys.atol, msg, cap) ||
         cli_tol_factor_check(a, "climate.switch_tol_factor", c->c_switch_tol, c->c_rtol, c->cphys.atol, msg, cap) ||
         cli_tol_factor_check(a, "climate.spinup_tol_factor", c->c_spin_tol, c->c_rtol, c->cphys.atol, msg, cap) ||
         cli_tol_factor_phases(a, "climate.dry_tol_factor", c->c_dry_tol, ice, ads, msg, cap) ||
         cli_tol_factor_phases(a, "climate.spinup_tol_factor", c->c_spin_tol, ice, ads, msg, cap);
}

int season_keys(season_cfg *c, saren_key *out) {
  saren_key keys[] = {
      {"run.output", SAREN_KEY_STRING, c->output, 0, 0, NULL, "", "output NetCDF file", 0},
      {"season.site", SAREN_KEY_STRING, c->site, 0, 0, NULL, "", "site name (for the output and compare)", 0},
      {"season.site_file", SAREN_KEY_STRING, c->site_file, 0, 0, NULL, "", "the site file in climate/ (recorded in the output)", 0},
      {"season.observations", SAREN_KEY_STRING, c->observations, 0, 0, NULL, "", "observed windows (climate/<site>_obs.ini), used by saren compare", 0},
      {"season.source", SAREN_KEY_ENUM, &c->source, 0, 0, "climate|file|ramp", "", "V(t): the climate model, a saren climate output file, or a synthetic ramp (tests/demos)", 0},
      {"climate.forcing", SAREN_KEY_ENUM, &c->c_forcing, 0, 0, "diurnal|sol-mean", "", "source = climate: diurnal cycle or sol-averaged insolation", 0},
      {"climate.layers", SAREN_KEY_INT, &c->c_layers, 3, 400, NULL, "", "source = climate: layers of the column", 0},
      {"climate.rtol", SAREN_KEY_DOUBLE, &c->c_rtol, 1e-12, SAREN_CLIMATE_TOL_MAX, NULL, "", "source = climate: CVODE relative tolerance (docs/climate-numerics.md)", 0},
      {"climate.dry_tol_factor", SAREN_KEY_DOUBLE, &c->c_dry_tol, 1, 1e5, NULL, "", "source = climate: rtol and atol times this while no layer holds a bridge (1: off; docs/climate-numerics.md, \"Looser tolerances while dry, and a looser spin-up\")", 0},
      {"climate.spinup_tol_factor", SAREN_KEY_DOUBLE, &c->c_spin_tol, 1, 1e5, NULL, "", "source = climate: rtol and atol of the spin-up years times this (1: off; docs/climate-numerics.md, \"Looser tolerances while dry, and a looser spin-up\")", 0},
      {"climate.switch_tol_factor", SAREN_KEY_DOUBLE, &c->c_switch_tol, 1, 1e4, NULL, "", "source = climate: the water's rtol and atol times this for 120 s after every CVODE re-initialisation, as saren climate's run.switch_tol_factor (1: off; docs/climate-numerics.md, \"Cost of a phase switch\")", 0},
      {"climate.spinup_years", SAREN_KEY_INT, &c->c_spinup, 0, 50, NULL, "Mars years", "source = climate: years integrated before the coupled run", 0},
      {"climate.v_init", SAREN_KEY_DOUBLE, &c->c_vinit, 0, 1e-12, NULL, "m^3", "source = climate: initial bridge volume in every layer", 0},
      {"climate.sample_sols", SAREN_KEY_DOUBLE, &c->c_sample_sols, 1e-4, 1, NULL, "sol", "source = climate: sub-step for the RH sol maxima and rising V", 0},
      {"season.climate_file", SAREN_KEY_STRING, c->climate_file, 0, 0, NULL, "", "saren climate output (source = file)", 0},
      {"season.v_var", SAREN_KEY_STRING, c->v_var, 0, 0, NULL, "", "bridge volume variable (time, depth) in the climate file", 0},
      {"season.rh_var", SAREN_KEY_STRING, c->rh_var, 0, 0, NULL, "", "RH variable (time, depth) in the climate file (surface = depth 0)", 0},
      {"season.depth", SAREN_KEY_DOUBLE, &c->depth, 0, 10, NULL, "m", "sensitive depth: flows are a few cm thick (Dundas et al. 2017 via the seed paper)", 0},
      {"season.start_ls", SAREN_KEY_DOUBLE, &c->start_ls, 0, 360, NULL, "deg", "Ls at which the coupled run starts (NaN: source = climate: Ls of the largest V in the last spin-up year; else the start of the source)", 0},
      {"season.sols", SAREN_KEY_DOUBLE, &c->sols, 0.01, 1e5, NULL, "sol", "length of the coupled run (one Mars year = 668.59)", 0},
      {"season.output_sols", SAREN_KEY_DOUBLE, &c->output_sols, 1e-3, 1e3, NULL, "sol", "regular output spacing (events add records)", 0},
      {"season.summary_sols", SAREN_KEY_DOUBLE, &c->summary_sols, 1, 1e4, NULL, "sol", "sol range per line of the printed summary", 0},
      {"calibration.table", SAREN_KEY_STRING, c->table, 0, 0, NULL, "", "theta_c(V), theta_r(V) table written by saren calibrate (required)", 0},
      {"calibration.spread", SAREN_KEY_DOUBLE, &c->cal_z, -5, 5, NULL, "sd",
       "theta_c(V), theta_r(V) = the table's monotone fit + spread x its seed sd(V), made monotone (0: the fit; an ensemble input)", 0},
      {"slope.model", SAREN_KEY_ENUM, &c->model, 0, 0, "table|dem", "", "table: 1D sand thickness; dem: 2D DEM strip", 0},
      {"slope.profile_x", SAREN_KEY_LIST, &c->slope.profile_x, -1e5, 1e5, NULL, "m", "bedrock profile: horizontal distance downslope", 0},
      {"slope.profile_z", SAREN_KEY_LIST, &c->slope.profile_z, -1e5, 1e5, NULL, "m", "bedrock profile: elevation", 0},
      {"slope.dx", SAREN_KEY_DOUBLE, &c->slope.dx, 1e-3, 1e3, NULL, "m", "cell width", 0},
      {"slope.h0", SAREN_KEY_DOUBLE, &c->slope.h0, 0, 100, NULL, "m", "initial sand thickness before settling (assumption)", 0},
      {"slope.settle_volume", SAREN_KEY_DOUBLE, &c->settle_volume, 0, 1e-12, NULL, "m^3", "V whose theta_r the initial sand settles at (NaN: V at the start)", 0},
      {"slope.rho_bulk", SAREN_KEY_DOUBLE, &c->slope.rho_bulk, 100, 5000, NULL, "kg m^-3", "bulk density (InSight 1470-1730, Spohn et al. 2024)", 0},
      {"slope.track_min", SAREN_KEY_DOUBLE, &c->slope.track_min, 1e-9, 10, NULL, "m", "sand passing through a cell that marks a track (assumption)", 0},
      {"deposit.rh_min", SAREN_KEY_DOUBLE, &c->rh_min, 0, 2, NULL, "", "a sol is humid when its maximum surface RH reaches this", 0},
      {"deposit.rate", SAREN_KEY_DOUBLE, &c->dep_rate, 0, 1, NULL, "m/sol", "wet deposition on humid sols (Kinch et al. 2007 airfall rate)", 0},
      {"deposit.h_cover", SAREN_KEY_DOUBLE, &c->slope.h_cover, 1e-12, 10, NULL, "m", "deposit that erases a track (one dust grain layer)", 0},
      {"coupling.v_frac", SAREN_KEY_DOUBLE, &c->v_frac, 1e-6, 100, NULL, "", "relative change of V that makes an event", 0},
      {"coupling.v_abs", SAREN_KEY_DOUBLE, &c->v_abs, 0, 1e-12, NULL, "m^3", "smallest change of V that makes an event", 0},
      {"coupling.record_events", SAREN_KEY_BOOL, &c->record_events, 0, 0, NULL, "", "a record at every V-fraction event (else only at theta_c events, flows, output times)", 0},
      {"pulse.min_step", SAREN_KEY_DOUBLE, &c->pulse.min_step, 1e-6, 1e5, NULL, "m", "lengthening that makes a pulse", 0},
      {"pulse.window", SAREN_KEY_DOUBLE, &c->pulse.window, 1e-3, 360, NULL, "deg", "within this Ls window", 0},
      {"pulse.smooth", SAREN_KEY_DOUBLE, &c->pulse.smooth, 0, 90, NULL, "deg", "running-median half-width before detection", 0},
      {"rsl.max_age_sols", SAREN_KEY_DOUBLE, &c->max_age_sols, 0, 1e5, NULL, "sol", "tracks older than this stop counting (0: until covered)", 0},
      {"rsl.fade_fraction", SAREN_KEY_DOUBLE, &c->fade_frac, 0, 1, NULL, "", "faded when the length falls to this fraction of its maximum", 0},
      {"ramp.v_wet", SAREN_KEY_DOUBLE, &c->r_vwet, 1e-30, 1e-12, NULL, "m^3", "ramp source: wet V", 0},
      {"ramp.v_dry", SAREN_KEY_DOUBLE, &c->r_vdry, 1e-30, 1e-12, NULL, "m^3", "ramp source: dry V", 0},
      {"ramp.dry_start", SAREN_KEY_DOUBLE, &c->r_dry0, 0, 360, NULL, "deg", "ramp source: Ls where drying starts", 0},
      {"ramp.dry_end", SAREN_KEY_DOUBLE, &c->r_dry1, 0, 360, NULL, "deg", "ramp source: Ls where V reaches v_dry", 0},
      {"ramp.wet_start", SAREN_KEY_DOUBLE, &c->r_wet0, 0, 360, NULL, "deg", "ramp source: Ls where wetting (and humidity) starts", 0},
      {"ramp.wet_end", SAREN_KEY_DOUBLE, &c->r_wet1, 0, 360, NULL, "deg", "ramp source: Ls where V is back at v_wet (humid until here)", 0},
  };
  int nk = (int)(sizeof keys / sizeof keys[0]);
  memcpy(out, keys, sizeof keys);
  int np = climate_physics_keys(&c->cphys, out + nk, CLIMATE_PHYSICS_NKEYS);
  if (np < 0) abort(); /* a programming error: CLIMATE_PHYSICS_NKEYS too small for the table */
  nk += np;
  return nk + saren_slope_dem_keys(&c->dem, out + nk);
}

/* ---- synthetic ramp: log V falls linearly in Ls over [dry0, dry1], rises over
 * [wet0, wet1]; humid while Ls is in [wet0, wet1]. Ls from the model orbit. */
static double ls_in(double ls, double a, double b) { /* fraction of the way through [a, b] (wrapping), or -1 */
  double span = fmod(b - a + 360.0, 360.0), d = fmod(ls - a + 360.0, 360.0);
  return d <= span ? (span > 0 ? d / span : 1.0) : -1.0;
}
static double ramp_v(double t, void *ctx) {
  const season_cfg *c = ctx;
  double ls = saren_orbit_ls(t), lw = log(c->r_vwet), ld = log(c->r_vdry), f;
  if ((f = ls_in(ls, c->r_dry0, c->r_dry1)) >= 0) return exp(lw + f * (ld - lw));
  if ((f = ls_in(ls, c->r_wet0, c->r_wet1)) >= 0) return exp(ld + f * (lw - ld));
  /* between: dry after dry1 until wet0, wet after wet1 until dry0 */
  return ls_in(ls, c->r_dry1, c->r_wet0) >= 0 ? c->r_vdry : c->r_vwet;
}
static double ramp_humid(double t, void *ctx) {
  const season_cfg *c = ctx;
  return ls_in(saren_orbit_ls(t), c->r_wet0, c->r_wet1) >= 0;
}

static void progress_cb(double frac, const saren_vstate *st, void *ctx) {
  (void)ctx;
  static double last = -1;
  if (frac - last < 0.005 && frac < 1) return;
  last = frac;
  char extra[96];
  snprintf(extra, sizeof extra, "Ls %6.1f  V %.3g m^3", st->ls, st->v);
  cli_progress("season", frac * 100, 100, extra);
}

/* the caller's stop check (season_opts.stop) before a climate step */
static saren_status stop_check(const season_opts *opt, const saren_climate *clim, saren_error *err) {
  char why[SAREN_ERRLEN - 64];
  if (!opt->stop || !opt->stop(opt->stop_ctx, why, sizeof why)) return SAREN_OK;
  return saren_fail(err, SAREN_ESOLVER, "%s (before the coupled run, at Ls %.1f)", why, saren_climate_ls(clim));
}

/* source = climate, resumed: the column from the restart file (no spin-up), the run's start Ls */
static saren_status climate_resume(season_cfg *c, const season_opts *opt, season_state *S, const saren_climate_def *cdef,
                                   saren_error *err) {
  saren_state_io io;
  cli_ckpt_io(opt->ckpt, &io);
  saren_status st = io.f64(io.user, "season_start_ls", 1, &c->start_ls, err);
  if (st) return st;
  if (!(S->clim = cli_climate_load(&S->site, cdef, &io, err))) return err->status ? err->status : SAREN_EINVAL;
  double t_spin = c->c_spinup * SAREN_MARS_YEAR_S, t_c = t_spin + saren_orbit_time_of_ls(c->start_ls);
  S->t_offset = t_spin;
  st = saren_vsource_climate(&S->src, S->clim, c->depth, c->rh_min, c->c_sample_sols * SAREN_MARS_SOL_S,
                             t_c + c->sols * SAREN_MARS_SOL_S, err);
  if (!st) S->src.t_start = t_c; /* where the saved run's coupled run started */
  if (!st) saren_vsource_climate_set_stop(&S->src, opt->stop, opt->stop_ctx);
  return st;
}

/* the column's def from the season's climate keys, its initial state at t_start */
static saren_climate_def climate_def(const season_cfg *c, double t_start) {
  saren_climate_def cdef = c->cphys; /* bridge.*, ice.*, adsorption.*, frost.co2, vapour.* */
  cdef.forcing = c->c_forcing ? SAREN_FORCING_SOL_MEAN : SAREN_FORCING_DIURNAL;
  cdef.layers = c->c_layers;
  cdef.rtol = c->c_rtol;
  cdef.dry_tol_factor = c->c_dry_tol;
  cdef.switch_tol_factor = c->c_switch_tol;
  cdef.v_init = c->c_vinit;
  cdef.t_start = t_start;
  return cdef;
}

static saren_climate *climate_new(season_cfg *c, season_state *S, double t_start, saren_error *err) {
  saren_climate_def cdef = climate_def(c, t_start);
  return saren_climate_create(&S->site, &cdef, err);
}

/* the column of the spin-up: the season's, at rtol and atol times climate.spinup_tol_factor
 * (spin_restore then continues on a column at the season's own tolerances) */
static saren_climate *climate_new_spinup(season_cfg *c, season_state *S, saren_error *err) {
  saren_climate_def cdef = climate_def(c, 0.0);
  cdef.rtol *= c->c_spin_tol;
  cdef.atol *= c->c_spin_tol;
  cdef.dry_tol_factor = 1.0; /* the spin-up's tolerances are its own */
  return saren_climate_create(&S->site, &cdef, err);
}

/* k (malloc'd, freed here) with the column physics keys' values appended. */
static char *append_physics(char *k, const season_cfg *c) {
  saren_climate_def d = c->cphys;
  saren_key pk[CLIMATE_PHYSICS_NKEYS];
  int np = climate_physics_keys(&d, pk, CLIMATE_PHYSICS_NKEYS);
  char *dump = np > 0 ? saren_config_dump(pk, np) : NULL;
  char *out = dump ? malloc(strlen(k) + strlen(dump) + 16) : NULL;
  if (out) sprintf(out, "%s\nphysics\n%s", k, dump);
  free(dump);
  free(k);
  return out;
}

/* Everything the spin-up depends on, as text (the spin cache's key): the site
 * file's bytes, the site overrides in order, the climate keys of the season
 * and its column physics keys.
 * The sensitive depth is not in it: it only picks the start Ls from the last
 * year's samples. NULL when out of memory or the file cannot be read. */
static char *spin_key(const season_cfg *c, const season_opts *opt) {
  FILE *f = fopen(c->site_file, "rb");
  if (!f) return NULL;
  size_t cap = 8192, n = 0, r;
  char *k = malloc(cap);
  while (k && (r = fread(k + n, 1, cap - n - 1, f)) > 0) {
    n += r;
    if (cap - n < 1024) { char *t = realloc(k, cap *= 2); if (!t) { free(k); k = NULL; } else k = t; }
  }
  fclose(f);
  for (int i = 0; k && i <= opt->nsite_ov; i++) {
    char line[SAREN_STR_MAX + 256];
    int m = i < opt->nsite_ov ? snprintf(line, sizeof line, "\noverride %s", opt->site_ov[i])
                              : snprintf(line, sizeof line, "\nclimate forcing=%d layers=%d rtol=%.17g v_init=%.17g spinup_years=%d dry_tol=%.17g spin_tol=%.17g "
                                                "switch_tol=%.17g",
                                         c->c_forcing, c->c_layers, c->c_rtol, c->c_vinit, c->c_spinup, c->c_dry_tol, c->c_spin_tol,
                                         c->c_switch_tol);
    if (n + (size_t)m + 1 > cap) { char *t = realloc(k, cap = n + (size_t)m + 1024); if (!t) { free(k); return NULL; } k = t; }
    memcpy(k + n, line, (size_t)m);
    n += (size_t)m;
  }
  if (k) k[n] = 0;
  return k ? append_physics(k, c) : NULL;
}

/* The spin-up from the initial state: c_spinup years in sol/4 steps, the last
 * year's Ls of the largest V at the sensitive depth in *ls_vmax; its end state
 * and phases into e (and, keep = 1, the last year's samples). */
static saren_status spin_compute(season_cfg *c, const season_opts *opt, season_state *S, spin_entry *e, int keep,
                                 double *vmax, double *ls_vmax, saren_error *err) {
  double Y = SAREN_MARS_YEAR_S, sol = SAREN_MARS_SOL_S, t_spin = c->c_spinup * Y;
  int nstep = (int)ceil(t_spin / (sol / 4)), nlast = 0;
  for (int m = 1; m <= nstep; m++) nlast += fmin(t_spin, m * sol / 4) > t_spin - Y;
  int ns = saren_climate_state_length(S->clim), nl = saren_climate_layers(S->clim);
  if (spin_entry_alloc(e, ns, nl, keep ? nlast : 0)) return saren_fail(err, SAREN_ENOMEM, "out of memory (spin-up state)");
  saren_status st = SAREN_OK;
  int k = 0;
  for (int m = 1; !st && m <= nstep; m++) {
    double tt = fmin(t_spin, m * sol / 4);
    if ((st = stop_check(opt, S->clim, err))) break;
    st = saren_climate_advance(S->clim, tt, err);
    if (!st && tt > t_spin - Y) {
      double v = saren_climate_volume_at_depth(S->clim, c->depth);
      if (v > *vmax) { *vmax = v; *ls_vmax = saren_climate_ls(S->clim); }
      if (keep && k < nlast) {
        e->ls[k] = saren_climate_ls(S->clim);
        memcpy(e->ys + (size_t)k * ns, saren_climate_state(S->clim), sizeof(double) * (size_t)ns);
        saren_climate_profiles(S->clim, NULL, NULL, NULL, e->phs + (size_t)k * nl);
        k++;
      }
    }
    if (opt->verbose && (m % 50 == 0 || m == nstep)) cli_progress("climate spin-up", m, nstep, "");
  }
  if (!st) {
    e->t_end = saren_climate_time(S->clim);
    memcpy(e->y, saren_climate_state(S->clim), sizeof(double) * (size_t)ns);
    saren_climate_profiles(S->clim, NULL, NULL, NULL, e->phase);
  }
  return st;
}

/* A fresh column at the end state of e: every member with a spin-up takes this
 * path, whether e was just computed or found in the cache, so that a reused
 * spin-up gives the bits of a computed one (setting a state re-initialises
 * CVODE). With the cache's samples, also the start Ls for this member's depth. */
static saren_status spin_restore(season_cfg *c, season_state *S, const spin_entry *e, int from_samples, double *vmax,
                                 double *ls_vmax, saren_error *err) {
  saren_climate_destroy(S->clim);
  S->clim = climate_new(c, S, e->t_end, err);
  if (!S->clim) return err->status ? err->status : SAREN_ESOLVER;
  if (saren_climate_state_length(S->clim) != e->n_state || saren_climate_layers(S->clim) != e->n_layers)
    return saren_fail(err, SAREN_ESOLVER, "spin-up state of another column shape");
  saren_status st = SAREN_OK;
  for (int k = 0; from_samples && !st && k < e->nsamp; k++) {
    st = saren_climate_set_state(S->clim, e->ys + (size_t)k * e->n_state, e->phs + (size_t)k * e->n_layers, err);
    double v = saren_climate_volume_at_depth(S->clim, c->depth);
    if (v > *vmax) { *vmax = v; *ls_vmax = e->ls[k]; }
  }
  return st ? st : saren_climate_set_state(S->clim, e->y, e->phase, err);
}

/* source = climate: the site, its column, the spin-up (computed, or taken from
 * opt->spin) and the start of the coupled run */
static saren_status climate_source(season_cfg *c, const season_opts *opt, season_state *S, saren_error *err) {
  saren_status st;
  if (!c->site_file[0]) return saren_fail(err, SAREN_EINVAL, "season.source = climate needs season.site_file (climate/<site>.ini)");
  if ((st = saren_site_load(c->site_file, opt->nsite_ov, opt->site_ov, &S->site, err))) return st;
  S->have_site = 1;
  if (!c->site[0]) snprintf(c->site, sizeof c->site, "%s", S->site.name);
  if (opt->ckpt && opt->ckpt->resumed) {
    saren_climate_def cdef = climate_def(c, 0.0);
    return climate_resume(c, opt, S, &cdef, err);
  }
  S->clim = c->c_spinup > 0 ? climate_new_spinup(c, S, err) : climate_new(c, S, 0.0, err);
  st = S->clim ? SAREN_OK : (err->status ? err->status : SAREN_ESOLVER);
  double Y = SAREN_MARS_YEAR_S;
  /* spin-up; the last spin-up year is sampled every sol/4 for the Ls of the
   * largest V at the sensitive depth, where the run starts when start_ls is
   * not given (the wettest state of the year: the sand settles there) */
  double t_spin = c->c_spinup * Y, vmax = -1, ls_vmax = 0;
  if (!st && c->c_spinup > 0) {
    spin_entry e = {0};
    char *key = opt->spin ? spin_key(c, opt) : NULL;
    int hit = key && spin_cache_get(opt->spin, key, &e);
    if (!hit) st = spin_compute(c, opt, S, &e, key != NULL, &vmax, &ls_vmax, err);
    if (!st) st = spin_restore(c, S, &e, hit, &vmax, &ls_vmax, err);
    if (!st && key && !hit) {
      e.key = key;
      key = NULL;
      spin_cache_put(opt->spin, &e); /* out of memory: not stored, nothing else changes */
    }
    free(key);
    spin_entry_free(&e);
  }
  double ls0 = !isnan(c->start_ls) ? c->start_ls : (c->c_spinup > 0 ? ls_vmax : 0.0);
  if (isnan(c->start_ls)) c->start_ls = ls0; /* recorded in the output's config */
  double t_c = t_spin + saren_orbit_time_of_ls(ls0);
  for (int m = 1; !st && m <= 100; m++)
    if (!(st = stop_check(opt, S->clim, err))) st = saren_climate_advance(S->clim, t_spin + (t_c - t_spin) * m / 100.0, err);
  if (opt->verbose) cli_progress_end();
  if (opt->verbose && !st && c->c_spinup > 0)
    printf("climate spin-up: %d Mars years at rtol %g, atol %g%s; largest V at %g m in the last: %.3g m^3 at Ls %.1f; "
           "coupled run from Ls %.1f\n", c->c_spinup, c->c_rtol * c->c_spin_tol, c->cphys.atol * c->c_spin_tol,
           c->c_spin_tol > 1 ? " (climate.spinup_tol_factor)" : "", c->depth, vmax, ls_vmax, ls0);
  S->t_offset = c->c_spinup * Y;
  if (!st) st = saren_vsource_climate(&S->src, S->clim, c->depth, c->rh_min, c->c_sample_sols * SAREN_MARS_SOL_S,
                                      t_c + c->sols * SAREN_MARS_SOL_S, err);
  if (!st) saren_vsource_climate_set_stop(&S->src, opt->stop, opt->stop_ctx);
  return st;
}

static saren_status make_source(season_cfg *c, const season_opts *opt, season_state *S, saren_error *err) {
  saren_status st;
  if (c->source == 0) {
    st = climate_source(c, opt, S, err);
  } else if (c->source == 1) {
    if (!c->climate_file[0]) return saren_fail(err, SAREN_EINVAL, "season.source = file needs season.climate_file (a saren climate output)");
    st = saren_vsource_file(&S->src, c->climate_file, c->v_var, c->rh_var, c->depth, c->rh_min, err);
  } else {
    double t0 = isnan(c->start_ls) ? 0.0 : saren_orbit_time_of_ls(c->start_ls);
    st = saren_vsource_func(&S->src, ramp_v, NULL, ramp_humid, c, t0, t0 + c->sols * SAREN_MARS_SOL_S, SAREN_MARS_SOL_S / 8, 1.0, err);
    if (!st) snprintf(S->src.name, sizeof S->src.name, "synthetic ramp (not a climate): log V from %g to %g m^3 over Ls %g-%g, back over Ls %g-%g (humid)",
                      c->r_vwet, c->r_vdry, c->r_dry0, c->r_dry1, c->r_wet0, c->r_wet1);
  }
  if (!st) S->have_src = 1;
  if (!st && opt->ckpt && opt->ckpt->resumed) { /* the source's position in the saved run */
    saren_state_io io;
    cli_ckpt_io(opt->ckpt, &io);
    if (!S->src.state) return saren_fail(err, SAREN_EINVAL, "key 'run.restart': this V source cannot resume");
    st = S->src.state(S->src.self, &io, err);
  }
  return st;
}

/* ---- restart files of a DEM-mode season (docs/visualisation.md) ---- */

#define REC_N 9  /* doubles per record: t, ls, v, theta_c, theta_r, steepest, rsl_length, volume, event */
#define FLOW_N 8 /* per flow event */

/* The records and flow events so far (saren_season_out). */
static saren_status out_io(saren_season_out *o, const saren_state_io *io, saren_error *err) {
  double n[6] = {o->nrec, o->ncell, o->nflow, (double)o->nevents, (double)o->ntheta_events, o->deposited};
  saren_status st = io->f64(io->user, "season_out_counts", 6, n, err);
  if (st) return st;
  if (io->loading) {
    saren_season_out_free(o);
    o->nrec = o->caprec = (int)n[0];
    o->ncell = (int)n[1];
    o->nflow = o->capflow = (int)n[2];
    o->nevents = (long)n[3];
    o->ntheta_events = (long)n[4];
    o->deposited = n[5];
    o->rec = malloc(sizeof *o->rec * (size_t)o->nrec + 1);
    o->thickness = malloc(sizeof(double) * (size_t)o->nrec * (size_t)o->ncell + 1);
    o->flow = malloc(sizeof *o->flow * (size_t)o->nflow + 1);
    if (!o->rec || !o->thickness || !o->flow) return saren_fail(err, SAREN_ENOMEM, "restart: out of memory for records");
  }
  double *r = malloc(sizeof(double) * (size_t)(REC_N * o->nrec + FLOW_N * o->nflow) + 1), *f = r + REC_N * o->nrec;
  if (!r) return saren_fail(err, SAREN_ENOMEM, "restart: out of memory for records");
  for (int i = 0; i < o->nrec && !io->loading; i++) {
    const saren_season_rec *q = &o->rec[i];
    const double v[REC_N] = {q->t, q->ls, q->v, q->theta_c, q->theta_r, q->steepest, q->rsl_length, q->volume, q->event};
    memcpy(r + REC_N * i, v, sizeof v);
  }
  for (int i = 0; i < o->nflow && !io->loading; i++) {
    const saren_flow_event *q = &o->flow[i];
    const double v[FLOW_N] = {q->t, q->ls, q->v, q->mass, q->volume, q->x_top, q->x_runout, q->runout};
    memcpy(f + FLOW_N * i, v, sizeof v);
  }
  st = io->f64(io->user, "season_records", (size_t)(REC_N * o->nrec), r, err);
  if (!st) st = io->f64(io->user, "season_thickness", (size_t)o->nrec * (size_t)o->ncell, o->thickness, err);
  if (!st) st = io->f64(io->user, "season_flows", (size_t)(FLOW_N * o->nflow), f, err);
  for (int i = 0; !st && io->loading && i < o->nrec; i++) {
    const double *v = r + REC_N * i;
    o->rec[i] = (saren_season_rec){v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], (int)v[8]};
  }
  for (int i = 0; !st && io->loading && i < o->nflow; i++) {
    const double *v = f + FLOW_N * i;
    o->flow[i] = (saren_flow_event){v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
  }
  free(r);
  return st;
}

typedef struct season_rs {
  cli_ckpt *k;
  season_cfg *c;
  season_state *S;
} season_rs;

/* After every coupling step: at a checkpoint the climate's CVODE starts afresh, and the
 * loop, records, strip, source and climate go to the state file; a SIGTERM stops there. */
static saren_status season_checkpoint(void *user, const double *loop, int n, saren_error *err) {
  season_rs *R = user;
  season_state *S = R->S;
  if (!cli_ckpt_due(R->k, loop[0])) return SAREN_OK;
  saren_status st = S->clim ? cli_climate_restart_point(S->clim, err) : SAREN_OK;
  saren_state_io io;
  cli_ckpt_io(R->k, &io);
  if (!st) st = io.f64(io.user, "season_loop", (size_t)n, (double *)loop, err);
  if (!st) st = io.f64(io.user, "season_start_ls", 1, &R->c->start_ls, err);
  if (!st) st = out_io(&S->o, &io, err);
  if (!st && !S->src.state) st = saren_fail(err, SAREN_EINVAL, "key 'run.restart_every': this V source cannot be saved");
  if (!st) st = S->src.state(S->src.self, &io, err);
  if (!st) st = saren_slope_dem_state(S->dem, &io, err);
  if (!st && S->clim) st = cli_climate_save(S->clim, &io, err);
  if (!st) st = cli_ckpt_commit(R->k, err);
  if (st || !cli_ckpt_sigterm(R->k)) return st;
  R->k->stopped = 1;
  return saren_fail(err, SAREN_ESTATE, "stopped by SIGTERM at Ls %.2f (t = %.9g s): state written to %s; resume with "
                    "run.restart=%s", loop[1], loop[0], cli_restart_path(R->k->r), cli_restart_path(R->k->r));
}

/* Once, instead of the initial settling: the saved records and loop. */
static saren_status season_resume(void *user, double *loop, int n, saren_error *err) {
  season_rs *R = user;
  saren_state_io io;
  cli_ckpt_io(R->k, &io);
  saren_status st = out_io(&R->S->o, &io, err);
  if (!st) st = io.f64(io.user, "season_loop", (size_t)n, loop, err);
  cli_ckpt_loaded(R->k);
  return st;
}

/* the coupled run on the slope (table or DEM mode) */
static saren_status couple(season_cfg *c, const season_opts *opt, season_state *S, saren_error *err) {
  saren_season_def sd;
  saren_season_def_default(&sd);
  sd.v_frac = c->v_frac;
  sd.v_abs = c->v_abs;
  sd.output_dt = c->output_sols * SAREN_MARS_SOL_S;
  sd.q_dep = c->dep_rate / SAREN_MARS_SOL_S;
  sd.track_max_age = c->max_age_sols * SAREN_MARS_SOL_S;
  sd.settle_v = c->settle_volume;
  sd.record_events = c->record_events;
  if (!isnan(c->start_ls) && c->source == 1) {
    double y = SAREN_MARS_YEAR_S, tl = saren_orbit_time_of_ls(c->start_ls);
    sd.t_start = S->src.t_start + fmod(fmod(tl - S->src.t_start, y) + y, y);
  } else {
    sd.t_start = S->src.t_start;
  }
  sd.t_end = sd.t_start + c->sols * SAREN_MARS_SOL_S;
  saren_season_progress prog = opt->progress ? opt->progress : (opt->verbose && cli_is_tty() ? progress_cb : NULL);
  void *pctx = opt->progress ? opt->progress_ctx : NULL;
  saren_status st;
  clock_t c0 = clock();
  if (c->model == 1) { /* DEM mode: the strip on the same profile; its view fills s (site-equivalent cells) */
    c->dem.profile_x = c->slope.profile_x;
    c->dem.profile_z = c->slope.profile_z;
    c->dem.rho_bulk = c->slope.rho_bulk;
    c->dem.h_cover = c->slope.h_cover;
    season_rs R = {opt->ckpt, c, S};
    if (opt->ckpt && opt->ckpt->r) {
      sd.checkpoint = season_checkpoint;
      sd.resume = opt->ckpt->resumed ? season_resume : NULL;
      sd.restart_user = &R;
    }
    if (opt->ckpt && opt->ckpt->resumed) {
      saren_state_io io;
      cli_ckpt_io(opt->ckpt, &io);
      S->dem = saren_slope_dem_create_resume(&c->dem, &io, err);
    } else {
      S->dem = saren_slope_dem_create(&c->dem, err);
    }
    st = S->dem ? saren_season_run_dem(&sd, &S->src, &S->cal, S->dem, &S->o, prog, pctx, err) : SAREN_EINVAL;
    if (!st) st = saren_slope_dem_export(S->dem, &S->s, err);
  } else {
    if ((st = saren_slope_create(&S->s, &c->slope, err))) return st;
    S->have_slope = 1;
    st = saren_season_run(&sd, &S->src, &S->cal, &S->s, &S->o, prog, pctx, err);
  }
  if (opt->verbose) cli_progress_end();
  S->cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
  return st;
}

/* pulses and timing from the RSL length series */
static saren_status metrics(const season_cfg *c, season_state *S, saren_error *err) {
  const saren_season_out *o = &S->o;
  double *ls = malloc((size_t)o->nrec * sizeof *ls + sizeof *ls), *len = malloc((size_t)o->nrec * sizeof *len + sizeof *len);
  if (!ls || !len) { free(ls); free(len); return saren_fail(err, SAREN_ENOMEM, "out of memory"); }
  for (int i = 0; i < o->nrec; i++) { ls[i] = o->rec[i].ls; len[i] = o->rec[i].rsl_length; }
  S->np = saren_pulses_detect(&c->pulse, ls, len, o->nrec, S->p, SAREN_LIST_MAX);
  if (S->np < 0) S->np = 0;
  if (S->np > SAREN_LIST_MAX) S->np = SAREN_LIST_MAX;
  saren_season_metrics_compute(ls, len, o->nrec, c->fade_frac, &S->m);
  free(ls);
  free(len);
  return SAREN_OK;
}

saren_status season_execute(season_cfg *c, const season_opts *opt, season_state *S, saren_error *err) {
  memset(S, 0, sizeof *S);
  if (!c->table[0]) return saren_fail(err, SAREN_EINVAL, "key 'calibration.table' is required: a theta_c(V), theta_r(V) table written by saren calibrate");
  saren_status st;
  if (opt->cal) {
    S->cal = *opt->cal; /* borrowed: not freed here */
  } else {
    if ((st = saren_calib_read(&S->cal, c->table, err))) return st;
    S->have_cal = 1;
  }
  if (c->cal_z != 0) { /* calibration.spread: this run's draw within the seed spread */
    saren_calib drawn;
    st = saren_calib_draw(&S->cal, c->cal_z, &drawn, err);
    if (S->have_cal) saren_calib_free(&S->cal);
    S->have_cal = 0;
    if (st) {
      char msg[SAREN_ERRLEN];
      snprintf(msg, sizeof msg, "%s", err->msg);
      return saren_fail(err, st, "key 'calibration.spread': %s", msg);
    }
    S->cal = drawn;
    S->have_cal = 1;
  }
  if (opt->verbose) { /* saren season: the output's folder (runs/out/ is not in a fresh checkout), before the long part */
    char msg[SAREN_STR_MAX + 64];
    if (cli_ensure_parent_dir(c->output, msg, sizeof msg)) return saren_fail(err, SAREN_EIO, "%s", msg);
  }
  if ((st = make_source(c, opt, S, err))) return st;
  if ((st = couple(c, opt, S, err))) return st;
  return metrics(c, S, err);
}

void season_state_free(season_state *S) {
  saren_season_out_free(&S->o);
  saren_slope_dem_free(S->dem);
  saren_slope_free(&S->s); /* safe on a zeroed slope (DEM mode exports into it) */
  if (S->have_src) saren_vsource_free(&S->src);
  saren_climate_destroy(S->clim);
  if (S->have_site) saren_site_free(&S->site);
  if (S->have_cal) saren_calib_free(&S->cal);
  memset(S, 0, sizeof *S);
}
