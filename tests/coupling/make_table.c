/* Writes a SYNTHETIC θc(V), θr(V) table for the CLI tests (not a calibration:
 * the numbers only have the shape of the seed paper's Fig. 2, θr rising from
 * ~30° dry to ~42° wet, θc a few degrees above). Usage: make_table OUT.nc */
#include <stdio.h>

#include "saren/slope.h"

int main(int argc, char **argv) {
  if (argc != 2) { fprintf(stderr, "usage: %s OUT.nc\n", argv[0]); return 2; }
  const double v[] = {0, 1e-19, 1e-18, 1e-17};
  const double tc[] = {34, 40, 44, 46}, tr[] = {30, 36, 40, 42}, sd[] = {1, 1, 1, 1};
  saren_calib c;
  saren_error e = {0};
  if (saren_calib_init(&c, 4, v, tc, tr, sd, sd, &e) ||
      saren_calib_write(&c, argv[1], "SYNTHETIC test table for saren tests, not a calibration", &e)) {
    fprintf(stderr, "%s\n", e.msg);
    return 1;
  }
  saren_calib_free(&c);
  return 0;
}
