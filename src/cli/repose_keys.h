/* Config keys shared by the DEM commands (repose, bench repose, tilt, calibrate). */
#ifndef SAREN_CLI_REPOSE_KEYS_H
#define SAREN_CLI_REPOSE_KEYS_H

#include "saren/config.h"
#include "saren/scene.h"

typedef struct dem_opts {
  saren_repose_def def;
  double gravity;      /* magnitude [m s^-2] */
  double tc_per_dt;    /* t_c / dt */
  int mass_model;      /* 0 sphere, 1 disk */
  int seeds, seed, threads, save_grains;
  char output[SAREN_STR_MAX];
} dem_opts;

#define DEM_MAX_KEYS 40

/* Defaults (paper Table 1 on Mars, dry; numerics from docs/performance.md) and the key table. */
int dem_keys(dem_opts *o, saren_key *keys, const char *default_output);
/* Copy the options into o->def after loading. */
void dem_apply(dem_opts *o);

#endif
