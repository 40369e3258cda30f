/* saren/climate_run.h — runners over saren/climate.h: a spin-up, a recorded span
 * (V and the bridge phase at 1 and 5 cm, the Ls of every drying and wetting there),
 * the same span on a GSL odeiv2 stepper, and the errors of one record against a
 * reference. `saren climate`, `saren bench climate` and its tolerance sweep are
 * built on these (docs/climate-numerics.md).
 *
 * Use:
 *   saren_year_record rec, ref;
 *   saren_climate_run_year(&site, &def, t0, y, ph, dt, &rec, &err);   // y, ph: a spun-up state
 *   ... the same with a tighter def into ref ...
 *   saren_climate_errors e = saren_climate_compare(&rec, &ref);
 *   saren_year_record_free(&rec); saren_year_record_free(&ref); */
#ifndef SAREN_CLIMATE_RUN_H
#define SAREN_CLIMATE_RUN_H

#include "saren/climate.h"
#include "saren/orbit.h"
#include "saren/site.h"

/* Ls [deg] of a layer's switches of one kind */
typedef struct saren_event_list {
  double *ls;
  int n, cap;
} saren_event_list;

/* Record of one span: V, T, RH and the bridge phase at 1 and 5 cm every `dt`, and the Ls of
 * the drying (LIQUID -> ABSENT or RESIDUE) and wetting (ABSENT or RESIDUE -> LIQUID)
 * events of the layers holding 1 and 5 cm. */
typedef struct saren_year_record {
  int n;
  double *v1, *v5;
  double *t1, *t5;      /* temperature [K] */
  double *rh1, *rh5;    /* pore RH w.r.t. ice [fraction] */
  signed char *q1, *q5; /* saren_bridge_phase at the samples */
  saren_event_list dry1, dry5, wet1, wet5;
  double *y_end;     /* state at the end of the run (n_state unknowns) */
  double *tol_end;   /* its integration tolerances (saren_climate_tolerance) */
  int n_state;
  double wall_s, cpu_s;
  double t_reached;  /* end of the run (GSL runs may stop at the wall-time cap) */
  saren_climate_stats stats;
} saren_year_record;

void saren_year_record_free(saren_year_record *r);
/* Allocate n samples (zeroed); returns 0, or 1 when out of memory. */
int saren_year_record_alloc(saren_year_record *rec, int n);
/* Fill sample i from the column's current state. */
void saren_year_record_sample(saren_year_record *rec, int i, const saren_climate *c);

/* Record the switches of a phase change at Ls ls: the 1 cm (5 cm) layer went from
 * phase p1 (p5) to q1 (q5). */
void saren_climate_record_switch(saren_year_record *rec, int p1, int q1, int p5, int q5, double ls);

/* Integrate [t0, t0 + span) from state (y, phase) (NULL: the def's initial
 * state), recording every dt. Returns 0 on success; err filled otherwise. */
int saren_climate_run_span(const saren_site *site, const saren_climate_def *def, double t0, const double *y,
                           const signed char *phase, double dt, double span, saren_year_record *rec, saren_error *err);
#define saren_climate_run_year(site, def, t0, y, ph, dt, rec, err) \
  saren_climate_run_span(site, def, t0, y, ph, dt, SAREN_MARS_YEAR_S, rec, err)

/* GSL odeiv2 steppers for saren_climate_run_gsl */
typedef enum saren_gsl_stepper {
  SAREN_GSL_MSBDF = 0, /* implicit multistep BDF, dense difference-quotient Jacobian */
  SAREN_GSL_RKF45 = 1  /* explicit Runge-Kutta-Fehlberg 4(5) */
} saren_gsl_stepper;

/* The same span on a GSL stepper (absolute tolerances scaled per unknown as CVODE's).
 * GSL has no root finding: phases switch at the end of the step in which a root
 * function changed sign (event times within one step), then the stepper is reset.
 * Returns 0 on completion, 1 on error (err set), 2 when stopped at cap_s seconds
 * of wall time (rec->t_reached says where). */
int saren_climate_run_gsl(const saren_site *site, const saren_climate_def *def, double t0, const double *y0,
                          const signed char *ph0, double dt, double span, saren_gsl_stepper stepper, double cap_s,
                          saren_year_record *rec, saren_error *err);

/* Layer holding depth z. */
int saren_climate_layer_of_depth(const saren_climate *c, double z);

/* One year (not timed) from the def's initial state; *y (state_length entries) and
 * *ph (one phase per layer) are malloc'ed. Returns 0, or 1 with err set. */
int saren_climate_spun_state(const saren_site *site, const saren_climate_def *def, double **y, signed char **ph,
                             int *n, saren_error *err);

/* Spin-up of whole years: advance c by years until the sol-mean temperature of the
 * bottom layer over the last sol of a year repeats within tol [K], at most max_years.
 * progress (may be NULL) is called with the year and a fraction done. */
typedef void (*saren_spinup_progress)(void *ctx, int year, double fraction);
typedef struct saren_spinup {
  int years;             /* years integrated */
  int converged;         /* 1 if the bottom temperature repeated within tol */
  double last_change;    /* |change| of that temperature over the last year [K] (NaN after one year) */
} saren_spinup;
saren_status saren_climate_spin_up(saren_climate *c, int max_years, double tol, saren_spinup_progress progress,
                                   void *ctx, saren_spinup *out, saren_error *err);

/* The same spin-up one stop at a time, so that a run can stop between any two
 * stops and resume there (`saren climate` restart files: the struct's fields
 * are the spin-up's whole state). saren_climate_spin_up is init + next until
 * done, with the same stops. */
typedef struct saren_spinup_iter {
  int max_years;
  double tol;
  int year;              /* year being integrated (1-based) */
  int stop;              /* next stop in that year: 0..100 progress stops, then the 10 bottom samples */
  double sum;            /* bottom temperatures sampled so far in the year [K] */
  double prev;           /* the last year's sol-mean bottom temperature [K] (NaN before) */
  double fraction;       /* of the year done at the last stop */
  int done;              /* converged or max_years reached */
  saren_spinup result;   /* so far */
} saren_spinup_iter;
void saren_spinup_iter_init(saren_spinup_iter *it, int max_years, double tol);
/* Advance c to the next stop (nothing once it->done). */
saren_status saren_spinup_iter_next(saren_climate *c, saren_spinup_iter *it, saren_error *err);

/* Errors of rec against ref. V: max |V - V_ref| / max V_ref over all samples, and over
 * the samples at which the layer is in the same phase in both runs (a sample between
 * the two runs' times of one switch carries that switch's timing difference, which
 * the event errors measure: with a jump of V at deliquescence it is the jump's size).
 * Events pair up within 0.2 deg of Ls (under half a sol); unpaired ones are switches
 * that happen in one run only. */
typedef struct saren_climate_errors {
  double vmax1, vmax5;       /* the reference's largest V [m^3] (the errors' unit when > 0) */
  double v1, v5;             /* all samples */
  int off1, off5;            /* samples off by more than 1 % of that maximum */
  double v1_same, v5_same;   /* samples where the phases agree */
  int straddle1, straddle5;  /* samples where they differ */
  double ls_dry, ls_wet;     /* max |ΔLs| of paired drying / wetting events [deg] */
  double t1, t5;             /* max |ΔT| [K] over all samples */
  double rh1, rh5;           /* max |ΔRH| / RH_ref over the samples with RH_ref > 1e-3 (relative) */
  int unmatched;             /* events of either kind and depth without a partner */
} saren_climate_errors;

saren_climate_errors saren_climate_compare(const saren_year_record *rec, const saren_year_record *ref);

#endif
