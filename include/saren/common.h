/* saren/common.h — status codes, error messages and version shared by every part.
 *
 * Library functions never exit(): they return a saren_status and, on failure,
 * write one human-readable line into a saren_error the caller owns. */
#ifndef SAREN_COMMON_H
#define SAREN_COMMON_H

#include <stddef.h>

typedef enum saren_status {
  SAREN_OK = 0,
  SAREN_EINVAL,   /* bad input: config value, parameter out of range, NaN */
  SAREN_ERANGE,   /* outside a law's validity range (e.g. Willett V/R^3) */
  SAREN_EIO,      /* file missing, unreadable or unwritable; NetCDF error */
  SAREN_ENOMEM,   /* allocation failed */
  SAREN_ESOLVER,  /* a solver (CVODE, GSL) failed */
  SAREN_ESTATE    /* a run ended in a state it must report (not at rest, grain lost) */
} saren_status;

#define SAREN_ERRLEN 512

#define SAREN_PI 3.14159265358979323846

/* One error line, e.g. "runs/fig2.ini:12: key 'bridge.volume': must be >= 0". */
typedef struct saren_error {
  saren_status status;
  char msg[SAREN_ERRLEN];
} saren_error;

/* Name of a status code ("invalid input", ...). */
const char *saren_strerror(saren_status s);

/* printf-style: set err (if non-NULL) and return s. */
saren_status saren_fail(saren_error *err, saren_status s, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Clocks [s]: monotonic wall time, CPU time of the calling thread, of the process. */
double saren_wall_seconds(void);
double saren_thread_cpu_seconds(void);
double saren_process_cpu_seconds(void);

/* "0.1.0 (git abc1234)" */
const char *saren_version(void);

#endif
