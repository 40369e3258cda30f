/* src/climate/linalg.c replaces the SUNDIALS library's vector, band-matrix and
 * band-LU kernels by this project's (the library's Debian build is
 * unoptimised) and claims the same arithmetic, except in the band solve,
 * which multiplies by stored reciprocals where the library divides. Checked here:
 *  - every overridden serial-vector operation against the library's, on random
 *    data, for the special cases of the library's N_VLinearSum (a, b = ±1,
 *    a = b, a = −b), every aliasing of z with x or y, masks, zeros and
 *    constraints, and the fused operations against the library's fallback;
 *  - band copy, zero and shift by the identity against the library's;
 *  - the band LU against SUNLinSol_Band on random band matrices with and
 *    without row interchanges: the factors bit for bit, the solutions to
 *    1e-12 of their largest entry; a zero pivot refused by both; the
 *    solution's residual |A x − b| (independent of the library);
 *  - whole integrations: 3 sols at Palikir with a deliquescing salt (phase
 *    switches), run.linalg = saren against = sundials. Equilibrium exchange
 *    (the default): the same phases, T within 1e-5 K, RH within 1e-6 and V
 *    within 1e-6 of its largest value, steps within 1 %. Kinetic exchange:
 *    both complete and switch; its switches are not robust to rounding (the
 *    last-bit differences of the solve move a few of them, docs/climate-numerics.md). */
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include "check.h"
#include "climate/climate_impl.h"
#include "saren/climate.h"
#include "saren/orbit.h"
#include "saren/site.h"

#define NV 97 /* odd, so that vectorised loops have a remainder */

static SUNContext ctx;
static gsl_rng *rng;

typedef struct {
  N_Vector lib[4], own[4]; /* the same data in library-op and own-op vectors */
} pair4;

static void fill(pair4 *p, int k, double lo, double hi) {
  double *a = N_VGetArrayPointer(p->lib[k]), *b = N_VGetArrayPointer(p->own[k]);
  for (int i = 0; i < NV; i++) a[i] = b[i] = lo + (hi - lo) * gsl_rng_uniform(rng);
}

static int same(pair4 *p, int k) {
  return memcmp(N_VGetArrayPointer(p->lib[k]), N_VGetArrayPointer(p->own[k]), NV * sizeof(double)) == 0;
}

static void new_pair(pair4 *p) {
  p->lib[0] = N_VNew_Serial(NV, ctx);
  p->own[0] = N_VNew_Serial(NV, ctx);
  clim_fast_vector_ops(p->own[0]);
  for (int k = 1; k < 4; k++) {
    p->lib[k] = N_VClone(p->lib[0]);
    p->own[k] = N_VClone(p->own[0]); /* the clone must inherit the own ops */
  }
  for (int k = 0; k < 4; k++) fill(p, k, -2.0, 3.0);
}

static void free_pair(pair4 *p) {
  for (int k = 0; k < 4; k++) {
    N_VDestroy(p->lib[k]);
    N_VDestroy(p->own[k]);
  }
}

static void test_vectors(void) {
  pair4 p;
  new_pair(&p);
  CHECK(p.own[1]->ops->nvlinearsum == p.own[0]->ops->nvlinearsum &&
            p.own[1]->ops->nvlinearsum != p.lib[1]->ops->nvlinearsum,
        "clones inherit the replaced operations");
  /* N_VLinearSum: every special case of the library and every aliasing */
  const double ab[][2] = {{1, 1}, {1, -1}, {-1, 1}, {-1, -1}, {1, 2.5}, {2.5, 1}, {-1, 3}, {3, -1},
                          {2, 2}, {2, -2}, {0.3, 0.3}, {0.3, -0.3}, {-0.7, 0.7}, {0.3, 0.7}, {0, 1.5}, {1.5, 0}};
  int nab = (int)(sizeof ab / sizeof ab[0]), bad = 0, cases = 0;
  for (int c = 0; c < nab; c++)
    for (int alias = 0; alias < 3; alias++) { /* z separate, z = x, z = y */
      for (int k = 0; k < 3; k++) fill(&p, k, -2.0, 3.0);
      int zx = alias == 1 ? 0 : alias == 2 ? 1 : 2;
      N_VLinearSum(ab[c][0], p.lib[0], ab[c][1], p.lib[1], p.lib[zx]);
      N_VLinearSum(ab[c][0], p.own[0], ab[c][1], p.own[1], p.own[zx]);
      cases++;
      if (!same(&p, zx)) bad++;
    }
  CHECK(bad == 0, "N_VLinearSum: %d of %d cases (a, b = +-1, a = b, a = -b, general; z, z = x, z = y) differ", bad, cases);
  bad = 0;
  const double cs[] = {1, -1, 2.5, 0};
  for (int c = 0; c < 4; c++)
    for (int alias = 0; alias < 2; alias++) {
      fill(&p, 0, -2, 3);
      fill(&p, 1, -2, 3);
      int z = alias ? 0 : 1;
      N_VScale(cs[c], p.lib[0], p.lib[z]);
      N_VScale(cs[c], p.own[0], p.own[z]);
      if (!same(&p, z)) bad++;
    }
  CHECK(bad == 0, "N_VScale: %d of 8 cases differ", bad);
  /* element-wise operations */
  fill(&p, 0, -2, 3);
  fill(&p, 1, 0.5, 4);
#define ELEMWISE(call_lib, call_own, what)                    \
  do {                                                        \
    call_lib;                                                 \
    call_own;                                                 \
    CHECK(same(&p, 2), "%s: bit-identical", what);            \
  } while (0)
  ELEMWISE(N_VConst(1.25, p.lib[2]), N_VConst(1.25, p.own[2]), "N_VConst");
  ELEMWISE(N_VProd(p.lib[0], p.lib[1], p.lib[2]), N_VProd(p.own[0], p.own[1], p.own[2]), "N_VProd");
  ELEMWISE(N_VDiv(p.lib[0], p.lib[1], p.lib[2]), N_VDiv(p.own[0], p.own[1], p.own[2]), "N_VDiv");
  ELEMWISE(N_VAbs(p.lib[0], p.lib[2]), N_VAbs(p.own[0], p.own[2]), "N_VAbs");
  ELEMWISE(N_VInv(p.lib[1], p.lib[2]), N_VInv(p.own[1], p.own[2]), "N_VInv");
  ELEMWISE(N_VAddConst(p.lib[0], -0.3, p.lib[2]), N_VAddConst(p.own[0], -0.3, p.own[2]), "N_VAddConst");
  ELEMWISE(N_VCompare(1.0, p.lib[0], p.lib[2]), N_VCompare(1.0, p.own[0], p.own[2]), "N_VCompare");
  /* reductions */
  fill(&p, 3, -1, 1); /* mask: about half the entries > 0 */
  CHECK(N_VDotProd(p.lib[0], p.lib[1]) == N_VDotProd(p.own[0], p.own[1]), "N_VDotProd: identical");
  CHECK(N_VMaxNorm(p.lib[0]) == N_VMaxNorm(p.own[0]), "N_VMaxNorm: identical");
  CHECK(N_VMin(p.lib[0]) == N_VMin(p.own[0]), "N_VMin: identical");
  CHECK(N_VWrmsNorm(p.lib[0], p.lib[1]) == N_VWrmsNorm(p.own[0], p.own[1]), "N_VWrmsNorm: identical (%.17g)",
        N_VWrmsNorm(p.own[0], p.own[1]));
  CHECK(N_VWrmsNormMask(p.lib[0], p.lib[1], p.lib[3]) == N_VWrmsNormMask(p.own[0], p.own[1], p.own[3]),
        "N_VWrmsNormMask: identical");
  CHECK(N_VWSqrSumLocal(p.lib[0], p.lib[1]) == N_VWSqrSumLocal(p.own[0], p.own[1]), "N_VWSqrSumLocal: identical");
  CHECK(N_VMinQuotient(p.lib[0], p.lib[3]) == N_VMinQuotient(p.own[0], p.own[3]), "N_VMinQuotient: identical");
  /* zeros: N_VInvTest finds them, N_VMinQuotient skips them (all zero: the library's BIG_REAL) */
  N_VGetArrayPointer(p.lib[1])[5] = N_VGetArrayPointer(p.own[1])[5] = 0.0;
  fill(&p, 2, 0, 0);
  booleantype tl = N_VInvTest(p.lib[1], p.lib[2]), to = N_VInvTest(p.own[1], p.own[2]);
  CHECK(tl == to && !to && same(&p, 2), "N_VInvTest with a zero: both report it, same inverses");
  N_VConst(0.0, p.lib[2]);
  N_VConst(0.0, p.own[2]);
  CHECK(N_VMinQuotient(p.lib[0], p.lib[2]) == N_VMinQuotient(p.own[0], p.own[2]), "N_VMinQuotient, all denominators 0: %g",
        N_VMinQuotient(p.own[0], p.own[2]));
  /* constraints: codes 0, ±1 (≥, ≤ 0) and ±2 (>, < 0) against values of every sign, zeros included */
  double *cl = N_VGetArrayPointer(p.lib[2]), *co = N_VGetArrayPointer(p.own[2]);
  double *xl = N_VGetArrayPointer(p.lib[0]), *xo = N_VGetArrayPointer(p.own[0]);
  const double codes[] = {0, 1, -1, 2, -2};
  for (int i = 0; i < NV; i++) {
    cl[i] = co[i] = codes[i % 5];
    if (i % 7 == 0) xl[i] = xo[i] = 0.0;
  }
  tl = N_VConstrMask(p.lib[2], p.lib[0], p.lib[3]);
  to = N_VConstrMask(p.own[2], p.own[0], p.own[3]);
  CHECK(tl == to && same(&p, 3), "N_VConstrMask: same verdict (%d) and mask", (int)to);
  /* fused: against the library's fallback (its serial vectors have no fused ops) */
  CHECK(p.lib[0]->ops->nvlinearcombination == NULL, "library serial vectors use the fallback of the fused ops");
  bad = 0;
  for (int nv = 1; nv <= 4; nv++)
    for (int alias = 0; alias < 3; alias++) { /* z separate, z = X[0], z = X[nv-1] */
      for (int k = 0; k < 4; k++) fill(&p, k, -2, 3);
      double c[4] = {1.0, -0.37, 2.0, 1.0};
      if (alias == 1) c[0] = 0.8;
      int zi = nv < 4 ? 3 : 0;
      if (alias == 1) zi = 0;
      if (alias == 2) zi = nv - 1;
      N_Vector Xl[4] = {p.lib[0], p.lib[1], p.lib[2], p.lib[3]}, Xo[4] = {p.own[0], p.own[1], p.own[2], p.own[3]};
      N_VLinearCombination(nv, c, Xl, p.lib[zi]);
      N_VLinearCombination(nv, c, Xo, p.own[zi]);
      if (!same(&p, zi)) bad++;
    }
  CHECK(bad == 0, "N_VLinearCombination: %d of 12 cases (1-4 vectors, z aliasing X[0] or the last) differ", bad);
  for (int k = 0; k < 4; k++) fill(&p, k, -2, 3);
  double a3[2] = {0.5, -1.0};
  N_Vector Yl[2] = {p.lib[1], p.lib[2]}, Yo[2] = {p.own[1], p.own[2]};
  N_VScaleAddMulti(2, a3, p.lib[0], Yl, Yl);
  N_VScaleAddMulti(2, a3, p.own[0], Yo, Yo);
  CHECK(same(&p, 1) && same(&p, 2), "N_VScaleAddMulti (in place): bit-identical");
  free_pair(&p);
}

/* ---- band matrices ---- */

static void random_band(SUNMatrix A, int n, int mu, int ml, double diag) {
  SUNMatZero_Band(A);
  for (int j = 0; j < n; j++)
    for (int i = j - mu; i <= j + ml; i++)
      if (i >= 0 && i < n) SM_ELEMENT_B(A, i, j) = (i == j ? diag : 0.0) + (2 * gsl_rng_uniform(rng) - 1);
}

static int band_equal(SUNMatrix A, SUNMatrix B) {
  return SM_LDATA_B(A) == SM_LDATA_B(B) &&
         memcmp(SM_DATA_B(A), SM_DATA_B(B), (size_t)SM_LDATA_B(A) * sizeof(double)) == 0;
}

/* Factor and solve with the library and with clim_band_lu; returns 1 if the
 * factors agree bit for bit and the solutions to LU_SOLVE_REL of max |x|;
 * *resid = max |A x − b| / max |b|. */
#define LU_SOLVE_REL 1e-12
static int lu_case(int n, int mu, int ml, double diag, int *lib_flag, int *own_flag, double *resid, int *pivoted) {
  SUNMatrix A0 = SUNBandMatrix(n, mu, ml, ctx), Al = SUNBandMatrix(n, mu, ml, ctx), Ao = SUNBandMatrix(n, mu, ml, ctx);
  N_Vector b = N_VNew_Serial(n, ctx), xl = N_VNew_Serial(n, ctx), xo = N_VNew_Serial(n, ctx);
  random_band(A0, n, mu, ml, diag);
  SUNMatCopy(A0, Al);
  SUNMatCopy(A0, Ao);
  double *bd = N_VGetArrayPointer(b), bmax = 0;
  for (int i = 0; i < n; i++) {
    bd[i] = 2 * gsl_rng_uniform(rng) - 1;
    if (fabs(bd[i]) > bmax) bmax = fabs(bd[i]);
  }
  SUNLinearSolver Ll = SUNLinSol_Band(b, Al, ctx), Lo = clim_band_lu(Ao, ctx);
  SUNLinSolInitialize(Ll);
  SUNLinSolInitialize(Lo);
  *lib_flag = SUNLinSolSetup(Ll, Al);
  *own_flag = SUNLinSolSetup(Lo, Ao);
  int ok = band_equal(Al, Ao) && SUNLinSolLastFlag(Ll) == SUNLinSolLastFlag(Lo);
  *resid = -1;
  *pivoted = 0;
  if (*lib_flag == 0 && *own_flag == 0) {
    SUNLinSolSolve(Ll, Al, xl, b, 0.0);
    SUNLinSolSolve(Lo, Ao, xo, b, 0.0);
    const double *a = N_VGetArrayPointer(xl), *o = N_VGetArrayPointer(xo);
    double dmax = 0, xmax = 0;
    for (int i = 0; i < n; i++) {
      dmax = fmax(dmax, fabs(a[i] - o[i]));
      xmax = fmax(xmax, fabs(a[i]));
    }
    ok = ok && dmax <= LU_SOLVE_REL * xmax;
    /* residual with the original matrix */
    double *x = N_VGetArrayPointer(xo), r = 0;
    for (int i = 0; i < n; i++) {
      double s = -bd[i];
      for (int j = i - ml; j <= i + mu; j++)
        if (j >= 0 && j < n) s += SM_ELEMENT_B(A0, i, j) * x[j];
      if (fabs(s) > r) r = fabs(s);
    }
    *resid = r / bmax;
    /* row interchanges leave fill-in above the band: detect them in the factor */
    for (int j = 0; j < n && !*pivoted; j++)
      for (int r0 = 0; r0 < SM_SUBAND_B(Ao) - mu; r0++)
        if (SM_COLS_B(Ao)[j][r0] != 0.0) *pivoted = 1;
  }
  SUNLinSolFree(Ll);
  SUNLinSolFree(Lo);
  SUNMatDestroy(A0);
  SUNMatDestroy(Al);
  SUNMatDestroy(Ao);
  N_VDestroy(b);
  N_VDestroy(xl);
  N_VDestroy(xo);
  return ok;
}

static void test_band(void) {
  const int n = 96, mu = 4, ml = 4;
  SUNMatrix A = SUNBandMatrix(n, mu, ml, ctx), B = SUNBandMatrix(n, mu, ml, ctx);
  SUNMatrix Ao = SUNBandMatrix(n, mu, ml, ctx), Bo;
  clim_fast_band_ops(Ao);
  Bo = SUNMatClone(Ao);
  CHECK(Bo && Bo->ops->copy == Ao->ops->copy && Bo->ops->copy != A->ops->copy, "band clones inherit the replaced operations");
  random_band(A, n, mu, ml, 0.0);
  /* dirty the fill rows of the targets: copy must clear them as the library does */
  for (sunindextype k = 0; k < SM_LDATA_B(B); k++) SM_DATA_B(B)[k] = SM_DATA_B(Bo)[k] = 7.0;
  SUNMatCopy(A, B);
  SUNMatCopy(A, Ao);
  SUNMatCopy(Ao, Bo);
  CHECK(band_equal(B, Bo), "band copy: bit-identical, fill rows cleared");
  SUNMatScaleAddI(-0.37, B);
  SUNMatScaleAddI(-0.37, Bo);
  CHECK(band_equal(B, Bo), "band c A + I: bit-identical");
  SUNMatZero(B);
  SUNMatZero(Bo);
  CHECK(band_equal(B, Bo), "band zero: bit-identical");
  SUNMatDestroy(A);
  SUNMatDestroy(B);
  SUNMatDestroy(Ao);
  SUNMatDestroy(Bo);

  int all = 1, lf, of, piv, npiv = 0, nnopiv = 0;
  double r, rmax = 0;
  for (int trial = 0; trial < 20; trial++) {
    double diag = trial < 10 ? 12.0 : 0.0; /* dominant: no interchanges; 0: interchanges */
    int sizes[2][3] = {{96, 4, 4}, {64, 3, 3}};
    int *s = sizes[trial % 2];
    if (!lu_case(s[0], s[1], s[2], diag, &lf, &of, &r, &piv) || lf != of) all = 0;
    if (r > rmax) rmax = r;
    if (piv) npiv++;
    else nnopiv++;
  }
  CHECK(all, "band LU: factors bit-identical to SUNLinSol_Band, solutions within %g, in 20 random systems", LU_SOLVE_REL);
  CHECK(npiv >= 5 && nnopiv >= 5, "the systems cover both: %d with row interchanges, %d without", npiv, nnopiv);
  CHECK(rmax < 1e-10, "residual max |A x - b| / max |b| = %.2g < 1e-10", rmax);
  /* a singular matrix: a zero column */
  SUNMatrix Z = SUNBandMatrix(8, 1, 1, ctx);
  SUNMatZero(Z);
  for (int j = 0; j < 8; j++)
    if (j != 3) SM_ELEMENT_B(Z, j, j) = 1.0;
  SUNLinearSolver Lz = clim_band_lu(Z, ctx);
  int zf = SUNLinSolSetup(Lz, Z);
  CHECK(zf == SUNLS_LUFACT_FAIL && SUNLinSolLastFlag(Lz) == 4, "zero pivot in column 3: SUNLS_LUFACT_FAIL, last flag %ld (= 4)",
        (long)SUNLinSolLastFlag(Lz));
  SUNLinSolFree(Lz);
  SUNMatDestroy(Z);
  SUNMatrix Bsmall = SUNBandMatrixStorage(16, 2, 2, 2, ctx); /* no room for the fill-in */
  CHECK(clim_band_lu(Bsmall, ctx) == NULL, "a band matrix without storage for the fill-in is refused");
  SUNMatDestroy(Bsmall);
}

/* ---- whole integrations ---- */

static void integration(int exchange) {
  saren_error err = {0};
  saren_site site;
  /* the sweep's low-DRH salt (docs/climate-numerics.md): bridges deliquesce on cold nights */
  char *ov[] = {"salt.drh1=0.17", "salt.drh2=0.17", "salt.erh=0.08", "salt.eutectic=198"};
  CHECK(saren_site_load("climate/palikir.ini", 4, ov, &site, &err) == SAREN_OK, "palikir loads (%s)", err.msg);
  saren_climate *c[2] = {NULL, NULL};
  for (int k = 0; k < 2; k++) {
    saren_climate_def d = saren_default_climate_def();
    d.exchange = exchange;
    d.t_init = 200.0;
    d.v_init = 1e-19;
    d.linalg = k ? SAREN_LINALG_SUNDIALS : SAREN_LINALG_SAREN;
    c[k] = saren_climate_create(&site, &d, &err);
    CHECK(c[k] != NULL, "column created (%s)", err.msg);
    if (c[k]) CHECK(saren_climate_advance(c[k], 3 * SAREN_MARS_SOL_S, &err) == SAREN_OK, "3 sols (%s)", err.msg);
  }
  if (c[0] && c[1]) {
    saren_climate_stats a = saren_climate_get_stats(c[0]), b = saren_climate_get_stats(c[1]);
    const char *name = exchange == SAREN_EXCHANGE_KINETIC ? "kinetic" : "equilibrium";
    CHECK(a.phase_switches > 0 && b.phase_switches > 0, "%s: both runs switch phases (%ld, %ld)", name, a.phase_switches,
          b.phase_switches);
    if (exchange == SAREN_EXCHANGE_EQUILIBRIUM) {
      enum { NMAX = 64 };
      int N = saren_climate_layers(c[0]);
      double T[2][NMAX], rh[2][NMAX], V[2][NMAX];
      signed char ph[2][NMAX];
      CHECK(N <= NMAX, "%d layers fit the comparison", N);
      for (int k = 0; k < 2; k++) saren_climate_profiles(c[k], T[k], rh[k], V[k], ph[k]);
      double dT = 0, dr = 0, dV = 0, Vm = 0;
      int dp = 0;
      for (int j = 0; j < N && j < NMAX; j++) {
        dT = fmax(dT, fabs(T[0][j] - T[1][j]));
        dr = fmax(dr, fabs(rh[0][j] - rh[1][j]) / rh[1][j]);
        dV = fmax(dV, fabs(V[0][j] - V[1][j]));
        Vm = fmax(Vm, V[1][j]);
        dp += ph[0][j] != ph[1][j];
      }
      CHECK(dp == 0 && dT < 1e-5 && dr < 1e-6 && dV <= 1e-6 * Vm,
            "%s: same phases (%d differ), T within %.2g K, RH within %.2g, V within %.2g of its largest value", name, dp, dT, dr,
            Vm > 0 ? dV / Vm : dV);
      CHECK(labs(a.steps - b.steps) <= b.steps / 100, "%s: steps within 1 %% (%ld, %ld)", name, a.steps, b.steps);
    }
  }
  saren_climate_destroy(c[0]);
  saren_climate_destroy(c[1]);
  saren_site_free(&site);
}

int main(void) {
  if (SUNContext_Create(NULL, &ctx) != 0) return 1;
  rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 20261215);
  test_vectors();
  test_band();
  integration(SAREN_EXCHANGE_EQUILIBRIUM);
  integration(SAREN_EXCHANGE_KINETIC);
  gsl_rng_free(rng);
  SUNContext_Free(&ctx);
  return check_done();
}
