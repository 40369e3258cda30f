/* climate_keys.h — private to src/cli: the keys of `saren climate` and `saren
 * bench climate` (the runners are the library's: saren/climate_run.h). */
#ifndef SAREN_CLI_CLIMATE_KEYS_H
#define SAREN_CLI_CLIMATE_KEYS_H

#include "saren/climate.h"
#include "saren/config.h"
#include "saren/site.h"
#include "saren/climate_run.h"
#include "saren/orbit.h"

#define CLIMATE_MAX_KEYS (SAREN_SITE_NKEYS + 112)

typedef struct climate_opts {
  saren_site site;
  saren_climate_def def;
  char output[SAREN_STR_MAX];
  int years;
  double output_interval;
  int spinup_max;
  double spinup_tol;
  /* bench */
  int bench_runs;
  int bench_mode;     /* 0 time, 1 sweep */
  int bench_check;    /* 1: compare with a tight reference */
  int bench_baseline; /* 1: also time each run with the library's kernels (run.linalg=sundials) */
  double bench_ref_rtol;
  double bench_cap_s; /* wall-time cap of a GSL rkf45 run */
  int bench_sols;     /* sweep: sols per run */
  double bench_spinup_factor; /* time: rtol and atol of the spin-up year times this (the reference's spin-up strict) */
  int bench_span;     /* time: sols timed from the sweep's start state (0: a year from a diurnal spin-up year) */
  double bench_atol_ratio; /* sweep: atol = ratio x rtol */
} climate_opts;

/* The column physics keys (bridge.*, ice.*, adsorption.*, frost.co2,
 * vapour.diffusivity) pointing into *d; no defaults set. Returns their number
 * (at most CLIMATE_PHYSICS_NKEYS, the room callers keep for them), or -1 when
 * max is too small. */
#define CLIMATE_PHYSICS_NKEYS 40
int climate_physics_keys(saren_climate_def *d, saren_key *keys, int max);

/* Fill defaults and keys; returns the number of keys. */
int climate_keys(climate_opts *o, saren_key *keys, int max);

/* The sweep's start state (climate_sweep.c): a sol-mean year, then 10 diurnal sols. */
int climate_sweep_start(const climate_opts *o, const saren_climate_def *base, double **yo, signed char **pho, int *no,
                        int *No, double *t0, double *ls0, saren_error *err);

#endif
