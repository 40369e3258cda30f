/* linalg.c — the vector, band-matrix and band-LU kernels CVODE spends its time
 * in, compiled with this project's flags.
 *
 * Why: Debian 12's libsundials 6.4.1 is built without optimisation (its
 * disassembly keeps every loop variable on the stack; SUNDIALS before 7.0
 * defaulted to an empty CMAKE_BUILD_TYPE). In a site year, 77 % of the CPU
 * time was inside that library: the band solve (SUNDlsMat_bandGBTRS) 20 %,
 * the weighted norms (N_VWSqrSumLocal_Serial) 15 %, the band LU 7 %, the
 * band-matrix copy, zero and shift 6 % (docs/climate-numerics.md, "Speed").
 *
 * What: SUNDIALS' own extension points, nothing patched.
 * - clim_fast_vector_ops: replaces the standard operations of a serial
 *   N_Vector (NVECTOR_SERIAL content, kept) by loops here; clones inherit
 *   them (N_VCloneEmpty copies the ops table).
 * - clim_fast_band_ops: the same for a SUNBandMatrix's zero, copy, shift by
 *   the identity and clone.
 * - clim_band_lu: a direct SUNLinearSolver for a SUNBandMatrix (LU with
 *   partial pivoting in the matrix's own storage, fill-in in its s_mu − mu
 *   extra rows).
 * The vector and matrix operations and the factorisation compute the same
 * floating-point operations in the same order as the library routines they
 * replace (the serial vector's special cases of a·x + b·y included): bit for
 * bit the same. The band solve does not: it multiplies by the reciprocals of
 * U's diagonal, stored at setup with U's rows scaled by them, where the
 * library divides, and carries each solved value in a register. That halves
 * its latency (a solve of 96 unknowns, bandwidths 4/4: 1.5 µs -> 0.68 µs)
 * and changes results in the last bits, so a site year takes a few steps
 * more or less than on the library's kernels and ends within about one unit
 * of the integration tolerance of it (tests/climate/test_climate_linalg.c,
 * `saren bench climate`'s baseline). `run.linalg = sundials` switches back to
 * the library's kernels. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sunmatrix/sunmatrix_band.h>

#include "climate_impl.h"

/* ---------------- serial vector operations ---------------- */

#define LEN(v) NV_LENGTH_S(v)
#define DAT(v) NV_DATA_S(v)

/* z = a x + b y. The library evaluates a == b as a (x + y) and a == −b as
 * a (x − y); every other case (a or b = ±1 included) is a x + b y exactly. */
static void v_linearsum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x), *yd = DAT(y);
  double *zd = DAT(z);
  int unit = (a == 1.0 || a == -1.0 || b == 1.0 || b == -1.0);
  if (a == 1.0 && b == 1.0) { /* CVODE's predictor; 1·x + 1·y is x + y exactly */
    for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + yd[i];
  } else if (a == 1.0 && b == -1.0) {
    for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] - yd[i];
  } else if (!unit && a == b) {
    for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] + yd[i]);
  } else if (!unit && a == -b) {
    for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (sunindextype i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
  }
}

static void v_const(double c, N_Vector z) {
  sunindextype n = LEN(z);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = c;
}

static void v_prod(N_Vector x, N_Vector y, N_Vector z) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x), *yd = DAT(y);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] * yd[i];
}

static void v_div(N_Vector x, N_Vector y, N_Vector z) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x), *yd = DAT(y);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] / yd[i];
}

static void v_scale(double c, N_Vector x, N_Vector z) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = c * xd[i];
}

static void v_abs(N_Vector x, N_Vector z) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = fabs(xd[i]);
}

static void v_inv(N_Vector x, N_Vector z) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = 1.0 / xd[i];
}

static void v_addconst(N_Vector x, double b, N_Vector z) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + b;
}

static double v_dotprod(N_Vector x, N_Vector y) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x), *yd = DAT(y);
  double s = 0.0;
  for (sunindextype i = 0; i < n; i++) s += xd[i] * yd[i];
  return s;
}

static double v_maxnorm(N_Vector x) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double m = 0.0;
  for (sunindextype i = 0; i < n; i++)
    if (fabs(xd[i]) > m) m = fabs(xd[i]);
  return m;
}

/* sum of (x w)^2, summed in index order as the library does */
static double v_wsqrsum(N_Vector x, N_Vector w) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x), *wd = DAT(w);
  double s = 0.0;
  for (sunindextype i = 0; i < n; i++) {
    double p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

static double v_wsqrsummask(N_Vector x, N_Vector w, N_Vector id) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x), *wd = DAT(w), *md = DAT(id);
  double s = 0.0;
  for (sunindextype i = 0; i < n; i++) {
    if (md[i] > 0.0) {
      double p = xd[i] * wd[i];
      s += p * p;
    }
  }
  return s;
}

static double v_wrmsnorm(N_Vector x, N_Vector w) { return sqrt(v_wsqrsum(x, w) / (double)LEN(x)); }

static double v_wrmsnormmask(N_Vector x, N_Vector w, N_Vector id) {
  return sqrt(v_wsqrsummask(x, w, id) / (double)LEN(x));
}

static double v_min(N_Vector x) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double m = xd[0];
  for (sunindextype i = 1; i < n; i++)
    if (xd[i] < m) m = xd[i];
  return m;
}

static void v_compare(double c, N_Vector x, N_Vector z) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

static booleantype v_invtest(N_Vector x, N_Vector z) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double *zd = DAT(z);
  booleantype ok = SUNTRUE;
  for (sunindextype i = 0; i < n; i++) {
    if (xd[i] == 0.0) ok = SUNFALSE;
    else zd[i] = 1.0 / xd[i];
  }
  return ok;
}

/* m_i = 1 where constraint c_i (±1: ≥/≤ 0, ±2: >/< 0) is violated by x_i */
static booleantype v_constrmask(N_Vector c, N_Vector x, N_Vector m) {
  sunindextype n = LEN(x);
  const double *cd = DAT(c), *xd = DAT(x);
  double *md = DAT(m);
  booleantype ok = SUNTRUE;
  for (sunindextype i = 0; i < n; i++) {
    md[i] = 0.0;
    if (cd[i] == 0.0) continue;
    double p = xd[i] * cd[i];
    if ((fabs(cd[i]) > 1.5 && p <= 0.0) || (fabs(cd[i]) > 0.5 && p < 0.0)) {
      md[i] = 1.0;
      ok = SUNFALSE;
    }
  }
  return ok;
}

static double v_minquotient(N_Vector num, N_Vector den) {
  sunindextype n = LEN(num);
  const double *nd = DAT(num), *dd = DAT(den);
  int first = 1;
  double m = DBL_MAX; /* the library's BIG_REAL, returned when every denominator is 0 */
  for (sunindextype i = 0; i < n; i++) {
    if (dd[i] == 0.0) continue;
    double q = nd[i] / dd[i];
    m = first ? q : (m < q ? m : q); /* the library's SUNMIN(m, q) */
    first = 0;
  }
  return m;
}

/* Fused operations. Without them the library falls back to z = c0 X0, then
 * z = c_i X_i + z for i = 1 … (N_VLinearCombination), and Z_i = a_i x + Y_i
 * (N_VScaleAddMulti), each one N_VScale/N_VLinearSum pass. These do the same
 * arithmetic per element in one pass over the elements. */
static int v_linearcombination(int nv, double *c, N_Vector *X, N_Vector z) {
  if (nv < 1) return -1;
  for (int i = 1; i < nv; i++)
    if (X[i] == z) { /* the passes read the partial sum: do them as the library does */
      v_scale(c[0], X[0], z);
      for (int k = 1; k < nv; k++) v_linearsum(c[k], X[k], 1.0, z, z);
      return 0;
    }
  sunindextype n = LEN(z);
  double *zd = DAT(z);
  const double *x0 = DAT(X[0]);
  for (sunindextype j = 0; j < n; j++) {
    double s = c[0] * x0[j];
    for (int i = 1; i < nv; i++) s += c[i] * DAT(X[i])[j];
    zd[j] = s;
  }
  return 0;
}

static int v_scaleaddmulti(int nv, double *a, N_Vector x, N_Vector *Y, N_Vector *Z) {
  if (nv < 1) return -1;
  for (int i = 0; i < nv; i++) v_linearsum(a[i], x, 1.0, Y[i], Z[i]);
  return 0;
}

void clim_fast_vector_ops(N_Vector v) {
  if (!v || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) return;
  struct _generic_N_Vector_Ops *o = v->ops;
  o->nvlinearsum = v_linearsum;
  o->nvconst = v_const;
  o->nvprod = v_prod;
  o->nvdiv = v_div;
  o->nvscale = v_scale;
  o->nvabs = v_abs;
  o->nvinv = v_inv;
  o->nvaddconst = v_addconst;
  o->nvdotprod = v_dotprod;
  o->nvmaxnorm = v_maxnorm;
  o->nvwrmsnorm = v_wrmsnorm;
  o->nvwrmsnormmask = v_wrmsnormmask;
  o->nvmin = v_min;
  o->nvcompare = v_compare;
  o->nvinvtest = v_invtest;
  o->nvconstrmask = v_constrmask;
  o->nvminquotient = v_minquotient;
  o->nvlinearcombination = v_linearcombination;
  o->nvscaleaddmulti = v_scaleaddmulti;
  /* the local (serial: the same) reductions CVODE may call instead */
  o->nvdotprodlocal = v_dotprod;
  o->nvmaxnormlocal = v_maxnorm;
  o->nvminlocal = v_min;
  o->nvinvtestlocal = v_invtest;
  o->nvconstrmasklocal = v_constrmask;
  o->nvminquotientlocal = v_minquotient;
  o->nvwsqrsumlocal = v_wsqrsum;
  o->nvwsqrsummasklocal = v_wsqrsummask;
}

/* ---------------- band matrix operations ---------------- */
/* Storage (SUNMATRIX_BAND): column j is cols[j], element (i, j) at
 * cols[j][i − j + s_mu], rows i − j in [−mu, ml]; ldim = s_mu + ml + 1. */

#define BC(A) SM_CONTENT_B(A)

static int same_shape(SUNMatrix A, SUNMatrix B) {
  return SUNMatGetID(A) == SUNMATRIX_BAND && SUNMatGetID(B) == SUNMATRIX_BAND && BC(A)->N == BC(B)->N &&
         BC(A)->M == BC(B)->M && BC(A)->mu == BC(B)->mu && BC(A)->ml == BC(B)->ml &&
         BC(A)->s_mu == BC(B)->s_mu;
}

static int m_zero(SUNMatrix A) {
  memset(BC(A)->data, 0, (size_t)BC(A)->ldata * sizeof(double));
  return SUNMAT_SUCCESS;
}

/* B = A (B zeroed first, as the library does, so that its fill-in rows are 0) */
static int m_copy(SUNMatrix A, SUNMatrix B) {
  if (!same_shape(A, B)) return SUNMatCopy_Band(A, B); /* the library grows B if needed */
  memcpy(BC(B)->data, BC(A)->data, (size_t)BC(A)->ldata * sizeof(double));
  sunindextype n = BC(B)->N, ld = BC(B)->ldim, top = BC(B)->s_mu - BC(B)->mu;
  for (sunindextype j = 0; j < n && top > 0; j++) memset(BC(B)->data + j * ld, 0, (size_t)top * sizeof(double));
  return SUNMAT_SUCCESS;
}

/* A = c A + I on the band */
static int m_scaleaddi(double c, SUNMatrix A) {
  sunindextype n = BC(A)->N, mu = BC(A)->mu, ml = BC(A)->ml;
  for (sunindextype j = 0; j < n; j++) {
    double *col = BC(A)->cols[j] + BC(A)->s_mu;
    for (sunindextype i = -mu; i <= ml; i++) col[i] *= c;
    col[0] += 1.0;
  }
  return SUNMAT_SUCCESS;
}

static SUNMatrix m_clone(SUNMatrix A) {
  SUNMatrix B = SUNMatClone_Band(A);
  if (B) clim_fast_band_ops(B);
  return B;
}

void clim_fast_band_ops(SUNMatrix A) {
  if (!A || SUNMatGetID(A) != SUNMATRIX_BAND) return;
  A->ops->zero = m_zero;
  A->ops->copy = m_copy;
  A->ops->scaleaddi = m_scaleaddi;
  A->ops->clone = m_clone;
}

/* ---------------- band LU (a direct SUNLinearSolver) ---------------- */

typedef struct {
  sunindextype n;
  sunindextype *piv; /* row interchanged with row k at step k */
  sunindextype uw;   /* upper bandwidth of the factor U */
  sunindextype w;    /* row stride of urow: s_mu (the largest uw) */
  double *rdiag;     /* 1 / u(k, k) */
  double *urow;      /* urow[k w + m − 1] = u(k, k + m) / u(k, k), m = 1 … uw: U's rows, scaled */
  double *lrow;      /* lrow[i ml + m − 1] = the multiplier of row i in column i − m (rows without interchanges) */
  int swapped;       /* rows were interchanged: the forward solve follows the columns */
  sunindextype last_flag;
} band_lu;

#define LU(S) ((band_lu *)(S)->content)

static SUNLinearSolver_Type lu_type(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID lu_id(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_CUSTOM;
}

static int lu_init(SUNLinearSolver S) {
  LU(S)->last_flag = 0;
  return SUNLS_SUCCESS;
}

/* Factor A = P L U in place. Column k of L is stored as the multipliers
 * −a(i,k)/a(k,k) (a reciprocal times a(i,k), as the library computes them)
 * below the diagonal; U, with the fill-in of the row interchanges, occupies
 * rows −s_mu … 0 of each column. *uw is the upper bandwidth of U: mu while no
 * rows were interchanged (the fill rows are then exactly 0, and the solve
 * skips them), s_mu otherwise. Returns 0, or k + 1 for a zero pivot in
 * column k. */
static sunindextype band_factor(SUNMatrix A, sunindextype *piv, sunindextype *uw, int *swapped_out) {
  sunindextype n = BC(A)->N, mu = BC(A)->mu, ml = BC(A)->ml, smu = BC(A)->s_mu, top = smu - mu;
  double **cols = BC(A)->cols;
  for (sunindextype j = 0; j < n && top > 0; j++) memset(cols[j], 0, (size_t)top * sizeof(double));
  int swapped = 0;
  *swapped_out = 0;
  for (sunindextype k = 0; k < n - 1; k++) {
    double *ck = cols[k] + smu; /* ck[i - k] = a(i, k) */
    sunindextype last = k + ml < n - 1 ? k + ml : n - 1;
    sunindextype l = k;
    double big = fabs(ck[0]);
    for (sunindextype i = k + 1; i <= last; i++)
      if (fabs(ck[i - k]) > big) {
        big = fabs(ck[i - k]);
        l = i;
      }
    piv[k] = l;
    if (ck[l - k] == 0.0) return k + 1;
    int swap = (l != k);
    if (swap) {
      double t = ck[l - k];
      ck[l - k] = ck[0];
      ck[0] = t;
      swapped = 1;
    }
    double r = -1.0 / ck[0];
    for (sunindextype i = k + 1; i <= last; i++) ck[i - k] *= r;
    /* without an interchange so far, a(k, j) = 0 beyond j = k + mu */
    sunindextype reach = k + (swapped ? smu : mu), lastc = reach < n - 1 ? reach : n - 1;
    for (sunindextype j = k + 1; j <= lastc; j++) {
      double *cj = cols[j] + smu; /* cj[i - j] = a(i, j) */
      double akj = cj[l - j];
      if (swap) {
        cj[l - j] = cj[k - j];
        cj[k - j] = akj;
      }
      if (akj != 0.0)
        for (sunindextype i = k + 1; i <= last; i++) cj[i - j] += akj * ck[i - k];
    }
  }
  piv[n - 1] = n - 1;
  *uw = swapped ? smu : mu;
  *swapped_out = swapped;
  return cols[n - 1][smu] == 0.0 ? n : 0;
}

/* U's rows scaled by their diagonal, in row order: the back substitution
 * x_k = b_k / u_kk − Σ_m (u_k,k+m / u_kk) x_k+m then needs no division, and
 * its chain from x_k+1 to x_k is one multiply and one subtraction (the
 * library divides in that chain: ~3x the latency; lu_solve was a fifth of a
 * site year's CPU time). Rounding differs from the library's solve in the
 * last bits (test_climate_linalg checks the solution to 1e-12). */
static void band_scale_rows(SUNMatrix A, band_lu *f) {
  sunindextype n = BC(A)->N, smu = BC(A)->s_mu, ml = BC(A)->ml, uw = f->uw, w = f->w;
  double **cols = BC(A)->cols;
  for (sunindextype k = 0; k < n; k++) {
    double r = 1.0 / cols[k][smu];
    f->rdiag[k] = r;
    sunindextype top = k + uw < n - 1 ? uw : n - 1 - k;
    double *u = f->urow + k * w;
    for (sunindextype m = 1; m <= top; m++) u[m - 1] = cols[k + m][smu - m] * r; /* u(k, k + m) */
    if (!f->swapped) {
      sunindextype left = k < ml ? k : ml;
      double *l = f->lrow + k * ml;
      for (sunindextype m = 1; m <= left; m++) l[m - 1] = cols[k - m][smu + m]; /* column k − m, row k */
    }
  }
}

/* b = A^-1 b with the factors of band_factor and band_scale_rows. Each sweep
 * carries the value just computed in a register (prev): the chain from one
 * row to the next is one multiply and one add, with no store and reload. */
static void band_solve(SUNMatrix A, const band_lu *f, double *b) {
  sunindextype n = BC(A)->N, ml = BC(A)->ml, smu = BC(A)->s_mu, uw = f->uw, w = f->w;
  if (f->swapped) { /* L y = P b, the interchanges in order */
    double **cols = BC(A)->cols;
    const sunindextype *piv = f->piv;
    for (sunindextype k = 0; k < n - 1; k++) {
      sunindextype l = piv[k];
      double bk = b[l];
      if (l != k) {
        b[l] = b[k];
        b[k] = bk;
      }
      const double *ck = cols[k] + smu;
      sunindextype last = k + ml < n - 1 ? k + ml : n - 1;
      for (sunindextype i = k + 1; i <= last; i++) b[i] += bk * ck[i - k];
    }
  } else if (ml > 0) { /* L y = b by rows: the same sums in the same order as by columns */
    double prev = b[0];
    for (sunindextype i = 1; i < n; i++) {
      const double *l = f->lrow + i * ml;
      sunindextype left = i < ml ? i : ml;
      double s = b[i];
      for (sunindextype m = left; m >= 2; m--) s += b[i - m] * l[m - 1];
      s += prev * l[0];
      b[i] = prev = s;
    }
  }
  double prev = 0.0;
  for (sunindextype k = n - 1; k >= 0; k--) { /* U x = y, row k scaled by 1/u_kk */
    const double *u = f->urow + k * w;
    sunindextype top = k + uw < n - 1 ? uw : n - 1 - k;
    double s = b[k] * f->rdiag[k];
    for (sunindextype m = top; m >= 2; m--) s -= u[m - 1] * b[k + m];
    if (top >= 1) s -= u[0] * prev;
    b[k] = prev = s;
  }
}

static int lu_setup(SUNLinearSolver S, SUNMatrix A) {
  if (!A || SUNMatGetID(A) != SUNMATRIX_BAND || BC(A)->N != LU(S)->n) {
    LU(S)->last_flag = SUNLS_ILL_INPUT;
    return SUNLS_ILL_INPUT;
  }
  LU(S)->last_flag = band_factor(A, LU(S)->piv, &LU(S)->uw, &LU(S)->swapped);
  if (LU(S)->last_flag > 0) return SUNLS_LUFACT_FAIL;
  band_scale_rows(A, LU(S));
  return SUNLS_SUCCESS;
}

static int lu_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, double tol) {
  (void)tol;
  double *xd = N_VGetArrayPointer(x);
  if (!A || !xd) {
    LU(S)->last_flag = SUNLS_MEM_NULL;
    return SUNLS_MEM_NULL;
  }
  if (x != b) memcpy(xd, N_VGetArrayPointer(b), (size_t)LU(S)->n * sizeof(double));
  band_solve(A, LU(S), xd);
  LU(S)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

static sunindextype lu_lastflag(SUNLinearSolver S) { return LU(S)->last_flag; }

static int lu_space(SUNLinearSolver S, long *lrw, long *liw) {
  *lrw = (long)LU(S)->n * (1 + (long)LU(S)->w);
  *liw = 3 + (long)LU(S)->n;
  return SUNLS_SUCCESS;
}

static int lu_free(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  if (S->content) {
    free(LU(S)->piv);
    free(LU(S)->rdiag);
    free(LU(S)->urow);
    free(LU(S)->lrow);
    free(S->content);
    S->content = NULL;
  }
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

SUNLinearSolver clim_band_lu(SUNMatrix A, SUNContext ctx) {
  if (!A || SUNMatGetID(A) != SUNMATRIX_BAND) return NULL;
  sunindextype n = BC(A)->N;
  /* the row interchanges fill U up to mu + ml above the diagonal */
  sunindextype need = BC(A)->mu + BC(A)->ml < n - 1 ? BC(A)->mu + BC(A)->ml : n - 1;
  if (BC(A)->s_mu < need) return NULL;
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return NULL;
  band_lu *c = calloc(1, sizeof *c);
  sunindextype w = BC(A)->s_mu > 0 ? BC(A)->s_mu : 1;
  if (c) {
    c->piv = malloc((size_t)n * sizeof *c->piv);
    c->rdiag = malloc((size_t)n * sizeof *c->rdiag);
    c->urow = malloc((size_t)n * (size_t)w * sizeof *c->urow);
    c->lrow = malloc((size_t)n * (size_t)(BC(A)->ml > 0 ? BC(A)->ml : 1) * sizeof *c->lrow);
  }
  if (!c || !c->piv || !c->rdiag || !c->urow || !c->lrow) {
    if (c) {
      free(c->piv);
      free(c->rdiag);
      free(c->urow);
      free(c->lrow);
    }
    free(c);
    SUNLinSolFreeEmpty(S);
    return NULL;
  }
  c->n = n;
  c->w = w;
  S->content = c;
  S->ops->gettype = lu_type;
  S->ops->getid = lu_id;
  S->ops->initialize = lu_init;
  S->ops->setup = lu_setup;
  S->ops->solve = lu_solve;
  S->ops->lastflag = lu_lastflag;
  S->ops->space = lu_space;
  S->ops->free = lu_free;
  return S;
}
