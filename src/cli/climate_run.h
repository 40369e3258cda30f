/* climate_run.h — private to src/cli: keys of `saren climate` / `saren bench
 * climate` and a one-year runner shared by the command, the benchmark and the
 * tolerance sweep. */
#ifndef SAREN_CLI_CLIMATE_RUN_H
#define SAREN_CLI_CLIMATE_RUN_H

#include "saren/climate.h"
#include "saren/config.h"
#include "saren/site.h"
#include "saren/orbit.h"

#define CLIMATE_MAX_KEYS (SAREN_SITE_NKEYS + 40)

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
  double bench_atol_ratio; /* sweep: atol = ratio x rtol */
} climate_opts;

/* Fill defaults and keys; returns the number of keys. */
int climate_keys(climate_opts *o, saren_key *keys, int max);

/* Ls [deg] of a layer's switches of one kind */
typedef struct event_list {
  double *ls;
  int n, cap;
} event_list;

/* Record of one year: V and the bridge phase at 1 and 5 cm every `dt`, and the Ls of
 * the drying (LIQUID -> ABSENT or RESIDUE) and wetting (ABSENT or RESIDUE -> LIQUID)
 * events of the layers holding 1 and 5 cm. */
typedef struct year_record {
  int n;
  double *v1, *v5;
  signed char *q1, *q5; /* saren_bridge_phase at the samples */
  event_list dry1, dry5, wet1, wet5;
  double *y_end;     /* state at the end of the run (n_state unknowns) */
  double *tol_end;   /* its integration tolerances (saren_climate_tolerance) */
  int n_state;
  double wall_s, cpu_s;
  double t_reached;  /* end of the run (GSL runs may stop at the wall-time cap) */
  saren_climate_stats stats;
} year_record;

void year_record_free(year_record *r);
/* Allocate n samples (zeroed); returns 0, or 1 when out of memory. */
int year_record_alloc(year_record *rec, int n);
/* Fill sample i from the column's current state. */
void year_record_sample(year_record *rec, int i, const saren_climate *c);

/* Record the switches of a phase change at Ls ls: the 1 cm (5 cm) layer went from
 * phase p1 (p5) to q1 (q5). */
void climate_record_switch(year_record *rec, int p1, int q1, int p5, int q5, double ls);

/* Integrate [t0, t0 + span) from state (y, phase) (NULL: the def's initial
 * state), recording every dt. Returns 0 on success; err filled otherwise. */
int climate_run_span(const saren_site *site, const saren_climate_def *def, double t0, const double *y,
                     const signed char *phase, double dt, double span, year_record *rec, saren_error *err);
#define climate_run_year(site, def, t0, y, ph, dt, rec, err) \
  climate_run_span(site, def, t0, y, ph, dt, SAREN_MARS_YEAR_S, rec, err)
double climate_cpu_now(void);
double climate_wall_now(void);
/* Layer holding depth z. */
int climate_layer_of_depth(const saren_climate *c, double z);

/* Errors of rec against ref. V: max |V - V_ref| / max V_ref over all samples, and over
 * the samples at which the layer is in the same phase in both runs (a sample between
 * the two runs' times of one switch carries that switch's timing difference, which
 * the event errors measure: with a jump of V at deliquescence it is the jump's size).
 * Events pair up within 0.2 deg of Ls (under half a sol); unpaired ones are switches
 * that happen in one run only. */
typedef struct climate_errors {
  double vmax1, vmax5;       /* the reference's largest V [m^3] (the errors' unit when > 0) */
  double v1, v5;             /* all samples */
  int off1, off5;            /* samples off by more than 1 % of that maximum */
  double v1_same, v5_same;   /* samples where the phases agree */
  int straddle1, straddle5;  /* samples where they differ */
  double ls_dry, ls_wet;     /* max |ΔLs| of paired drying / wetting events [deg] */
  int unmatched;             /* events of either kind and depth without a partner */
} climate_errors;

climate_errors climate_compare(const year_record *rec, const year_record *ref);

#endif
