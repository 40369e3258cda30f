/* saren calibrate — not implemented yet (issue 4). */
#include "cli.h"

int cmd_calibrate(const cli_args *a) {
  if (a->help) { printf("usage: saren calibrate CONFIG [section.key=value ...]\n\nnot implemented yet\n"); return 0; }
  return cli_error(a, "not implemented yet");
}
