/* climate_sweep.c — `saren bench climate [SITE.ini] bench.mode=sweep`: the
 * speed-against-error study of docs/climate-numerics.md, regenerable.
 *
 * Start state: a sol-mean spin-up year then 10 diurnal sols (not timed). Every
 * run then integrates bench.sols sols with diurnal forcing from that state,
 * sampling V at 1 and 5 cm every run.output_interval and recording the Ls of
 * the drying events of the layers holding 1 and 5 cm. Errors are against a
 * CVODE band run at bench.ref_rtol: max |V − V_ref| / max V_ref, and the
 * largest |ΔLs| between matched drying events. Runs:
 *   CVODE band, rtol 1e-3 … 1e-8 (atol = bench.atol_ratio × rtol, 0.1 by default);
 *   CVODE dense at 1e-4 and 1e-6;
 *   sol-mean forcing (CVODE band, default rtol) against the diurnal reference;
 *   GSL odeiv2 msbdf (dense DQ Jacobian) and rkf45, capped at bench.cap seconds.
 * GSL has no root finding: phases are switched at the end of the step in which
 * a root function changed sign (event times within one step), then the stepper
 * is reset. */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "climate_keys.h"

static void line(const char *method, double rtol, const saren_year_record *r, const saren_year_record *ref, double span,
                 const char *note) {
  saren_climate_errors e = saren_climate_compare(r, ref);
  double frac = (r->t_reached - (ref->t_reached - span)) / span;
  printf("%-14s %8.0e %9.3f %9.3f %9ld %10.3g %10.3g %10.3g %10.3g %5d %5d %9.3g %9.3g %5d  %s", method, rtol, r->wall_s,
         r->cpu_s, r->stats.steps, 100 * e.v1, 100 * e.v5, 100 * e.v1_same, 100 * e.v5_same, e.straddle1, e.straddle5,
         e.ls_dry, e.ls_wet, e.unmatched, note ? note : "");
  if (frac < 0.999) printf(" (capped: reached %.1f %% of the span; errors count the unreached part as 0; extrapolated cpu s per site year %.3g)", 100 * frac, r->cpu_s / frac * (SAREN_MARS_YEAR_S / span));
  printf("\n");
  fflush(stdout);
}

/* Start state of the sweep for a model def (exchange model, grid): a sol-mean year,
 * then 10 diurnal sols (malloc'ed state and phases; returns 1 with err set on failure). */
int climate_sweep_start(const climate_opts *o, const saren_climate_def *base, double **yo, signed char **pho, int *no,
                        int *No, double *t0, double *ls0, saren_error *err) {
  const double sol = SAREN_MARS_SOL_S;
  saren_climate_def d0 = *base;
  d0.forcing = SAREN_FORCING_SOL_MEAN;
  saren_climate *c = saren_climate_create(&o->site, &d0, err);
  if (!c || saren_climate_advance(c, SAREN_MARS_YEAR_S, err) != SAREN_OK) {
    saren_climate_destroy(c);
    return 1;
  }
  int n = saren_climate_state_length(c), N = saren_climate_layers(c);
  double *y = malloc(sizeof(double) * (size_t)n);
  signed char *ph = malloc((size_t)N);
  if (!y || !ph) {
    free(y);
    free(ph);
    saren_climate_destroy(c);
    saren_fail(err, SAREN_ENOMEM, "sweep: out of memory");
    return 1;
  }
  memcpy(y, saren_climate_state(c), sizeof(double) * (size_t)n);
  saren_climate_profiles(c, NULL, NULL, NULL, ph);
  saren_climate_destroy(c);
  saren_climate_def dd = *base;
  dd.forcing = SAREN_FORCING_DIURNAL;
  dd.t_start = SAREN_MARS_YEAR_S;
  c = saren_climate_create(&o->site, &dd, err);
  if (!c || saren_climate_set_state(c, y, ph, err) || saren_climate_advance(c, SAREN_MARS_YEAR_S + 10 * sol, err)) {
    saren_climate_destroy(c);
    free(y);
    free(ph);
    return 1;
  }
  memcpy(y, saren_climate_state(c), sizeof(double) * (size_t)n);
  saren_climate_profiles(c, NULL, NULL, NULL, ph);
  *t0 = saren_climate_time(c);
  *ls0 = saren_climate_ls(c);
  saren_climate_destroy(c);
  *yo = y;
  *pho = ph;
  *no = n;
  *No = N;
  return 0;
}

/* A sweep row whose model differs from the reference's (grid, exchange model): its own
 * start state from `base` (start_state), then the span with `run`; an error is printed
 * in the row's place. */
static void own_start_row(const climate_opts *o, const saren_climate_def *base, const saren_climate_def *run, double dt,
                          double span, const saren_year_record *ref, const char *name, const char *note) {
  saren_error err = {0};
  double *y = NULL, t0, ls0;
  signed char *ph = NULL;
  int n, N;
  saren_year_record r;
  if (climate_sweep_start(o, base, &y, &ph, &n, &N, &t0, &ls0, &err) || saren_climate_run_span(&o->site, run, t0, y, ph, dt, span, &r, &err))
    printf("%s: %s\n", name, err.msg);
  else {
    line(name, run->rtol, &r, ref, span, note);
    saren_year_record_free(&r);
  }
  free(y);
  free(ph);
}

int climate_sweep(const cli_args *a, climate_opts *o) {
  saren_error err = {0};
  gsl_set_error_handler_off();
  const double sol = SAREN_MARS_SOL_S, span = o->bench_sols * sol, dt = o->output_interval;
  int n, N;
  double *y = NULL, t0, ls0;
  signed char *ph = NULL;
  if (climate_sweep_start(o, &o->def, &y, &ph, &n, &N, &t0, &ls0, &err)) return cli_error(a, err.msg);
  saren_climate_def dd = o->def;
  dd.forcing = SAREN_FORCING_DIURNAL;
  dd.t_start = SAREN_MARS_YEAR_S;
  printf("sweep: site %s (%s), %d layers, %d sols from Ls %.1f, samples every %.0f s, reference CVODE band rtol %g\n",
         o->site.name, a->config, o->def.layers, o->bench_sols, ls0, dt, o->bench_ref_rtol);
  saren_year_record ref;
  saren_climate_def dr = dd;
  dr.rtol = o->bench_ref_rtol;
  dr.atol = o->bench_ref_rtol / 10;
  dr.switch_tol_factor = 1.0; /* the reference keeps its tolerances after every switch */
  dr.dry_tol_factor = 1.0;    /* and while the column is dry */
  dr.t_start = t0;
  if (saren_climate_run_span(&o->site, &dr, t0, y, ph, dt, span, &ref, &err)) {
    free(y);
    free(ph);
    return cli_error(a, err.msg);
  }
  double vmax1 = 0, vmax5 = 0;
  for (int i = 0; i < ref.n; i++) {
    if (ref.v1[i] > vmax1) vmax1 = ref.v1[i];
    if (ref.v5[i] > vmax5) vmax5 = ref.v5[i];
  }
  printf("reference: %.2f s wall, %.2f s cpu, %ld steps, %d + %d drying and %d + %d wetting events at 1/5 cm, max V "
         "%.3g / %.3g m^3 at 1/5 cm, %ld phase switches\n",
         ref.wall_s, ref.cpu_s, ref.stats.steps, ref.dry1.n, ref.dry5.n, ref.wet1.n, ref.wet5.n, vmax1, vmax5,
         ref.stats.phase_switches);
  printf("(errV: all samples; errVs: samples in the reference's phase; strad: samples in another phase, i.e. between "
         "the two runs' times of a switch)\n");
  printf("%-14s %8s %9s %9s %9s %10s %10s %10s %10s %5s %5s %9s %9s %5s\n", "method", "rtol", "wall_s", "cpu_s", "steps",
         "errV1cm_%", "errV5cm_%", "errVs1cm_%", "errVs5cm_%", "strd1", "strd5", "errLsDry", "errLsWet", "unmat");
  static const double rt[] = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
  for (int k = 0; k < 6; k++) {
    saren_year_record r;
    saren_climate_def dk = dd;
    dk.rtol = rt[k];
    dk.atol = rt[k] * o->bench_atol_ratio;
    if (saren_climate_run_span(&o->site, &dk, t0, y, ph, dt, span, &r, &err)) { printf("cvode-band %g: %s\n", rt[k], err.msg); continue; }
    line("cvode-band", rt[k], &r, &ref, span, NULL);
    saren_year_record_free(&r);
  }
  static const double rd[] = {1e-4, 1e-6};
  for (int k = 0; k < 2; k++) {
    saren_year_record r;
    saren_climate_def dk = dd;
    dk.rtol = rd[k];
    dk.atol = rd[k] * o->bench_atol_ratio;
    dk.solver = SAREN_SOLVER_DENSE;
    if (saren_climate_run_span(&o->site, &dk, t0, y, ph, dt, span, &r, &err)) { printf("cvode-dense %g: %s\n", rd[k], err.msg); continue; }
    line("cvode-dense", rd[k], &r, &ref, span, NULL);
    saren_year_record_free(&r);
  }
  /* coarser grids (3/4 and 1/2 of the layers; same top layer and depth), from their own
   * start states, at the default tolerances: the cost and the error of fewer layers
   * (run with run.layers=64 for the error of the default 32-layer grid) */
  const int coarse[] = {(3 * o->def.layers) / 4, o->def.layers / 2};
  for (int k = 0; k < 2 && coarse[k] >= 3; k++) {
    saren_climate_def dk = o->def;
    dk.layers = coarse[k];
    dk.forcing = SAREN_FORCING_DIURNAL;
    char name[32];
    snprintf(name, sizeof name, "band-%d-layers", coarse[k]);
    own_start_row(o, &dk, &dk, dt, span, &ref, name, "(coarser grid, from its own spin-up)");
  }
  {
    /* the other exchange model, from its own start state, at the reference tolerance:
     * the difference of the two models (not a numerical error) */
    int other = o->def.exchange == SAREN_EXCHANGE_KINETIC ? SAREN_EXCHANGE_EQUILIBRIUM : SAREN_EXCHANGE_KINETIC;
    saren_climate_def base = o->def, dk = dd;
    base.exchange = dk.exchange = other;
    dk.rtol = o->bench_ref_rtol;
    dk.atol = o->bench_ref_rtol / 10;
    own_start_row(o, &base, &dk, dt, span, &ref, other == SAREN_EXCHANGE_KINETIC ? "kinetic-exch" : "equilib-exch",
                  "(the other exchange model, from its own spin-up)");
  }
  {
    saren_year_record r;
    saren_climate_def dk = dd;
    dk.forcing = SAREN_FORCING_SOL_MEAN;
    if (saren_climate_run_span(&o->site, &dk, t0, y, ph, dt, span, &r, &err)) printf("sol-mean: %s\n", err.msg);
    else { line("sol-mean", dk.rtol, &r, &ref, span, "(sol-averaged insolation)"); saren_year_record_free(&r); }
  }
  {
    saren_year_record r;
    saren_climate_def dk = dd;
    for (int k = 0; k < 2; k++) {
      dk.rtol = rd[k];
      dk.atol = rd[k] * o->bench_atol_ratio;
      int rc = saren_climate_run_gsl(&o->site, &dk, t0, y, ph, dt, span, SAREN_GSL_MSBDF, o->bench_cap_s, &r, &err);
      if (rc == 1) printf("gsl-msbdf %g: %s\n", rd[k], err.msg);
      else line("gsl-msbdf", rd[k], &r, &ref, span, "(dense DQ Jacobian)");
      saren_year_record_free(&r);
    }
    dk.rtol = 1e-4;
    dk.atol = 1e-5;
    int rc = saren_climate_run_gsl(&o->site, &dk, t0, y, ph, dt, span, SAREN_GSL_RKF45, o->bench_cap_s, &r, &err);
    if (rc == 1) printf("gsl-rkf45: %s\n", err.msg);
    else line("gsl-rkf45", dk.rtol, &r, &ref, span, "(explicit)");
    saren_year_record_free(&r);
  }
  saren_year_record_free(&ref);
  free(y);
  free(ph);
  return 0;
}
