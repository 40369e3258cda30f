/* Restart files of `saren climate` and `saren season` (restart_climate.h):
 * checkpoints on model time, the climate column's state, the climate output's
 * records so far. The file format, the checks that tie a file to its run and
 * the named-array I/O are restart.c's. */
#include "restart_climate.h"

#include <errno.h>
#include <math.h>
#include <netcdf.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "saren/orbit.h"

static volatile sig_atomic_t ckpt_sigterm = 0;
static void on_sigterm(int sig) { (void)sig; ckpt_sigterm = 1; }

int cli_ckpt_keys(cli_restart_opts *o, saren_key *keys, int n) {
  return cli_restart_keys_in(o, keys, n, 1e6, "sols",
                             "a checkpoint every this many sols of model time: the state goes to <stem>.restart.nc and "
                             "SIGTERM stops the run there; 0 = off (docs/visualisation.md)");
}

/* "<path without .nc>_records.nc" */
static void records_path(const char *state, char *out, size_t len) {
  size_t n = strlen(state);
  if (n > 3 && strcmp(state + n - 3, ".nc") == 0) n -= 3;
  snprintf(out, len, "%.*s_records.nc", (int)n, state);
}

int cli_ckpt_open(cli_ckpt *k, const cli_restart_opts *o, const char *cmd, const char *output, const char *config_text,
                  char *msg, size_t len) {
  memset(k, 0, sizeof *k);
  if (cli_restart_open(&k->r, o, cmd, output, config_text, 1, 0, msg, len)) return 1;
  if (!k->r) return 0;
  double every = o->every * SAREN_MARS_SOL_S;
  if (cli_restart_loaded(k->r)) {
    saren_state_io io;
    saren_error err = {0};
    double filed[2] = {NAN, NAN};
    cli_restart_io(k->r, &io);
    if (io.f64(io.user, "checkpoint_period", 2, filed, &err)) {
      snprintf(msg, len, "%s", err.msg);
      cli_ckpt_close(k);
      return 1;
    }
    if (o->every > 0 && filed[0] != every) {
      snprintf(msg, len, "key 'run.restart_every': %d sols, the file's checkpoints are every %.6g sols (they are part "
               "of the numerics: give the same or 0)", o->every, filed[0] / SAREN_MARS_SOL_S);
      cli_ckpt_close(k);
      return 1;
    }
    every = filed[0];
    k->next = filed[1]; /* the checkpoint after the file's */
    k->resumed = 1;
    records_path(o->file, k->resume_records, sizeof k->resume_records);
  }
  k->period = every;
  if (!k->resumed) k->next = INFINITY; /* set by the first cli_ckpt_due */
  records_path(cli_restart_path(k->r), k->records, sizeof k->records);
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_sigterm;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, NULL);
  return 0;
}

void cli_ckpt_close(cli_ckpt *k) {
  cli_restart_free(k->r);
  k->r = NULL;
}

int cli_ckpt_due(cli_ckpt *k, double t) {
  if (!k->r || !(k->period > 0)) return 0;
  double next = (floor(t / k->period) + 1.0) * k->period; /* the multiple after t */
  if (isinf(k->next)) { k->next = next; return 0; } /* the run's (or the resumed run's) first stop */
  if (t < k->next) return 0;
  k->next = next;
  return 1;
}

int cli_ckpt_sigterm(const cli_ckpt *k) { return k->r && ckpt_sigterm; }

void cli_ckpt_io(cli_ckpt *k, saren_state_io *io) { cli_restart_io(k->r, io); }

saren_status cli_ckpt_commit(cli_ckpt *k, saren_error *err) {
  saren_state_io io;
  cli_restart_io(k->r, &io);
  double pn[2] = {k->period, k->next};
  saren_status st = io.f64(io.user, "checkpoint_period", 2, pn, err);
  return st ? st : cli_restart_commit(k->r, err);
}

void cli_ckpt_loaded(cli_ckpt *k) { cli_restart_loaded_done(k->r); }

/* ---- the climate column ---- */

#define STATS_N 19

static void stats_pack(const saren_climate_stats *s, double *d) {
  const double v[STATS_N] = {s->steps, s->rhs_evals, s->rhs_evals_jac, s->jac_evals, s->lin_setups, s->err_test_fails,
                             s->nonlin_iters, s->nonlin_fails, s->root_evals, s->root_events, s->phase_switches,
                             s->reinits, s->forcing_restarts, s->recoveries, s->nvars, s->mu, s->ml,
                             s->stiffness_ratio, 0.0};
  memcpy(d, v, sizeof v);
}

static void stats_unpack(const double *d, saren_climate_stats *s) {
  s->steps = (long)d[0]; s->rhs_evals = (long)d[1]; s->rhs_evals_jac = (long)d[2]; s->jac_evals = (long)d[3];
  s->lin_setups = (long)d[4]; s->err_test_fails = (long)d[5]; s->nonlin_iters = (long)d[6];
  s->nonlin_fails = (long)d[7]; s->root_evals = (long)d[8]; s->root_events = (long)d[9];
  s->phase_switches = (long)d[10]; s->reinits = (long)d[11]; s->forcing_restarts = (long)d[12];
  s->recoveries = (long)d[13]; s->nvars = (int)d[14]; s->mu = (int)d[15]; s->ml = (int)d[16];
  s->stiffness_ratio = d[17];
}

saren_status cli_climate_stats_io(const char *name, saren_climate_stats *s, const saren_state_io *io, saren_error *err) {
  double d[STATS_N];
  stats_pack(s, d);
  saren_status st = io->f64(io->user, name, STATS_N, d, err);
  if (!st && io->loading) stats_unpack(d, s);
  return st;
}

saren_status cli_climate_save(const saren_climate *c, const saren_state_io *io, saren_error *err) {
  const int n = saren_climate_state_length(c), N = saren_climate_layers(c);
  double t = saren_climate_time(c), stats[STATS_N];
  saren_climate_stats s = saren_climate_get_stats(c);
  stats_pack(&s, stats);
  signed char *ph = malloc((size_t)N + 1);
  double *liq = malloc(sizeof(double) * (size_t)N + 1);
  if (!ph || !liq) { free(ph); free(liq); return saren_fail(err, SAREN_ENOMEM, "restart: out of memory"); }
  saren_climate_profiles(c, NULL, NULL, NULL, ph);
  saren_climate_liquid_seconds(c, liq);
  saren_status st = io->f64(io->user, "climate_time", 1, &t, err);
  if (!st) st = io->f64(io->user, "climate_state", (size_t)n, (double *)saren_climate_state(c), err);
  if (!st) st = io->u8(io->user, "climate_phase", (size_t)N, (unsigned char *)ph, err);
  if (!st) st = io->f64(io->user, "climate_stats", STATS_N, stats, err);
  /* the running liquid time: in the spin-up too, as liquid_hours are differences of it */
  if (!st) st = io->f64(io->user, "climate_liquid_seconds", (size_t)N, liq, err);
  free(ph);
  free(liq);
  return st;
}

saren_climate *cli_climate_load(const saren_site *site, const saren_climate_def *def, const saren_state_io *io,
                                saren_error *err) {
  double t = NAN, stats[STATS_N];
  if (io->f64(io->user, "climate_time", 1, &t, err)) return NULL;
  saren_climate_def d = *def;
  d.t_start = t;
  saren_climate *c = saren_climate_create(site, &d, err);
  if (!c) return NULL;
  const int n = saren_climate_state_length(c), N = saren_climate_layers(c);
  double *y = malloc(sizeof(double) * (size_t)n + 1), *liq = malloc(sizeof(double) * (size_t)N + 1);
  signed char *ph = malloc((size_t)N + 1);
  saren_status st = y && ph && liq ? SAREN_OK : saren_fail(err, SAREN_ENOMEM, "restart: out of memory");
  if (!st) st = io->f64(io->user, "climate_state", (size_t)n, y, err);
  if (!st) st = io->u8(io->user, "climate_phase", (size_t)N, (unsigned char *)ph, err);
  if (!st) st = io->f64(io->user, "climate_stats", STATS_N, stats, err);
  if (!st) st = io->f64(io->user, "climate_liquid_seconds", (size_t)N, liq, err);
  if (!st) st = saren_climate_set_state(c, y, ph, err);
  if (!st) saren_climate_set_liquid_seconds(c, liq);
  free(y);
  free(liq);
  free(ph);
  if (st) { saren_climate_destroy(c); return NULL; }
  saren_climate_stats s;
  memset(&s, 0, sizeof s);
  stats_unpack(stats, &s);
  saren_climate_set_stats(c, &s);
  return c;
}

saren_status cli_climate_restart_point(saren_climate *c, saren_error *err) {
  const int N = saren_climate_layers(c);
  signed char ph[1024];
  if (N > (int)sizeof ph) return saren_fail(err, SAREN_EINVAL, "restart: %d layers, at most %zu", N, sizeof ph);
  saren_climate_profiles(c, NULL, NULL, NULL, ph);
  return saren_climate_set_state(c, saren_climate_state(c), ph, err);
}

/* ---- the climate output's records ---- */

saren_status cli_ckpt_save_records(cli_ckpt *k, const char *tmp, saren_error *err) {
  char part[sizeof k->records + 32];
  snprintf(part, sizeof part, "%s.tmp.%ld", k->records, (long)getpid());
  FILE *in = fopen(tmp, "rb"), *out = in ? fopen(part, "wb") : NULL;
  int ok = in && out;
  char buf[1 << 16];
  size_t m;
  while (ok && (m = fread(buf, 1, sizeof buf, in)) > 0) ok = fwrite(buf, 1, m, out) == m;
  if (in && ferror(in)) ok = 0;
  if (in) fclose(in);
  if (out && fclose(out) != 0) ok = 0;
  if (ok && rename(part, k->records) != 0) ok = 0;
  if (!ok) {
    int e = errno;
    remove(part);
    return saren_fail(err, SAREN_EIO, "%s: cannot write the records so far: %s", k->records, strerror(e));
  }
  return SAREN_OK;
}

/* Copy records [0, n) of variable v of src into the same-named variable of dst. */
static int copy_var(int src, int v, int dst, size_t n, int tdim, char *why, size_t wlen) {
  char name[NC_MAX_NAME + 1];
  int nd, dims[NC_MAX_VAR_DIMS], dv;
  nc_type type;
  size_t tsize, start[NC_MAX_VAR_DIMS] = {0}, count[NC_MAX_VAR_DIMS], total = n;
  if (nc_inq_var(src, v, name, &type, &nd, dims, NULL) != NC_NOERR) return snprintf(why, wlen, "variable %d unreadable", v), 1;
  if (nd < 1 || dims[0] != tdim) return 0; /* not a record variable */
  if (nc_inq_varid(dst, name, &dv) != NC_NOERR) return snprintf(why, wlen, "variable '%s' is not in this run's output", name), 1;
  if (nc_inq_type(src, type, NULL, &tsize) != NC_NOERR) return snprintf(why, wlen, "type of '%s'", name), 1;
  count[0] = n;
  for (int d = 1; d < nd; d++) {
    if (nc_inq_dimlen(src, dims[d], &count[d]) != NC_NOERR) return snprintf(why, wlen, "shape of '%s'", name), 1;
    total *= count[d];
  }
  void *buf = malloc(total * tsize + 1);
  int rc = !buf || nc_get_vara(src, v, start, count, buf) != NC_NOERR || nc_put_vara(dst, dv, start, count, buf) != NC_NOERR;
  if (rc) snprintf(why, wlen, "cannot copy '%s'", name);
  free(buf);
  return rc;
}

saren_status cli_ckpt_copy_records(cli_ckpt *k, int ncid, long n, double last_time, saren_error *err) {
  const char *path = k->resume_records;
  int src, tdim, tv, nvars;
  size_t have = 0;
  double t = NAN;
  char why[NC_MAX_NAME + 64] = "";
  int s = nc_open(path, NC_NOWRITE, &src);
  if (s != NC_NOERR) return saren_fail(err, SAREN_EINVAL, "key 'run.restart': its records file %s: %s", path, nc_strerror(s));
  size_t last = n > 0 ? (size_t)(n - 1) : 0;
  if (nc_inq_dimid(src, "time", &tdim) != NC_NOERR || nc_inq_dimlen(src, tdim, &have) != NC_NOERR ||
      nc_inq_varid(src, "time", &tv) != NC_NOERR || have < (size_t)n ||
      (n > 0 && (nc_get_var1_double(src, tv, &last, &t) != NC_NOERR || t != last_time)))
    snprintf(why, sizeof why, "it does not hold the %ld records of the state (%zu records)", n, have);
  if (!why[0] && nc_inq_nvars(src, &nvars) != NC_NOERR) snprintf(why, sizeof why, "unreadable");
  for (int v = 0; !why[0] && n > 0 && v < nvars; v++)
    if (copy_var(src, v, ncid, (size_t)n, tdim, why, sizeof why) && !why[0]) snprintf(why, sizeof why, "copy failed");
  nc_close(src);
  if (why[0]) return saren_fail(err, SAREN_EINVAL, "key 'run.restart': its records file %s: %s", path, why);
  return SAREN_OK;
}
