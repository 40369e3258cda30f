/* V(t) source read from a `saren climate`-layout file: depth interpolation,
 * exact crossings of the piecewise-linear V, humid sols from the sol maximum
 * of the surface RH, and errors for a bad file. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "saren/coupling.h"
#include "saren/ncout.h"
#include "saren/orbit.h"

#define SOL SAREN_MARS_SOL_S
#define NT 201 /* 20 sols, 10 records per sol */
#define ND 3

int main(void) {
  saren_error err = {0};
  const char *path = "test_coupling_vfile_tmp.nc";
  static double t[NT], ls[NT], dep[ND] = {0.005, 0.02, 0.06}, V[NT * ND], RH[NT * ND];
  /* V(t, z) = (1e-18 - 4e-20 t/sol) (1 + z/0.01): linear in t and z; RH at the
   * surface peaks at 0.5 on even sols, 0.3 on odd sols (one record per sol) */
  for (int i = 0; i < NT; i++) {
    t[i] = i * SOL / 10;
    ls[i] = saren_orbit_ls(t[i]);
    for (int j = 0; j < ND; j++) {
      V[i * ND + j] = (1e-18 - 4e-20 * t[i] / SOL) * (1 + dep[j] / 0.01);
      int sol = i / 10;
      RH[i * ND + j] = (i % 10 == 3) ? (sol % 2 == 0 ? 0.5 : 0.3) : 0.1;
    }
  }
  char *argv[] = {"test_vsource_file"};
  saren_nc *nc = saren_nc_create(path, "climate-layout test file (synthetic)", 1, argv, NULL, &err);
  const char *dt[] = {"time"}, *dd[] = {"depth"}, *dtd[] = {"time", "depth"};
  int ok = nc && !saren_nc_def_dim(nc, "time", NT) && !saren_nc_def_dim(nc, "depth", ND) &&
           !saren_nc_def_var(nc, "time", 'd', 1, dt, "seconds since 2017-05-05 00:00:00", "t", "time") &&
           !saren_nc_def_var(nc, "ls", 'd', 1, dt, "degree", "Ls", NULL) &&
           !saren_nc_def_var(nc, "depth", 'd', 1, dd, "m", "depth", NULL) &&
           !saren_nc_def_var(nc, "bridge_volume", 'd', 2, dtd, "m3", "V", NULL) &&
           !saren_nc_def_var(nc, "rh", 'd', 2, dtd, "1", "RH", NULL) && !saren_nc_enddef(nc) &&
           !saren_nc_put_double(nc, "time", t) && !saren_nc_put_double(nc, "ls", ls) &&
           !saren_nc_put_double(nc, "depth", dep) && !saren_nc_put_double(nc, "bridge_volume", V) &&
           !saren_nc_put_double(nc, "rh", RH) && !saren_nc_close(nc, 1, &err);
  CHECK(ok, "climate-layout file written (%s)", err.msg);

  saren_vsource src;
  const double z = 0.03; /* between layers 0.02 and 0.06: V linear in z, so exact */
  CHECK(saren_vsource_file(&src, path, "bridge_volume", "rh", z, 0.4, &err) == SAREN_OK, "file source opens (%s)", err.msg);
  CHECK(strstr(src.time_units, "2017-05-05") != NULL, "time units taken from the file (%s)", src.time_units);
  saren_vstate st;
  src.query(src.self, &st, &err);
  CHECK_REL(st.v, 1e-18 * (1 + z / 0.01), 1e-12, "V at 3 cm at t = 0 (depth interpolation)");
  /* V falls to half its start at t = 12.5 sols */
  double v0 = st.v, thr = 0.5 * v0, t_exp = 12.5 * SOL;
  src.advance(src.self, 20 * SOL, thr, NAN, &st, &err);
  CHECK(st.crossed == -1 && fabs(st.t - t_exp) < 1e-6 && st.v <= thr, "crossing at the exact time: %.6f sols (12.5), V %.4g <= %.4g",
        st.t / SOL, st.v, thr);
  CHECK_NEAR(st.ls, saren_orbit_ls(t_exp), 0.01, "Ls interpolated at the crossing");
  /* the depth profile at the crossing time (between records): V(t, z) is linear in both,
   * so the interpolant is exact between the file's depths; constant beyond them */
  {
    double zq[4] = {0.001, 0.01, 0.04, 0.2}, vq[4];
    CHECK(src.profile && src.profile(src.self, 4, zq, vq, &err) == SAREN_OK, "file source has a depth profile");
    double a = 1e-18 - 4e-20 * st.t / SOL;
    double want[4] = {a * (1 + 0.005 / 0.01), a * (1 + 0.01 / 0.01), a * (1 + 0.04 / 0.01), a * (1 + 0.06 / 0.01)};
    double worst = 0;
    for (int k = 0; k < 4; k++) worst = fmax(worst, fabs(vq[k] / want[k] - 1));
    CHECK(worst < 1e-12, "profile V(z) at 1, 10, 40, 200 mm at t = %.3f sols: worst rel. error %.2g (first and last clamped)",
          st.t / SOL, worst);
  }
  /* humid sols: even sols 0..12 reached 0.5 >= 0.4 -> sols 0,2,...,12 (7 sols), counted over [0, 12.5 sol] */
  double expect = 0;
  for (int s = 0; s <= 12; s += 2) expect += (s < 12 ? SOL : 0.5 * SOL);
  CHECK_NEAR(st.humid_s, expect, 1e-6, "humid time = humid sols (even sols) within the interval");
  /* no threshold: reaches t_stop */
  src.advance(src.self, 15 * SOL, NAN, NAN, &st, &err);
  CHECK(st.crossed == 0 && st.t == 15 * SOL, "no threshold: stops at t_stop (%.3f sols)", st.t / SOL);
  /* rising threshold is never reached by a falling V */
  src.advance(src.self, 20 * SOL, NAN, 10 * v0, &st, &err);
  CHECK(st.crossed == 0 && st.t == 20 * SOL, "unreachable rise: no event, end of file");
  saren_vsource_free(&src);

  CHECK(saren_vsource_file(&src, path, "no_such_var", "rh", z, 0.4, &err) == SAREN_EIO && strstr(err.msg, "no_such_var"),
        "missing variable named: %s", err.msg);
  CHECK(saren_vsource_file(&src, "no/such/climate.nc", "bridge_volume", "rh", z, 0.4, &err) == SAREN_EIO,
        "missing file: %s", err.msg);
  remove(path);
  return check_done();
}
