/* Shared command-line plumbing for the saren subcommands (private). */
#ifndef SAREN_CLI_H
#define SAREN_CLI_H

#include "saren/climate.h"
#include <stdio.h>

#include "saren/common.h"
#include "saren/config.h"

/* Parsed command line of one subcommand:
 *   saren CMD [config.ini] [section.key=value ...] [--help] */
typedef struct cli_args {
  const char *cmd;          /* "repose" */
  const char *config;       /* NULL: built-in defaults */
  int noverrides;
  char **overrides;
  int help;
  int quiet;                /* --quiet: no progress lines */
  int argc;                 /* full command line, for NetCDF history */
  char **argv;
} cli_args;

/* Returns 0 on success; prints one error line and returns 2 on bad usage. */
int cli_parse(int argc, char **argv, cli_args *a);

/* Free what cli_parse allocated. */
void cli_args_free(cli_args *a);

/* Median of v[0..n-1], n >= 1 (sorts v; GSL): the benches' reported number. */
double cli_median(double *v, int n);
/* Mean and sample standard deviation (n - 1) of v[0..n) (GSL); NaN for n = 0, sd 0 for n = 1. */
void cli_mean_sd(const double *v, int n, double *mean, double *sd);

/* Print "saren CMD: message" to stderr; returns the exit code to use (1). */
int cli_error(const cli_args *a, const char *msg);

/* Load config; on error print one line and return non-zero. */
int cli_load(const cli_args *a, const saren_key *keys, int nkeys);
/* "override 'KEY=...'" (the last one given) or the config file's name, for messages about KEY */
void cli_key_origin(const cli_args *a, const char *key, char *where, size_t cap);
/* A tolerance factor KEY that would take rtol or atol above SAREN_CLIMATE_TOL_MAX: the error line
 * (naming KEY and where it was set) into msg, returns 1; else 0 */
int cli_tol_factor_check(const cli_args *a, const char *key, double factor, double rtol, double atol, char *msg,
                         size_t cap);
/* A tolerance factor KEY > 1 on a column with pore ice or adsorbed water (where it is not checked):
 * the error line into msg, returns 1; else 0 */
int cli_tol_factor_phases(const cli_args *a, const char *key, double factor, int pore_ice, int adsorption, char *msg,
                          size_t cap);

/* Print usage + keys for --help. */
void cli_help(const cli_args *a, const char *synopsis, const char *description, const saren_key *keys, int nkeys);

/* Progress on stderr: on a terminal one updating line, otherwise one line
 * every SAREN_PROGRESS_INTERVAL seconds (default 5) of wall time, with the
 * percentage, `extra` (simulated time or Ls), the rate and the ETA; the first
 * call of a label starts its clock. cli_set_quiet(1) (--quiet) silences it. */
int cli_is_tty(void);
void cli_set_quiet(int quiet);
void cli_progress(const char *label, double done, double total, const char *extra);
void cli_progress_end(void);

/* Default thread count: number of online cores. */
int cli_ncores(void);

/* Threads for `jobs` independent jobs: `requested` (0 = all cores), at most jobs. */
int cli_threads(int requested, int jobs);

/* Subcommands: each takes the parsed args and returns the exit code. */
int cmd_repose(const cli_args *a);
int cmd_tilt(const cli_args *a);
int cmd_calibrate(const cli_args *a);
int cmd_climate(const cli_args *a);
int cmd_ls(const cli_args *a);
int cmd_season(const cli_args *a);
int cmd_ensemble(const cli_args *a);
int cmd_compare(const cli_args *a);
int cmd_bench(const cli_args *a);



/* Check an output path before any work: not empty, not a directory, its
 * folder exists (only the default folder runs/out is created if missing) and
 * is writable. Returns non-zero with one message naming run.output otherwise. */
int cli_ensure_parent_dir(const char *path, char *msg, size_t msglen);
/* The same for an output path given by another key (e.g. ensemble.output). */
/* 1 when key (or "key=value") belongs to a site file's sections (site., surface.,
 * atmosphere., salt.): given to saren_site_load as an override. */
int cli_is_site_key(const char *key);

/* a with its site-file overrides moved out: *rest gets a's other overrides (into
 * the caller's array other[a->noverrides]), site[] the site ones; returns their count. */
int cli_split_site_overrides(const cli_args *a, cli_args *rest, char **other, char **site);

int cli_ensure_parent_dir_key(const char *key, const char *path, char *msg, size_t msglen);
#endif
