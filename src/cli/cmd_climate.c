/* saren climate / saren ls — not implemented yet (issue 3). */
#include "cli.h"

int cmd_climate(const cli_args *a) {
  if (a->help) { printf("usage: saren climate climate/SITE.ini [section.key=value ...]\n\nnot implemented yet\n"); return 0; }
  return cli_error(a, "not implemented yet");
}

int bench_climate(const cli_args *a) { return cli_error(a, "bench climate: not implemented yet"); }
