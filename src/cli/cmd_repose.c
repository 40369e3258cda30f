/* saren repose — placeholder until the DEM lands. */
#include "cli.h"

int cmd_repose(const cli_args *a) { return cli_error(a, "not implemented yet"); }
int bench_repose(const cli_args *a) { return cli_error(a, "not implemented yet"); }
