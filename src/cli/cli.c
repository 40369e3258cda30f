/* Argument parsing, error lines, progress: shared by all subcommands. */
#include "cli.h"

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int cli_parse(int argc, char **argv, cli_args *a) {
  memset(a, 0, sizeof *a);
  a->cmd = argv[1];
  a->argc = argc;
  a->argv = argv;
  a->overrides = calloc((size_t)argc + 1, sizeof *a->overrides);
  if (!a->overrides) return 2;
  for (int i = 2; i < argc; i++) {
    const char *s = argv[i];
    if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0) {
      a->help = 1;
    } else if (strcmp(s, "--quiet") == 0 || strcmp(s, "-q") == 0) {
      a->quiet = 1;
      cli_set_quiet(1);
    } else if (s[0] == '-' && s[1] == '-') {
      fprintf(stderr, "saren %s: unknown option '%s' (try --help)\n", a->cmd, s);
      return 2;
    } else if (strchr(s, '=')) {
      a->overrides[a->noverrides++] = argv[i];
    } else if (!a->config) {
      a->config = s;
    } else {
      fprintf(stderr, "saren %s: unexpected argument '%s': only one config file, then section.key=value\n",
              a->cmd, s);
      return 2;
    }
  }
  return 0;
}

double cli_median(double *v, int n) {
  gsl_sort(v, 1, (size_t)n);
  return gsl_stats_median_from_sorted_data(v, 1, (size_t)n);
}

void cli_mean_sd(const double *v, int n, double *mean, double *sd) {
  *mean = n > 0 ? gsl_stats_mean(v, 1, (size_t)n) : NAN;
  *sd = n > 1 ? gsl_stats_sd_m(v, 1, (size_t)n, *mean) : (n == 1 ? 0.0 : NAN);
}

int cli_error(const cli_args *a, const char *msg) {
  if (cli_is_tty()) cli_progress_end();
  fprintf(stderr, "saren %s: %s\n", a->cmd, msg);
  return 1;
}

int cli_load(const cli_args *a, const saren_key *keys, int nkeys) {
  saren_error err = {0};
  if (saren_config_load(keys, nkeys, a->config, a->noverrides, a->overrides, &err) != SAREN_OK)
    return cli_error(a, err.msg);
  return 0;
}

void cli_key_origin(const cli_args *a, const char *key, char *where, size_t cap) {
  size_t n = strlen(key);
  for (int i = a->noverrides - 1; i >= 0; i--)
    if (strncmp(a->overrides[i], key, n) == 0 && a->overrides[i][n] == '=') {
      snprintf(where, cap, "override '%s'", a->overrides[i]);
      return;
    }
  snprintf(where, cap, "%s", a->config ? a->config : "(no config file)");
}

int cli_tol_factor_check(const cli_args *a, const char *key, double factor, double rtol, double atol, char *msg,
                         size_t cap) {
  if (!(factor * fmax(rtol, atol) > SAREN_CLIMATE_TOL_MAX)) return 0;
  char where[SAREN_STR_MAX + 64];
  cli_key_origin(a, key, where, sizeof where);
  snprintf(msg, cap, "%s: key '%s': %g times rtol %g and atol %g must stay <= %g", where, key, factor, rtol, atol,
           SAREN_CLIMATE_TOL_MAX);
  return 1;
}

int cli_tol_factor_phases(const cli_args *a, const char *key, double factor, int pore_ice, int adsorption, char *msg,
                          size_t cap) {
  if (!(factor > 1) || (!pore_ice && !adsorption)) return 0;
  char where[SAREN_STR_MAX + 64];
  cli_key_origin(a, key, where, sizeof where);
  snprintf(msg, cap, "%s: key '%s': %g is not for a column with %s (not checked there; a spin-up at 100x failed "
           "with CV_TOO_MUCH_WORK in 3 of 8 study members): use 1 (docs/climate-numerics.md)", where, key, factor,
           pore_ice ? "pore ice (ice.pore_ice = 1)" : "adsorbed water (adsorption.enabled = 1)");
  return 1;
}

void cli_help(const cli_args *a, const char *synopsis, const char *description, const saren_key *keys, int nkeys) {
  printf("usage: saren %s %s\n\n%s\n", a->cmd, synopsis, description);
  printf("\noptions: --help; --quiet (no progress lines on stderr; off a terminal they come every\n"
         "SAREN_PROGRESS_INTERVAL seconds, default 5; outputs are synced every SAREN_SYNC_INTERVAL s, default 5)\n");
  if (nkeys > 0) {
    printf("\nkeys (in the config file as [section] key = value, or on the command line as section.key=value):\n");
    saren_config_print_help(keys, nkeys, stdout);
  }
}

int cli_is_tty(void) { return isatty(fileno(stderr)); }

int cli_is_site_key(const char *key) {
  const char *sec[] = {"site.", "surface.", "atmosphere.", "salt."};
  for (size_t i = 0; i < sizeof sec / sizeof sec[0]; i++)
    if (strncmp(key, sec[i], strlen(sec[i])) == 0) return 1;
  return 0;
}

int cli_split_site_overrides(const cli_args *a, cli_args *rest, char **other, char **site) {
  int ns = 0, no = 0;
  for (int i = 0; i < a->noverrides; i++) {
    if (cli_is_site_key(a->overrides[i])) site[ns++] = a->overrides[i];
    else other[no++] = a->overrides[i];
  }
  *rest = *a;
  rest->noverrides = no;
  rest->overrides = other;
  return ns;
}

/* Progress: on a terminal one updating line (at most every PROGRESS_TTY_S);
 * otherwise (a file, a pipe, a batch log) one line every progress interval of
 * wall time (SAREN_PROGRESS_INTERVAL seconds, default PROGRESS_LINE_S).
 * Each shows the percentage, the command's own extra (simulated time or Ls),
 * the rate in percent per second and the ETA. --quiet silences it. */
#define PROGRESS_LINE_S 5.0
#define PROGRESS_TTY_S 0.2
static int progress_quiet;
static struct {
  char label[64];
  double t_start, t_last;
  int shown; /* a TTY line is on screen */
} prog;

void cli_set_quiet(int quiet) { progress_quiet = quiet; }

static double progress_interval(void) {
  const char *e = getenv("SAREN_PROGRESS_INTERVAL");
  if (e && *e) {
    char *end;
    double v = strtod(e, &end);
    if (*end == '\0' && v >= 0 && v < 1e6) return v;
  }
  return PROGRESS_LINE_S;
}

static void fmt_seconds(double s, char *buf, size_t n) {
  if (!(s >= 0) || s > 1e7) snprintf(buf, n, "?");
  else if (s < 120) snprintf(buf, n, "%.0f s", s);
  else if (s < 7200) snprintf(buf, n, "%.1f min", s / 60);
  else snprintf(buf, n, "%.1f h", s / 3600);
}

void cli_progress(const char *label, double done, double total, const char *extra) {
  if (progress_quiet) return;
  double now = saren_wall_seconds();
  if (strncmp(prog.label, label, sizeof prog.label - 1) != 0) { /* a new phase: its own clock */
    snprintf(prog.label, sizeof prog.label, "%s", label);
    prog.t_start = now;
    prog.t_last = now;
    return;
  }
  int tty = cli_is_tty();
  double every = tty ? PROGRESS_TTY_S : progress_interval();
  if (now - prog.t_last < every) return;
  prog.t_last = now;
  double f = total > 0 ? done / total : 0.0, el = now - prog.t_start;
  double rate = el > 0 ? 100.0 * f / el : 0.0;
  char eta[32], els[32];
  fmt_seconds(f > 0 ? el * (1 - f) / f : -1, eta, sizeof eta);
  fmt_seconds(el, els, sizeof els);
  fprintf(stderr, "%s%s %5.1f%% %s  [%s, %.3g %%/s, ETA %s]%s", tty ? "\r" : "", label, 100.0 * f,
          extra ? extra : "", els, rate, eta, tty ? "\033[K" : "\n");
  prog.shown = tty;
  fflush(stderr);
}

void cli_progress_end(void) {
  if (!prog.shown) return;
  prog.shown = 0;
  fprintf(stderr, "\r\033[K");
  fflush(stderr);
}

int cli_threads(int requested, int jobs) {
  int t = requested > 0 ? requested : cli_ncores();
  return t > jobs ? (jobs > 0 ? jobs : 1) : t;
}

int cli_ncores(void) {
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? (int)n : 1;
}

#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>

void cli_args_free(cli_args *a) {
  free(a->overrides);
  a->overrides = NULL;
  a->noverrides = 0;
}

/* mkdir -p of the folder part of path (buf is a writable copy of path). */
static int make_parents(const char *key, char *buf, char *msg, size_t msglen) {
  char *slash = strrchr(buf, '/');
  if (!slash || slash == buf) return 0;
  *slash = '\0';
  for (char *p = buf + 1; *p; p++) {
    if (*p != '/') continue;
    *p = '\0';
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
      snprintf(msg, msglen, "key '%s': %s: cannot create directory: %s", key, buf, strerror(errno));
      return 1;
    }
    *p = '/';
  }
  if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
    snprintf(msg, msglen, "key '%s': %s: cannot create directory: %s", key, buf, strerror(errno));
    return 1;
  }
  return 0;
}

/* The folder of the commands' built-in default outputs (runs/out/<command>.nc):
 * not in git, so created when missing; any other missing folder is refused. */
#define CLI_DEFAULT_OUTPUT_DIR "runs/out"

/* The output's folder: it exists and is a directory, or it is the default
 * folder (created). One line in msg naming run.output otherwise. */
static int check_folder(const char *key, char *buf, char *msg, size_t msglen) {
  char *slash = strrchr(buf, '/');
  if (!slash || slash == buf) return 0;
  *slash = '\0';
  struct stat sb;
  int rc = 0;
  if (stat(buf, &sb) == 0 && !S_ISDIR(sb.st_mode)) {
    snprintf(msg, msglen, "key '%s': folder %s: %s", key, buf, strerror(ENOTDIR));
    rc = 1;
  } else if (stat(buf, &sb) != 0 && strcmp(buf, CLI_DEFAULT_OUTPUT_DIR) != 0) {
    if (errno == ENOENT)
      snprintf(msg, msglen, "key '%s': folder %s does not exist (create it first; only the default folder "
               CLI_DEFAULT_OUTPUT_DIR " is created)", key, buf);
    else
      snprintf(msg, msglen, "key '%s': folder %s: %s", key, buf, strerror(errno));
    rc = 1;
  }
  *slash = '/';
  return rc;
}

/* Before any work: the output path is a file name (not empty, not a
 * directory), its folder exists (the default runs/out is created if missing)
 * and a file can be created in it (a probe "<path>.probe.<pid>", made and
 * removed at once). */
int cli_ensure_parent_dir(const char *path, char *msg, size_t msglen) {
  return cli_ensure_parent_dir_key("run.output", path, msg, msglen);
}

int cli_ensure_parent_dir_key(const char *key, const char *path, char *msg, size_t msglen) {
  size_t n = strlen(path);
  if (n == 0) { snprintf(msg, msglen, "key '%s': empty path", key); return 1; }
  struct stat sb;
  if (path[n - 1] == '/' || (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode))) {
    snprintf(msg, msglen, "key '%s': %s is a directory (give a file name)", key, path);
    return 1;
  }
  if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)) {
    snprintf(msg, msglen, "key '%s': %s exists and is not a regular file", key, path);
    return 1;
  }
  char *buf = malloc(n + 32);
  if (!buf) { snprintf(msg, msglen, "out of memory"); return 1; }
  memcpy(buf, path, n + 1);
  int rc = check_folder(key, buf, msg, msglen);
  if (rc == 0) rc = make_parents(key, buf, msg, msglen);
  if (rc == 0) {
    snprintf(buf, n + 32, "%s.probe.%ld", path, (long)getpid());
    int fd = open(buf, O_WRONLY | O_CREAT | O_EXCL, 0666);
    if (fd < 0 && errno != EEXIST) {
      snprintf(msg, msglen, "key '%s': cannot create %s: %s", key, path, strerror(errno));
      rc = 1;
    } else if (fd >= 0) {
      close(fd);
      unlink(buf);
    }
  }
  free(buf);
  return rc;
}
