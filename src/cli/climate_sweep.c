/* climate_sweep.c — `saren bench climate bench.mode=sweep`: placeholder until the sweep lands. */
#include "cli.h"
#include "climate_run.h"

int climate_sweep(const cli_args *a, climate_opts *o) {
  (void)o;
  return cli_error(a, "sweep not implemented yet");
}
