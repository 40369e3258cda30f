/* A season run as a function (private to the CLI): the parsed config of
 * `saren season` in, the run's state and metrics out, nothing written.
 * `saren season` (cmd_season.c) prints and writes it; `saren ensemble`
 * (cmd_ensemble.c) runs one per member and site. */
#ifndef SAREN_CLI_SEASON_RUN_H
#define SAREN_CLI_SEASON_RUN_H

#include "saren/climate.h"
#include "saren/config.h"
#include "saren/coupling.h"
#include "saren/site.h"
#include "saren/slope_dem.h"
#include "cli.h"
#include "climate_keys.h"

typedef struct season_cfg {
  char output[SAREN_STR_MAX];
  char site[SAREN_STR_MAX], site_file[SAREN_STR_MAX], observations[SAREN_STR_MAX];
  int source; /* 0 climate, 1 file, 2 ramp */
  int c_forcing, c_layers, c_spinup;
  double c_rtol, c_dry_tol, c_spin_tol, c_switch_tol, c_vinit, c_sample_sols;
  char climate_file[SAREN_STR_MAX], v_var[SAREN_STR_MAX], rh_var[SAREN_STR_MAX];
  double depth, start_ls, sols, output_sols, summary_sols;
  char table[SAREN_STR_MAX];
  double cal_z;  /* calibration.spread: nodes = monotone fit + cal_z * seed sd (0: the fit) */
  int model; /* 0 table, 1 dem */
  saren_slope_def slope;
  double settle_volume;
  double rh_min, dep_rate;
  double v_frac, v_abs;
  int record_events;
  saren_pulse_def pulse;
  double max_age_sols, fade_frac;
  /* ramp source */
  double r_vwet, r_vdry, r_dry0, r_dry1, r_wet0, r_wet1;
  saren_slope_dem_def dem; /* slope.model = dem: the dem.* keys */
  saren_climate_def cphys;  /* source = climate: the column physics keys of saren climate (bridge.*, ice.*, ...) */
} season_cfg;

/* Keys of `saren season`: at most SEASON_MAX_KEYS. */
#define SEASON_MAX_KEYS (64 + SAREN_DEM_MAX_KEYS + CLIMATE_PHYSICS_NKEYS)

/* Defaults (saren_default_season_run_def and the parts' defaults). */
void season_cfg_init(season_cfg *c);
/* The key table pointing into *c; returns the number of keys. */
int season_keys(season_cfg *c, saren_key *keys);
/* climate.dry_tol_factor and climate.spinup_tol_factor times the tolerances against SAREN_CLIMATE_TOL_MAX:
 * one error line (naming the key and where it was set) and 1, else 0 */
int season_tol_check(const cli_args *a, const season_cfg *c, char *msg, size_t cap);

typedef struct season_opts {
  int verbose;                 /* 1: progress and the spin-up line (saren season) */
  int nsite_ov;                /* overrides of the site file's keys (e.g. "surface.albedo=0.2") */
  char *const *site_ov;
  const saren_calib *cal;      /* borrowed calibration table (NULL: read calibration.table); read-only, shared by threads */
  /* the coupled run's progress callback and its context (saren season: appends the
   * records to its output as the run goes); NULL: a progress line on a TTY when verbose */
  saren_season_progress progress;
  void *progress_ctx;
  /* asked between climate steps (spin-up: every sol/4; coupled run: every
   * climate.sample_sols or event); nonzero stops the season with its reason
   * (saren ensemble's ensemble.member_time_limit). NULL: never. */
  saren_stop_fn stop;
  void *stop_ctx;
  /* restart files of a DEM-mode season (saren season; NULL: none): checkpoints, resume */
  struct cli_ckpt *ckpt;
  /* spin-up reuse (spin_cache.h): a spin-up of the same climate is taken from it, a
   * new one stored in it. NULL: computed. Either way the column restarts from the
   * spin-up's end state (the same bits with or without the cache). */
  struct spin_cache *spin;
} season_opts;

/* Everything a finished run holds (freed by season_state_free). */
typedef struct season_state {
  saren_calib cal;
  saren_vsource src;
  saren_site site;
  saren_climate *clim;
  saren_slope s;
  saren_season_out o;
  saren_slope_dem *dem;        /* slope.model = dem, else NULL */
  saren_pulse p[SAREN_LIST_MAX];
  int np;
  saren_season_metrics m;
  double t_offset;             /* subtracted from output times: whole spin-up years [s] */
  double cpu;                  /* CPU time of the coupled run [s] */
  int have_cal, have_src, have_site, have_slope;
} season_state;

/* Run the season of config *c (c->site and c->start_ls are filled in as the
 * run decides them). On error err names the key or file; *S is safe to free. */
saren_status season_execute(season_cfg *c, const season_opts *opt, season_state *S, saren_error *err);
void season_state_free(season_state *S);

#endif
