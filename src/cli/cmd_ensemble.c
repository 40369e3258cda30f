/* saren ensemble — table-mode seasons over a site list x uncertain inputs
 * (docs/ensemble.md). Every `saren season` key of the config or the command
 * line applies to every member; ensemble.inputN = "KEY DIST ..." makes KEY
 * uncertain (a season key or a site-file key). Members are sampled by Sobol
 * (gsl_qrng_sobol) or Latin hypercube, run by OpenMP threads or MPI ranks,
 * journalled as they finish (resumable) and written in member order. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ensemble_cli.h"
#include "spin_cache.h"

static int g_rank; /* MPI rank: only rank 0 speaks */

static int ens_error(const cli_args *a, const char *msg) {
  if (g_rank == 0) cli_error(a, msg);
  return 1;
}

static void key_origin(const cli_args *a, const char *key, char *where, size_t cap) {
  cli_key_origin(a, key, where, cap);
}

static const char *cf_units(const char *u) {
  if (!u || !u[0]) return "1";
  if (strcmp(u, "deg") == 0) return "degree";
  if (strcmp(u, "m^3") == 0) return "m3";
  if (strcmp(u, "kg m^-3") == 0) return "kg m-3";
  return u;
}

/* ensemble.site_overrides: "key=value" words, each a site-file key, checked against every site file */
static int parse_fixed(ens_ctx *E, const char *text, const char *where) {
  char buf[SAREN_STR_MAX], msg[2048], *save = NULL;
  snprintf(buf, sizeof buf, "%s", text);
  E->nfixed = 0;
  for (char *w = strtok_r(buf, " \t,", &save); w; w = strtok_r(NULL, " \t,", &save)) {
    const char *why = NULL;
    if (E->nfixed == ENS_MAX_FIXED) why = "more than 16 entries";
    else if (!strchr(w, '=')) why = "an entry is not key=value";
    else if (!cli_is_site_key(w)) why = "not a site-file key (site., surface., atmosphere., salt.); season keys go in the config";
    else if (strlen(w) >= sizeof E->fixed[0]) why = "an entry is too long";
    if (why) {
      snprintf(msg, sizeof msg, "%s: key 'ensemble.site_overrides': '%s': %s", where, w, why);
      return ens_error(E->a, msg);
    }
    snprintf(E->fixed[E->nfixed++], sizeof E->fixed[0], "%s", w);
  }
  for (int s = 0; s < E->nsites; s++) {
    char *ovp[ENS_MAX_FIXED];
    for (int i = 0; i < E->nfixed; i++) ovp[i] = E->fixed[i];
    saren_site site;
    saren_error err = {0};
    if (E->nfixed && saren_site_load(E->sites[s].path, E->nfixed, ovp, &site, &err)) {
      snprintf(msg, sizeof msg, "%s: key 'ensemble.site_overrides': %s", where, err.msg);
      return ens_error(E->a, msg);
    }
    if (E->nfixed) saren_site_free(&site);
  }
  return 0;
}

/* classify and check input i against the season keys and every site file */
static int check_input(ens_ctx *E, int i, const saren_key *keys, int nk, const char *where, const char *kname) {
  saren_ens_input *in = &E->inputs[i];
  char msg[2048];
  for (int k = 0; k < nk; k++) {
    if (strcmp(keys[k].name, in->key) != 0) continue;
    if (keys[k].type != SAREN_KEY_DOUBLE && keys[k].type != SAREN_KEY_INT) {
      snprintf(msg, sizeof msg, "%s: key '%s': '%s' is not a number key, it cannot be sampled", where, kname, in->key);
      return ens_error(E->a, msg);
    }
    double lo = in->dist == SAREN_ENS_LIST ? in->values.v[0] : in->lo, hi = in->dist == SAREN_ENS_LIST ? lo : in->hi;
    for (int j = 0; in->dist == SAREN_ENS_LIST && j < in->values.n; j++) { lo = fmin(lo, in->values.v[j]); hi = fmax(hi, in->values.v[j]); }
    if (lo < keys[k].min || hi > keys[k].max) {
      snprintf(msg, sizeof msg, "%s: key '%s': range %g..%g of '%s' leaves its allowed %g..%g", where, kname, lo, hi, in->key, keys[k].min, keys[k].max);
      return ens_error(E->a, msg);
    }
    E->input_is_int[i] = keys[k].type == SAREN_KEY_INT;
    E->input_units[i] = cf_units(keys[k].unit);
    return 0;
  }
  if (!cli_is_site_key(in->key)) {
    snprintf(msg, sizeof msg, "%s: key '%s': unknown key '%s' (a saren season key or a site-file key)", where, kname, in->key);
    return ens_error(E->a, msg);
  }
  E->input_is_site[i] = 1;
  E->input_units[i] = "1";
  double probe[2] = {in->dist == SAREN_ENS_LIST ? in->values.v[0] : in->lo, in->dist == SAREN_ENS_LIST ? in->values.v[in->values.n - 1] : in->hi};
  for (int s = 0; s < E->nsites; s++)
    for (int p = 0; p < 2; p++) {
      char ov[200], *ovp[1] = {ov};
      snprintf(ov, sizeof ov, "%s=%.17g", in->key, probe[p]);
      saren_site site;
      saren_error err = {0};
      if (saren_site_load(E->sites[s].path, 1, ovp, &site, &err)) {
        snprintf(msg, sizeof msg, "%s: key '%s': %s", where, kname, err.msg);
        return ens_error(E->a, msg);
      }
      saren_site_free(&site);
    }
  return 0;
}

/* ensemble.sites: the site files, their names and observations (climate/X.ini -> climate/X_obs.ini) */
static int load_sites(ens_ctx *E, const char *list, const char *where) {
  char buf[4 * SAREN_STR_MAX], msg[2048], *save = NULL;
  snprintf(buf, sizeof buf, "%s", list);
  E->nsites = 0;
  for (char *t = strtok_r(buf, " ,\t", &save); t; t = strtok_r(NULL, " ,\t", &save)) {
    if (E->nsites == SAREN_ENS_MAX_SITES) {
      snprintf(msg, sizeof msg, "%s: key 'ensemble.sites': more than %d sites", where, SAREN_ENS_MAX_SITES);
      return ens_error(E->a, msg);
    }
    saren_ens_site *S = &E->sites[E->nsites++];
    memset(S, 0, sizeof *S);
    snprintf(S->path, sizeof S->path, "%s", t);
    saren_site site;
    saren_error err = {0};
    if (saren_site_load(S->path, 0, NULL, &site, &err)) {
      snprintf(msg, sizeof msg, "%s: key 'ensemble.sites': %s", where, err.msg);
      return ens_error(E->a, msg);
    }
    snprintf(S->name, sizeof S->name, "%s", site.name);
    saren_site_free(&site);
    size_t n = strlen(S->path);
    if (n > 4 && strcmp(S->path + n - 4, ".ini") == 0) {
      char stem[SAREN_STR_MAX];
      snprintf(stem, sizeof stem, "%.*s", (int)(n - 4), S->path);
      snprintf(S->obs_path, sizeof S->obs_path, "%.240s_obs.ini", stem);
      FILE *f = fopen(S->obs_path, "r");
      if (f) {
        fclose(f);
        if (saren_obs_load(&S->obs, S->obs_path, &err)) {
          snprintf(msg, sizeof msg, "%s: %s", S->obs_path, err.msg);
          return ens_error(E->a, msg);
        }
        S->have_obs = 1;
        double *ls[3] = {&S->obs.onset_ls, &S->obs.stop_ls, &S->obs.fade_ls}, *sd[3] = {&S->obs.onset_sd, &S->obs.stop_sd, &S->obs.fade_sd};
        for (int k = 0; k < 3; k++)
          if (!isnan(*ls[k]) && isnan(*sd[k])) *sd[k] = E->obs_sd; /* NaN (the default): the date is not scored */
      } else {
        S->obs_path[0] = '\0'; /* no observations: a prediction */
      }
    }
  }
  if (E->nsites == 0) {
    snprintf(msg, sizeof msg, "%s: key 'ensemble.sites': no site file given (e.g. climate/palikir.ini)", where);
    return ens_error(E->a, msg);
  }
  return 0;
}

/* the config hash: the effective config (minus where results go) and the site and observation files' bytes */
static uint64_t config_hash(const ens_ctx *E, const char *dump) {
  uint64_t h = SAREN_ENS_HASH0;
  const char *p = dump;
  while (*p) {
    const char *e = strchr(p, '\n');
    size_t n = e ? (size_t)(e - p + 1) : strlen(p);
    if (strncmp(p, "ensemble.output", 15) && strncmp(p, "ensemble.journal", 16) && strncmp(p, "ensemble.threads", 16) &&
        strncmp(p, "ensemble.reuse_spinup", 21) && strncmp(p, "run.output", 10)) /* none changes a result */
      h = saren_ens_hash(h, p, n);
    p += n;
  }
  for (int s = 0; s < E->nsites; s++) {
    const char *files[2] = {E->sites[s].path, E->sites[s].have_obs ? E->sites[s].obs_path : NULL};
    for (int f = 0; f < 2 && files[f]; f++) {
      FILE *fp = fopen(files[f], "rb");
      char b[4096];
      size_t n;
      while (fp && (n = fread(b, 1, sizeof b, fp)) > 0) h = saren_ens_hash(h, b, n);
      if (fp) fclose(fp);
    }
  }
  return h;
}

typedef struct ens_keys {
  char site_list[SAREN_STR_MAX];
  char site_fixed[SAREN_STR_MAX];
  char input_spec[SAREN_ENS_MAX_INPUTS][SAREN_STR_MAX];
  char input_name[SAREN_ENS_MAX_INPUTS][32];
  int seed;
  saren_key keys[SEASON_MAX_KEYS + 8 + SAREN_ENS_MAX_INPUTS];
  int nk, nseason;
} ens_keys;

static void make_keys(ens_ctx *E, ens_keys *K) {
  saren_key own[] = {
      {"ensemble.sites", SAREN_KEY_STRING, K->site_list, 0, 0, NULL, "", "site files, separated by spaces or commas (observations: climate/<site>_obs.ini when present)", 0},
      {"ensemble.members", SAREN_KEY_INT, &E->members, 1, 1e7, NULL, "", "number of members", 0},
      {"ensemble.sampler", SAREN_KEY_ENUM, &E->sampler, 0, 0, "sobol|lhs", "", "Sobol sequence (gsl_qrng_sobol) or Latin hypercube (gsl_rng mt19937)", 0},
      {"ensemble.seed", SAREN_KEY_INT, &K->seed, 1, 2147483647, NULL, "", "ensemble seed: the Latin hypercube and each member's seed", 0},
      {"ensemble.output", SAREN_KEY_STRING, E->output, 0, 0, NULL, "", "output NetCDF file", 0},
      {"ensemble.journal", SAREN_KEY_STRING, E->journal, 0, 0, NULL, "", "resumable journal (empty: <output>.journal)", 0},
      {"ensemble.threads", SAREN_KEY_INT, &E->threads, 0, 1024, NULL, "", "OpenMP threads without MPI (0: all cores)", 0},
      {"ensemble.member_time_limit", SAREN_KEY_DOUBLE, &E->time_limit, 0, 1e9, NULL, "s",
       "CPU seconds a member may take over all its sites; then it is stopped and recorded as failed (0: no limit)", 0},
      {"ensemble.reuse_spinup", SAREN_KEY_BOOL, &E->reuse_spinup, 0, 0, NULL, "",
       "reuse a climate spin-up for later members of the same climate in this process or rank (the same bits)", 0},
      {"ensemble.site_overrides", SAREN_KEY_STRING, K->site_fixed, 0, 0, NULL, "",
       "site-file keys set for every member and site, separated by spaces (e.g. 'salt.name=Ca(ClO4)2 atmosphere.mixing_height=3e3')", 0},
      {"ensemble.obs_sd", SAREN_KEY_DOUBLE, &E->obs_sd, 0, 180, NULL, "deg", "uncertainty given to observed dates that have none (NaN: such dates are not scored)", 0},
  };
  int n = (int)(sizeof own / sizeof own[0]);
  memcpy(K->keys, own, sizeof own);
  for (int i = 0; i < SAREN_ENS_MAX_INPUTS; i++) {
    snprintf(K->input_name[i], sizeof K->input_name[i], "ensemble.input%d", i + 1);
    K->keys[n++] = (saren_key){K->input_name[i], SAREN_KEY_STRING, K->input_spec[i], 0, 0, NULL, "",
                               i == 0 ? "an uncertain input: 'KEY uniform MIN MAX', 'KEY log-uniform MIN MAX' or 'KEY list A B ...' (KEY: a season or site-file key)" : "another uncertain input", 0};
  }
  K->nseason = season_keys(&E->base, K->keys + n);
  K->nk = n + K->nseason;
}

/* config, inputs, sites, checks and samples, before any long work or any file */
static int setup(ens_ctx *E, ens_keys *K, int nranks, char **dump) {
  const cli_args *a = E->a;
  saren_error err = {0};
  if (saren_config_load(K->keys, K->nk, a->config, a->noverrides, a->overrides, &err)) return ens_error(a, err.msg);
  E->seed = (unsigned long)K->seed;
  char where[SAREN_STR_MAX + 64], msg[2048];
  key_origin(a, "ensemble.sites", where, sizeof where);
  if (load_sites(E, K->site_list, where)) return 1;
  key_origin(a, "ensemble.site_overrides", where, sizeof where);
  if (parse_fixed(E, K->site_fixed, where)) return 1;
  E->ninputs = 0;
  for (int i = 0; i < SAREN_ENS_MAX_INPUTS; i++) {
    if (!K->input_spec[i][0]) continue;
    key_origin(a, K->input_name[i], where, sizeof where);
    if (saren_ens_input_parse(&E->inputs[E->ninputs], K->input_spec[i], &err)) {
      snprintf(msg, sizeof msg, "%s: key '%s': %s", where, K->input_name[i], err.msg);
      return ens_error(a, msg);
    }
    if (check_input(E, E->ninputs, K->keys + (K->nk - K->nseason), K->nseason, where, K->input_name[i])) return 1;
    E->ninputs++;
  }
  if (E->ninputs == 0) {
    key_origin(a, "ensemble.input1", where, sizeof where);
    snprintf(msg, sizeof msg, "%s: key 'ensemble.input1': no uncertain input: give ensemble.input1 = 'KEY uniform MIN MAX' (or log-uniform, list)", where);
    return ens_error(a, msg);
  }
  if (nranks > 1 && nranks - 1 > E->members) {
    key_origin(a, "ensemble.members", where, sizeof where);
    snprintf(msg, sizeof msg, "%s: key 'ensemble.members': %d members for %d worker ranks (mpirun -np %d; rank 0 schedules): use at most -np %d",
             where, E->members, nranks - 1, nranks, E->members + 1);
    return ens_error(a, msg);
  }
  if (season_tol_check(a, &E->base, msg, sizeof msg)) return ens_error(a, msg);
  if (E->base.source != 0) {
    key_origin(a, "season.source", where, sizeof where);
    snprintf(msg, sizeof msg, "%s: key 'season.source': an ensemble member is a climate season (season.source = climate)", where);
    return ens_error(a, msg);
  }
  key_origin(a, "calibration.table", where, sizeof where);
  if (!E->base.table[0]) {
    snprintf(msg, sizeof msg, "%s: key 'calibration.table' is required: a theta_c(V), theta_r(V) table written by saren calibrate", where);
    return ens_error(a, msg);
  }
  if (saren_calib_read(&E->cal, E->base.table, &err)) {
    snprintf(msg, sizeof msg, "%s: key 'calibration.table': %s", where, err.msg);
    return ens_error(a, msg);
  }
  if (!E->journal[0]) snprintf(E->journal, sizeof E->journal, "%.240s.journal", E->output);
  size_t nv = (size_t)E->members * E->ninputs, nr = (size_t)E->members * E->nsites;
  double *u = malloc(nv * sizeof *u);
  E->values = malloc(nv * sizeof *E->values);
  E->res = malloc(nr * sizeof *E->res);
  E->done = calloc((size_t)E->members, sizeof *E->done);
  if (!u || !E->values || !E->res || !E->done) { free(u); return ens_error(a, "out of memory"); }
  for (size_t i = 0; i < nr; i++) saren_ens_result_clear(&E->res[i]);
  if (saren_ens_sample(E->sampler, E->ninputs, E->members, E->seed, u, &err)) { free(u); return ens_error(a, err.msg); }
  for (int m = 0; m < E->members; m++)
    for (int i = 0; i < E->ninputs; i++) E->values[(size_t)m * E->ninputs + i] = saren_ens_input_value(&E->inputs[i], u[(size_t)m * E->ninputs + i]);
  free(u);
  *dump = saren_config_dump(K->keys, K->nk);
  return *dump ? 0 : ens_error(a, "out of memory");
}

static void summary(const ens_ctx *E) {
  printf("\n%-34s %8s %8s %10s %10s\n", "site", "members", "failed", "any RSL", "reproduced");
  for (int s = 0; s < E->nsites; s++) {
    int failed = 0, any = 0, rep = 0;
    for (int m = 0; m < E->members; m++) {
      const saren_ens_result *r = &E->res[(size_t)m * E->nsites + s];
      failed += r->failed;
      any += !r->failed && r->max_length > 0;
      saren_ens_score sc;
      if (E->sites[s].have_obs) { saren_ens_score_compute(r, &E->sites[s].obs, &sc); rep += sc.reproduced == 1; }
    }
    char rs[32];
    if (E->sites[s].have_obs) snprintf(rs, sizeof rs, "%d", rep); else snprintf(rs, sizeof rs, "no obs");
    printf("%-34.34s %8d %8d %10d %10s\n", E->sites[s].name, E->members, failed, any, rs);
  }
}

static int finish(ens_ctx *E, const char *dump) {
  saren_ens_output o = {.path = E->output, .argc = E->a->argc, .argv = E->a->argv, .config_text = dump,
                        .sampler_name = E->sampler == SAREN_ENS_SOBOL ? "sobol (gsl_qrng_sobol)" : "latin hypercube (gsl_rng_mt19937)",
                        .seed = E->seed, .nmembers = E->members, .ninputs = E->ninputs, .nsites = E->nsites,
                        .inputs = E->inputs, .input_units = E->input_units, .values = E->values, .sites = E->sites, .res = E->res,
                        .cal = &E->cal};
  saren_error err = {0};
  if (saren_ens_write(&o, &err)) return ens_error(E->a, err.msg);
  summary(E);
  printf("wrote %s (journal %s)\n", E->output, E->journal);
  return 0;
}

int cmd_ensemble(const cli_args *a) {
  static ens_ctx E;
  static ens_keys K;
  memset(&E, 0, sizeof E);
  memset(&K, 0, sizeof K);
  E.a = a;
  season_cfg_init(&E.base);
  E.members = 16;
  E.obs_sd = NAN;
  E.reuse_spinup = 1;
  K.seed = 1;
  snprintf(E.output, sizeof E.output, "runs/out/ensemble.nc");
  make_keys(&E, &K);
  if (a->help) {
    cli_help(a, "runs/ensemble_<name>.ini [section.key=value ...]",
             "Runs table-mode seasons (climate included) for every member (a sample of the uncertain inputs)\n"
             "at every site; writes onset, stop, fade Ls, pulses, V windows and the scores against each\n"
             "site's observations to NetCDF (docs/ensemble.md). Under mpirun, rank 0 schedules the others.\n"
             "Report: tools/ensemble_report.py <output.nc>.",
             K.keys, K.nk);
    return 0;
  }
  int size = 1, mpi = ens_mpi_init(&g_rank, &size);
  char *dump = NULL;
  int rc = setup(&E, &K, size, &dump);
  saren_error err = {0};
  if (!rc && g_rank == 0) {
    char msg[SAREN_STR_MAX + 64];
    if (cli_ensure_parent_dir_key("ensemble.output", E.output, msg, sizeof msg) ||
        cli_ensure_parent_dir_key("ensemble.journal", E.journal, msg, sizeof msg))
      rc = ens_error(a, msg);
    else if (!(E.jr = saren_ens_journal_open(E.journal, config_hash(&E, dump), E.members, E.nsites, E.done, E.res, &E.ndone, &err)))
      rc = ens_error(a, err.msg);
    err.msg[0] = '\0'; /* said */
  }
  char cwarn[SAREN_STR_MAX + 200];
  if (!rc && g_rank == 0 && saren_calib_seed_warning(&E.cal, cwarn, sizeof cwarn)) /* after every check: bad input stays one line */
    fprintf(stderr, "saren ensemble: warning: %s\n", cwarn);
  if (mpi) rc = ens_mpi_bcast_int(rc); /* every rank learns whether rank 0 could open its journal */
  /* spin-ups kept per process: 8 climates of ~5 MB each (state and the last year's sol/4 samples) */
  if (!rc && E.reuse_spinup && !(E.spin = spin_cache_create(8))) rc = ens_error(a, "out of memory (ensemble.reuse_spinup)");
  if (!rc) rc = (mpi && size > 1) ? ens_run_mpi(&E, g_rank, size, &err) : (g_rank == 0 ? ens_run_local(&E, &err) : 0);
  if (rc && err.msg[0]) ens_error(a, err.msg);
  if (!rc && E.spin && (g_rank > 0 || !(mpi && size > 1))) { /* per computing process (rank) */
    long hits, misses;
    spin_cache_counts(E.spin, &hits, &misses);
    if (mpi && size > 1) printf("saren ensemble: rank %d: spin-ups reused %ld, computed %ld\n", g_rank, hits, misses);
    else printf("saren ensemble: spin-ups reused %ld, computed %ld (ensemble.reuse_spinup)\n", hits, misses);
  }
  if (!rc && g_rank == 0) rc = finish(&E, dump);
  spin_cache_free(E.spin);
  saren_ens_journal_close(E.jr);
  free(dump);
  free(E.values); free(E.res); free(E.done);
  if (E.cal.n) saren_calib_free(&E.cal);
  if (mpi) ens_mpi_finalize();
  return rc;
}
