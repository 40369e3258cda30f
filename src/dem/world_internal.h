/* Private layout of saren_world (hot data in flat arrays). */
#ifndef SAREN_DEM_WORLD_INTERNAL_H
#define SAREN_DEM_WORLD_INTERNAL_H

#include "saren/contact.h"
#include "saren/dem.h"

#define SAREN_MAX_WALLS 8

/* Grain–grain pair list (sorted by (i, j), i < j) with contact history. */
typedef struct pair_list {
  int n, cap;
  int *i, *j;
  double *xi_t, *xi_r;    /* tangential and rolling spring displacements [m] */
  double *pull;           /* bridge pull at the contact's last evaluation [N] (0: none; the wake rule's reference) */
  unsigned char *bridge;  /* 1: a liquid bridge exists (formed on contact, kept until rupture) */
} pair_list;

typedef struct wall {
  int active;
  double x0, y0, x1, y1;   /* segment ends [m] */
  double ux, uy, len;      /* unit direction and length */
  /* per-grain history against this wall (indexed like the grains) */
  double *xi_t, *xi_r, *pull;
  unsigned char *bridge;
} wall;

struct saren_world {
  saren_world_def def;
  int n, cap, next_id;
  /* hot state */
  double *x, *y, *vx, *vy, *w;   /* position [m], velocity [m/s], angular velocity [rad/s] */
  double *fx, *fy, *tq;          /* force [N], torque [N m] */
  double *r, *m, *inv_m, *inv_i; /* radius, mass, 1/m, 1/I (0 for fixed grains) */
  double *x0, *y0;               /* positions at the last neighbour-list build */
  unsigned char *fixed;
  int *id;
  double *still;                 /* time a grain has been slower than sleep_speed [s] */
  unsigned char *asleep;         /* 1: asleep; 2: asleep, wakes after this force pass (force.c) */
  /* moving grains (mobile and awake): derived from asleep[] and fixed[], never saved */
  int *awake, nawake;            /* their indices, ascending */
  int awake_dirty;               /* 1: a grain woke or indices changed: rebuild awake[] from asleep[] */
  int *woken, nwoken;            /* grains woken by a neighbour during the force pass */
  int *active, nactive, active_cap; /* pair indices with a moving grain, ascending (a superset is allowed) */
  int active_dirty;              /* 1: rebuild active[] before the next force pass */
  int active_awake;              /* nawake when active[] was built */
  /* walls */
  wall walls[SAREN_MAX_WALLS];
  int nwalls;
  /* neighbours */
  pair_list pairs, spare;
  double skin, cutoff_extra;     /* list cutoff: r_i + r_j + cutoff_extra (rupture_max + skin) */
  int *cell_head, *cell_next, ncx, ncy, ncell_cap;
  double cell_size, cx0, cy0;
  /* derived parameters */
  double k, kt, eta, eta_t, dt, t_c, r_max, r_min;
  /* liquid bridges: one volume for every contact (uniform mode, saren_world_set_bridge_volume)
   * or one per grain (per-grain mode, saren_world_set_grain_volumes; pair V_ij = sqrt(V_i V_j)) */
  saren_bridge_law bridge;       /* gamma, cos phi, s_min (both modes); volume, rupture (uniform mode) */
  int wet;                       /* uniform mode: V > 0 */
  int per_grain;                 /* 1: per-grain mode */
  double *gv;                    /* per grain: V_i [m^3] (per-grain mode; 0: dry) */
  double *gr;                    /* 2 S_c(V_i) = (1 + phi/2) V_i^(1/3) [m]: at a wall, and for pairs with V_j = V_i */
  double *gq;                    /* sqrt(V_i) [m^1.5]: V_ij = gq_i gq_j */
  double *gg;                    /* sqrt(gr_i) [m^0.5]: 2 S_c(V_ij) = gg_i gg_j */
  double rupture_max;            /* largest rupture separation of any contact [m] (uniform: bridge.rupture) */
  /* domain */
  int has_domain;
  int domain_dirty;              /* a grain may sit outside the domain without having moved (added, domain set) */
  double dxmin, dxmax, dymin, dymax, x_edge, y_edge;
  /* bookkeeping */
  double time;
  int prepared, need_rebuild;
  saren_world_stats stats;
};

/* neighbor.c */
saren_status saren_dem_build_pairs(saren_world *w, saren_error *err);
int saren_dem_needs_rebuild(const saren_world *w);
/* force.c */
saren_status saren_dem_forces(saren_world *w, saren_error *err);
/* world.c */
void saren_dem_compact(saren_world *w, const unsigned char *remove);
void saren_dem_refresh_awake(saren_world *w);
saren_status saren_dem_refresh_active(saren_world *w);

/* A grain that cannot move this step: glued, or asleep (asleep[] 1 or 2). */
static inline int saren_dem_frozen(const saren_world *w, int i) { return w->fixed[i] || w->asleep[i]; }

#endif
