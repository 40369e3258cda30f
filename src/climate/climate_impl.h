/* climate_impl.h — private: the saren_climate object shared by column.c
 * (grid, RHS, roots, phases, queries), cvode.c (integrator) and forcing.c
 * (site forcing). */
#ifndef SAREN_CLIMATE_IMPL_H
#define SAREN_CLIMATE_IMPL_H

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "column.h"

enum { IT = 0, IR = 1, IW = 2, IF = 3 }; /* offsets in a layer: T, rho, w, T_flat */

struct saren_climate {
  col_params p;
  saren_climate_def def;
  col_forcing_fn force;
  void *fctx;
  void (*fctx_free)(void *); /* owned forcing context (site version), or NULL */

  int N, nv, n;      /* layers, unknowns per layer, total unknowns */
  double *zc, *dz, *h; /* centre depth [m], thickness [m], centre spacing h[j] = zc[j+1]-zc[j] */
  double n_c;        /* contacts per m^3 */
  double R_grain;    /* grain radius [m] */
  double w_per_v;    /* w [kg m^-3] per bridge volume V [m^3]: rho_w n_c */
  double w_eps;      /* residual water scale of the ABSENT-phase drying tail [kg m^-3] */
  double c_top;      /* 2k/dz_0 [W m^-2 K^-1] */

  double t;          /* time of y */
  double *y;         /* state at t (length n) */
  signed char *phase;/* per layer */

  /* volume threshold */
  int th_on;
  double th_depth, th_v;

  /* CVODE */
  SUNContext sunctx;
  void *cv;
  N_Vector yv, atolv, cons;
  SUNMatrix A;
  SUNLinearSolver LS;
  int need_reinit;
  int cons_off;      /* constraints switched off for one stretch after a constraint failure */
  int nroots;
  int *rootsfound;
  double *ytmp;
  saren_climate_stats acc; /* counters summed over earlier re-initialisations */
  char cv_msg[200];        /* last message of CVODE's error handler */
  int last_event_layer;
};

/* column.c */
void col_rhs(saren_climate *c, double t, const double *y, double *ydot);
void col_roots(saren_climate *c, double t, const double *y, double *g);
double col_surface_temperature(saren_climate *c, double t, const double *y);
saren_status col_setup_grid(saren_climate *c, saren_error *err);
void col_initial_phases(saren_climate *c);
double col_rho_eq(const saren_climate *c, int j, const double *y);
double col_kex(const saren_climate *c, int j, const double *y, double p);
double col_stiffness_ratio(saren_climate *c);

/* cvode.c */
saren_status cv_setup(saren_climate *c, saren_error *err);
void cv_free(saren_climate *c);

#endif
