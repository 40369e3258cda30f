/* saren tilt — not implemented yet (issue 4). */
#include "cli.h"

int cmd_tilt(const cli_args *a) {
  if (a->help) { printf("usage: saren tilt CONFIG [section.key=value ...]\n\nnot implemented yet\n"); return 0; }
  return cli_error(a, "not implemented yet");
}
