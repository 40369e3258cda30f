/* The calibration table as an uncertain input (saren/slope.h): per V the seed
 * mean and sample standard deviation (GSL) against a hand computation from
 * the per-seed angles in the file; the monotone (isotonic) fit of the means:
 * non-decreasing, equal to the means where they already are, the pooled
 * value the weighted mean of the pooled nodes; a draw fit + z sd: z = 0 is the
 * fit bit for bit, z = 1 stays monotone with θr <= θc; a table without
 * per-seed data or without spread. */
#include <netcdf.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "saren/slope.h"

#define TABLE "runs/calibration/mars_250um_mur0.1.nc"            /* the seasons' (5 seeds) */
#define TABLE10 "runs/calibration/mars_250um_mur0.1_seeds10.nc"  /* the ensembles' (10 seeds) */

static int nondecreasing(const double *y, int n) {
  for (int i = 1; i < n; i++)
    if (y[i] < y[i - 1]) return 0;
  return 1;
}

/* a 2D variable of the table, by hand through netCDF (not the reader under test) */
static double *get2d(int ncid, const char *name, size_t n) {
  int id;
  double *x = malloc(n * sizeof *x);
  if (!x || nc_inq_varid(ncid, name, &id) != NC_NOERR || nc_get_var_double(ncid, id, x) != NC_NOERR) { free(x); return NULL; }
  return x;
}

static void isotonic_cases(void) {
  double y[] = {1, 3, 2, 4}, f[4], w[] = {1, 1, 3, 1};
  saren_isotonic_fit(y, NULL, 4, f);
  CHECK(f[0] == 1 && f[1] == 2.5 && f[2] == 2.5 && f[3] == 4, "PAVA 1 3 2 4 -> 1 2.5 2.5 4 (%g %g %g %g)", f[0], f[1], f[2], f[3]);
  saren_isotonic_fit(y, w, 4, f);
  CHECK(fabs(f[1] - 9.0 / 4.0) < 1e-15 && f[1] == f[2], "weights 1 1 3 1: pooled (3 + 3*2)/4 = 2.25 (%g)", f[1]);
  double m[] = {-1, 0, 0, 2, 7}, g[5];
  saren_isotonic_fit(m, NULL, 5, g);
  CHECK(memcmp(m, g, sizeof g) == 0, "already non-decreasing (with ties): fit == input bit for bit");
  /* random data: non-decreasing, and the weighted sum is kept (each block is its weighted mean) */
  enum { N = 60 };
  double r[N], rw[N], rf[N], s0 = 0, s1 = 0;
  unsigned long x = 12345;
  for (int i = 0; i < N; i++) {
    x = x * 6364136223846793005UL + 1442695040888963407UL;
    r[i] = 0.1 * i + (double)(x >> 40) / (double)(1UL << 24) * 3.0;
    rw[i] = 1 + (double)(x >> 60);
    s0 += rw[i] * r[i];
  }
  saren_isotonic_fit(r, rw, N, rf);
  for (int i = 0; i < N; i++) s1 += rw[i] * rf[i];
  CHECK(nondecreasing(rf, N) && !nondecreasing(r, N), "60 noisy points: the fit is non-decreasing (the data are not)");
  CHECK(fabs(s1 - s0) < 1e-9 * fabs(s0), "weighted sum kept: %.12g vs %.12g", s1, s0);
}

/* the reader's mean and sd against a hand computation from theta_c_run / theta_r_run */
static void seeds_by_hand(const saren_calib *c, const char *path) {
  int ncid, dimv, dimr;
  size_t nv = 0, ns = 0;
  CHECK(nc_open(path, NC_NOWRITE, &ncid) == NC_NOERR && nc_inq_dimid(ncid, "volume", &dimv) == NC_NOERR &&
            nc_inq_dimid(ncid, "run", &dimr) == NC_NOERR && nc_inq_dimlen(ncid, dimv, &nv) == NC_NOERR &&
            nc_inq_dimlen(ncid, dimr, &ns) == NC_NOERR,
        "%s opened by hand: %zu volumes x %zu runs", path, nv, ns);
  double *tc = get2d(ncid, "theta_c_run", nv * ns), *ok = get2d(ncid, "valid_run", nv * ns);
  double *tr = get2d(ncid, "theta_r_run", nv * ns), *conf = get2d(ncid, "confined_run", nv * ns);
  double *tp = get2d(ncid, "theta_r_repose_run", nv * ns), *okp = get2d(ncid, "valid_repose_run", nv * ns);
  double *src = get2d(ncid, "theta_r_source", nv), *mc = get2d(ncid, "theta_c", nv);
  nc_close(ncid);
  CHECK(tc && ok && tr && conf && tp && okp && src && mc && (int)nv == c->n, "per-run variables read by hand");
  if (!(tc && ok && tr && conf && tp && okp && src && mc) || (int)nv != c->n) return;
  double worst_m = 0, worst_s = 0, worst_file = 0;
  int counts_ok = 1;
  for (size_t i = 0; i < nv; i++)
    for (int which = 0; which < 2; which++) {
      double sum = 0, ss = 0;
      int n = 0;
      for (size_t k = 0; k < ns; k++) {
        size_t q = i * ns + k;
        double v = which == 0 ? tc[q] : (src[i] == 0 ? tr[q] : tp[q]);
        int use = which == 0 ? ok[q] != 0 : (src[i] == 0 ? ok[q] != 0 && conf[q] == 0 : okp[q] != 0);
        if (use && isfinite(v)) { sum += v; n++; }
      }
      double mean = sum / n;
      for (size_t k = 0; k < ns; k++) {
        size_t q = i * ns + k;
        double v = which == 0 ? tc[q] : (src[i] == 0 ? tr[q] : tp[q]);
        int use = which == 0 ? ok[q] != 0 : (src[i] == 0 ? ok[q] != 0 && conf[q] == 0 : okp[q] != 0);
        if (use && isfinite(v)) ss += (v - mean) * (v - mean);
      }
      double sd = n > 1 ? sqrt(ss / (n - 1)) : 0.0; /* the sample standard deviation */
      const double *cm = which == 0 ? c->theta_c_mean : c->theta_r_mean, *cs = which == 0 ? c->theta_c_sd : c->theta_r_sd;
      const double *cn = which == 0 ? c->n_c : c->n_r;
      worst_m = fmax(worst_m, fabs(cm[i] - mean));
      worst_s = fmax(worst_s, fabs(cs[i] - sd));
      counts_ok = counts_ok && cn[i] == n;
      if (which == 0) worst_file = fmax(worst_file, fabs(cm[i] - mc[i]));
    }
  CHECK(worst_m < 1e-12 && worst_s < 1e-12 && counts_ok, "GSL mean and sd per V equal the hand computation (worst %.2g, %.2g deg), seed counts equal",
        worst_m, worst_s);
  CHECK(worst_file < 1e-12, "theta_c means equal the table's own theta_c (saren calibrate's), worst %.2g deg", worst_file);
  free(tc); free(ok); free(tr); free(conf); free(tp); free(okp); free(src); free(mc);
}

/* node i is never pooled when its mean is >= every earlier and <= every later one */
static int unpooled(const double *m, int n, int i) {
  for (int j = 0; j < n; j++)
    if ((j < i && m[j] > m[i]) || (j > i && m[j] < m[i])) return 0;
  return 1;
}

static void fit_of_table(const saren_calib *c) {
  CHECK(nondecreasing(c->theta_c, c->n) && nondecreasing(c->theta_r, c->n), "fit: theta_c and theta_r non-decreasing in V");
  CHECK(!nondecreasing(c->theta_r_mean, c->n), "the table's theta_r means are not (the dip the fit removes)");
  int same = 1, nun = 0;
  for (int w = 0; w < 2; w++) {
    const double *m = w ? c->theta_r_mean : c->theta_c_mean, *f = w ? c->theta_r : c->theta_c;
    for (int i = 0; i < c->n; i++)
      if (unpooled(m, c->n, i) && (w == 0 || m[i] <= c->theta_c[i])) { nun++; same = same && f[i] == m[i]; }
  }
  CHECK(same && nun >= 10, "fit == mean bit for bit at the %d nodes where the means are already in order", nun);
  /* theta_r: V = 0 (30.7) and 1e-19 m^3 (27.0) violate the order and pool to their seed-weighted mean */
  double hand = (c->n_r[0] * c->theta_r_mean[0] + c->n_r[1] * c->theta_r_mean[1]) / (c->n_r[0] + c->n_r[1]);
  CHECK(c->v[0] == 0 && fabs(c->theta_r[0] - hand) < 1e-12 && c->theta_r[1] == c->theta_r[0],
        "theta_r(0) = theta_r(1e-19) = weighted mean %.4f deg (%.4f, %.4f)", hand, c->theta_r[0], c->theta_r[1]);
  double vmax = 0, dmax = 0;
  for (int k = 0; k <= 400; k++) { /* the interpolant between the nodes: monotone too */
    double v = k == 0 ? 0 : 1e-20 * pow(10, 3.0 * k / 400.0);
    double a = saren_calib_theta_r(c, v), b = saren_calib_theta_c(c, v);
    if (k > 0 && a < vmax - 1e-12) dmax = fmax(dmax, vmax - a);
    vmax = fmax(vmax, a);
    if (a > b + 1e-12) dmax = fmax(dmax, a - b);
  }
  CHECK(dmax == 0, "theta_r(V) interpolated on 401 V in [0, 1e-17]: never decreasing, never above theta_c (worst %.2g)", dmax);
}

static void draws(const saren_calib *c) {
  saren_calib d0, d1, dm;
  saren_error err = {0};
  CHECK(saren_calib_draw(c, 0.0, &d0, &err) == SAREN_OK, "draw z = 0 (%s)", err.msg);
  int same = memcmp(d0.theta_c, c->theta_c, (size_t)c->n * sizeof(double)) == 0 &&
             memcmp(d0.theta_r, c->theta_r, (size_t)c->n * sizeof(double)) == 0;
  for (int k = 0; k <= 200; k++) {
    double v = k == 0 ? 0 : 1e-20 * pow(10, 3.0 * k / 200.0);
    same = same && saren_calib_theta_c(&d0, v) == saren_calib_theta_c(c, v) && saren_calib_theta_r(&d0, v) == saren_calib_theta_r(c, v);
  }
  CHECK(same && d0.nseeds == c->nseeds, "z = 0: nodes and 201 interpolated values equal the fit bit for bit");
  CHECK(saren_calib_draw(c, 1.0, &d1, &err) == SAREN_OK && saren_calib_draw(c, -2.0, &dm, &err) == SAREN_OK, "draws z = 1, -2 (%s)", err.msg);
  int ok = nondecreasing(d1.theta_c, c->n) && nondecreasing(d1.theta_r, c->n) && nondecreasing(dm.theta_c, c->n) &&
           nondecreasing(dm.theta_r, c->n);
  for (int i = 0; i < c->n; i++)
    ok = ok && d1.theta_r[i] <= d1.theta_c[i] && dm.theta_r[i] <= dm.theta_c[i] && dm.theta_r[i] >= SAREN_CALIB_DRAW_MIN_DEG &&
         d1.theta_c[i] <= 90;
  CHECK(ok, "z = 1 and z = -2: monotone, theta_r <= theta_c, angles in [%g, 90]", SAREN_CALIB_DRAW_MIN_DEG);
  /* where fit + sd is in order and below 90, the z = 1 node is exactly fit + sd (theta_c at V = 0: 36.3 + 1.8) */
  CHECK(d1.theta_c[0] == c->theta_c[0] + c->theta_c_sd[0], "z = 1: theta_c(0) = fit + sd = %.4f (%.4f)", c->theta_c[0] + c->theta_c_sd[0],
        d1.theta_c[0]);
  saren_calib_free(&d0); saren_calib_free(&d1); saren_calib_free(&dm);
  /* between nodes too: the draw of ensemble member 13 (z = 1.534) had theta_r above theta_c
   * between two nodes where the curves meet (Steffen interpolants of each); 2001 volumes */
  saren_calib dz;
  CHECK(saren_calib_draw(c, 1.5341205443525459, &dz, &err) == SAREN_OK, "draw z = 1.534 (%s)", err.msg);
  double worst = -INFINITY;
  for (int k = 0; k <= 2000; k++) {
    double v = k == 0 ? 0 : 1e-21 * pow(10, 6.0 * k / 2000.0);
    double gap = saren_calib_theta_r(&dz, v) - saren_calib_theta_c(&dz, v);
    if (gap > worst) worst = gap;
  }
  CHECK(worst <= 0, "z = 1.534: theta_r <= theta_c at 2001 volumes 1e-21 to 1e-15 m^3 (largest theta_r - theta_c %.3g deg)", worst);
  saren_calib_free(&dz);
}

int main(void) {
  isotonic_cases();
  saren_calib c;
  saren_error err = {0};
  CHECK(saren_calib_read(&c, TABLE, &err) == SAREN_OK, "%s read (%s)", TABLE, err.msg);
  if (err.status) return check_done();
  char warn[600];
  CHECK(c.nseeds == 4 && saren_calib_seed_warning(&c, warn, sizeof warn) && strstr(warn, "4 seeds"),
        "fewest seeds behind a node: 4 (5 seeds, one confined tilt deposit at 4.6e-19); warned: %s", warn);
  seeds_by_hand(&c, TABLE);
  fit_of_table(&c);
  draws(&c);
  saren_calib_free(&c);

  /* the 10-seed table: 10 seeds behind every theta_c, 7 behind theta_r at 4.6e-19 (three
   * confined tilt deposits), the rest as for the 5-seed one */
  CHECK(saren_calib_read(&c, TABLE10, &err) == SAREN_OK, "%s read (%s)", TABLE10, err.msg);
  if (err.status) return check_done();
  int ten = 1;
  for (int i = 0; i < c.n; i++) ten = ten && c.n_c[i] == 10 && c.n_r[i] == (c.v[i] > 4e-19 && c.v[i] < 5e-19 ? 7 : 10);
  CHECK(ten && c.nseeds == 7 && saren_calib_seed_warning(&c, warn, sizeof warn) && strstr(warn, "7 seeds"),
        "10 seeds behind every node but theta_r at 4.6e-19 (7); warned: %s", warn);
  seeds_by_hand(&c, TABLE10);
  fit_of_table(&c);
  draws(&c);
  saren_calib_free(&c);

  /* a table without per-seed data (make_table's layout): means used as they are, weights 1, nseeds unknown */
  const double v[] = {0, 1e-19, 1e-18, 1e-17}, tc[] = {34, 40, 44, 46}, tr[] = {30, 36, 40, 42}, sd[] = {1, 1, 1, 1};
  saren_calib s, r, d;
  const char *p = "test_calib_spread_tmp.nc";
  CHECK(saren_calib_init(&s, 4, v, tc, tr, sd, sd, &err) == SAREN_OK && saren_calib_write(&s, p, "synthetic test table", &err) == SAREN_OK &&
            saren_calib_read(&r, p, &err) == SAREN_OK,
        "synthetic table written and read (%s)", err.msg);
  CHECK(r.nseeds == 0 && saren_calib_seed_warning(&r, warn, sizeof warn) && strstr(warn, "unknown") &&
            memcmp(r.theta_c, tc, sizeof tc) == 0 && memcmp(r.theta_r, tr, sizeof tr) == 0 && r.n_c[2] == 1,
        "no per-seed data: nseeds unknown (warned), already monotone means kept bit for bit, weights 1");
  CHECK(saren_calib_draw(&r, 1.5, &d, &err) == SAREN_OK && d.theta_c[1] == 41.5 && d.theta_r[3] == 43.5, "z = 1.5 with sd 1: nodes + 1.5 (%g, %g)",
        d.theta_c[1], d.theta_r[3]);
  saren_calib_free(&d);
  saren_calib_free(&s);
  saren_calib_free(&r);
  CHECK(saren_calib_init(&s, 4, v, tc, tr, NULL, NULL, &err) == SAREN_OK && saren_calib_draw(&s, 0.0, &d, &err) == SAREN_OK,
        "no spread: z = 0 drawn");
  saren_calib_free(&d);
  CHECK(saren_calib_draw(&s, 1.0, &d, &err) != SAREN_OK && strstr(err.msg, "no seed spread"), "no spread: z = 1 refused: %s", err.msg);
  saren_calib_free(&s);
  remove(p);
  return check_done();
}
