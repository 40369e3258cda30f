/* DEM-mode slope: a 2D DEM strip of the slope, a scaled analogue of the site
 * profile (saren/slope_dem.h). Drives a saren_world (saren/dem.h) without
 * touching its internals: glued bed grains, one upper wall, an open lower end,
 * a bridge volume per grain by depth (or one for all), sleeping for the grains at rest. */
#include <gsl/gsl_fit.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "saren/slope_dem.h"
#include "season_out.h"

#define DEG (SAREN_PI / 180.0)
/* Generation: column spacing and vertical spacing of generated grains / d_max
 * (> 1 so no two generated grains overlap; the columns settle by < 10% of d). */
#define GEN_SPACING 1.1
/* x jitter of a generated grain / d_max (keeps column spacing >= d_max) */
#define GEN_JITTER 0.05
/* Gap between glued bed grains and clearance of new grains / r_min (numerical, << a grain) */
#define BED_GAP 0.02
/* Reach (in d_max) from the lower end within which a grain dropping under the bed left over
 * the end: a wet grain was seen 3.5 d_max back under the bed row (test_dem_constant) */
#define EDGE_SWING_D 10.0
/* Steps between at-rest checks (as the repose scene) */
#define CHECK_STEPS 200

struct saren_slope_dem {
  saren_slope_dem_def def;
  saren_world *w;
  int cap;                  /* world capacity = largest number of grains ever added (ids < cap) */
  double scale, x0p, z0p;   /* site profile origin: x_site = x0p + x/scale, z_site = z0p + z/scale */
  double L, zmax;           /* strip length and top [m] */
  double dmean, dmax, rmin, g;
  int n_bed, n_added;
  double cw;                /* view cell width (strip) [m] */
  double *bed_top;          /* per cell, strip [m] */
  double *surf;             /* per cell: highest mobile grain top (strip), NAN if none */
  saren_slope view;         /* site-equivalent cells */
  /* per grain id */
  double *rad, *xs, *ys, *xreach;
  unsigned char *was, *now;
  int *cross;               /* per cell */
  double *gdepth, *gv;      /* per world index: depth below the free surface, V (relax_profile) */
  double *ctop;             /* per cell: free surface incl. bed grains (scratch of grain_depths) */
  double vmin, vmax;        /* range of the grains' V at the last relaxation */
  gsl_rng *rng;
  double budget;            /* deposit not yet made into grains: solid area [m^2] (strip) */
  saren_slope_dem_stats st;
  long woken0;              /* world's wake_woken before this relaxation's change of V (relax_log) */
};

void saren_slope_dem_def_default(saren_slope_dem_def *d) {
  memset(d, 0, sizeof *d);
  d->world = saren_default_world_def();
  saren_slope_def sd;
  saren_slope_def_default(&sd);
  d->profile_x = sd.profile_x;
  d->profile_z = sd.profile_z;
  d->rho_bulk = sd.rho_bulk;
  d->h_cover = sd.h_cover;
  d->gravity = 3.7;            /* Mars (paper §4) */
  d->tc_per_dt = 50.0;         /* docs/model.md §1 */
  d->skin = 0.6;               /* docs/season.md "The 3000-grain year": the same bits as 0.2 r_max, 0.63x the CPU */
  d->grains = 3000;            /* a strip of ~3000 grains */
  d->layers = 4.0;             /* assumption: a few grains of loose sand over the bed */
  d->mean_diameter = 250e-6;   /* paper Fig. 2 */
  d->diameter_spread = 50e-6;  /* paper §3.3 */
  d->v_wet = 2e-18;            /* paper Fig. 2: the Mars point */
  d->seed = 1;
  d->cell_grains = 1.0;
  d->slope_window = 16.0;      /* grain-scale roughness ~0.3 d gives ~1 deg noise in a 16-cell fit */
  d->move_min = 1.0;
  d->track_grains = 2;
  d->rest_speed = 0.01;        /* as repose (saren/scene.h) */
  d->rest_time = 5.0;
  d->sleep_speed = 0.01;       /* docs/performance.md: sleeping at 0.01 / 1 leaves theta_r within the seed spread */
  d->sleep_time = 1.0;
  d->wake = SAREN_WAKE_ALL;    /* docs/season.md "DEM mode": yield delays the onset and saves ~10 % */
  d->wake_force = 0.0;
  d->wake_rings = 1;
  d->settle_time_max = 10.0;
  d->relax_time_max = 5.0;
  d->reserve = 0.2;
  d->v_depth = SAREN_DEM_V_PROFILE;
  d->depth_scale = 1.0;        /* real grain depths (slope_dem.h) */
  d->v_cap = 0;                /* V beyond the Willett range refused */
}

int saren_slope_dem_keys(saren_slope_dem_def *d, saren_key *k) {
  int n = 0;
#define K(name, type, ptr, lo, hi, unit, help) k[n++] = (saren_key){name, type, ptr, lo, hi, NULL, unit, help, 0}
  K("dem.grains", SAREN_KEY_INT, &d->grains, 10, 1e6, "", "mobile grains in the strip (~3000); sets the strip's scale");
  K("dem.layers", SAREN_KEY_DOUBLE, &d->layers, 1, 100, "grains", "sand thickness in grains (assumption: a few)");
  K("dem.mean_diameter", SAREN_KEY_DOUBLE, &d->mean_diameter, 1e-6, 0.01, "m", "mean grain diameter (paper Fig. 2: 250e-6)");
  K("dem.diameter_spread", SAREN_KEY_DOUBLE, &d->diameter_spread, 0, 0.01, "m", "diameters uniform in mean +- spread (paper §3.3: 50e-6)");
  K("dem.v_wet", SAREN_KEY_DOUBLE, &d->v_wet, 0, 1e-12, "m^3", "bridge volume of the wet deposit (paper Fig. 2: 2e-18)");
  K("dem.seed", SAREN_KEY_INT, &d->seed, 0, 2147483647.0, "", "seed of grain sizes and positions (an ensemble member's: 31 bits)");
  K("dem.gravity", SAREN_KEY_DOUBLE, &d->gravity, 1e-3, 100, "m s-2", "gravity (3.7 Mars)");
  K("dem.k", SAREN_KEY_DOUBLE, &d->world.k, 1e-6, 1e12, "N m-1", "normal stiffness (repose default 10, docs/performance.md)");
  K("dem.tc_per_dt", SAREN_KEY_DOUBLE, &d->tc_per_dt, 2, 1e6, "", "t_c / dt (docs/model.md §1: 50)");
  K("dem.skin", SAREN_KEY_DOUBLE, &d->skin, 0, 10, "d_mean", "neighbour-list skin: the pair list is rebuilt when a grain has moved half of it; changes the cost, not the result (0: 0.2 of the largest radius; docs/season.md)");
  K("dem.mu", SAREN_KEY_DOUBLE, &d->world.mu, 0, 10, "", "sliding friction (paper §3.3: 0.6)");
  K("dem.mu_r", SAREN_KEY_DOUBLE, &d->world.mu_r, 0, 10, "", "rolling friction (0.1: 30 deg dry, docs/repose.md; paper Table 1: 0.075)");
  K("dem.cell_grains", SAREN_KEY_DOUBLE, &d->cell_grains, 0.5, 100, "d_mean", "output cell width");
  K("dem.slope_window", SAREN_KEY_DOUBLE, &d->slope_window, 2, 1000, "d_mean", "fit window of the steepest free-surface slope");
  K("dem.move_min", SAREN_KEY_DOUBLE, &d->move_min, 0.01, 100, "d_mean", "a grain displaced more than this moved");
  K("dem.track_grains", SAREN_KEY_INT, &d->track_grains, 1, 1000, "", "moved grains crossing a cell that mark a track");
  K("dem.rest_speed", SAREN_KEY_DOUBLE, &d->rest_speed, 1e-9, 1, "sqrt(g d)", "at rest: largest speed below this (as repose)");
  K("dem.rest_time", SAREN_KEY_DOUBLE, &d->rest_time, 0, 1e4, "sqrt(d/g)", "... for this long (as repose)");
  K("dem.sleep_speed", SAREN_KEY_DOUBLE, &d->sleep_speed, 0, 1, "sqrt(g d)", "grains slower than this sleep (0: off; docs/performance.md)");
  K("dem.sleep_time", SAREN_KEY_DOUBLE, &d->sleep_time, 0, 1e4, "sqrt(d/g)", "... after this long");
  k[n++] = (saren_key){"dem.wake", SAREN_KEY_ENUM, &d->wake, 0, 0, "all|yield", "",
                       "what a change of V wakes: every grain, or sleepers with a contact it can move (docs/season.md)", 0};
  K("dem.wake_force", SAREN_KEY_DOUBLE, &d->wake_force, 0, 1e3, "m g", "yield: new Coulomb excess or lost pull that wakes a grain");
  K("dem.wake_rings", SAREN_KEY_INT, &d->wake_rings, 0, 100, "contacts", "yield: also wake the sleepers this many contacts away");
  K("dem.settle_time_max", SAREN_KEY_DOUBLE, &d->settle_time_max, 1e-3, 1e4, "s", "limit of the initial wet settling");
  K("dem.relax_time_max", SAREN_KEY_DOUBLE, &d->relax_time_max, 1e-3, 1e4, "s", "limit of one relaxation (counted if hit)");
  K("dem.relax_every", SAREN_KEY_BOOL, &d->relax_every, 0, 0, "", "relax at every V event (default: only when V falls below the driest V the unchanged strip stood at)");
  k[n++] = (saren_key){"dem.v_depth", SAREN_KEY_ENUM, &d->v_depth, 0, 0, "profile|sensitive", "",
                       "each grain's V at its depth below the free surface, or V at season.depth for all", 0};
  K("dem.depth_scale", SAREN_KEY_DOUBLE, &d->depth_scale, 1e-3, 1e6, "", "climate depth per strip depth (1: real grain depths; 1/scale: site-equivalent)");
  k[n++] = (saren_key){"dem.v_cap", SAREN_KEY_BOOL, &d->v_cap, 0, 1, NULL, "",
                       "hold a grain's V beyond the Willett range (V/R^3 >= 1e-3: an ice-bonded or cemented contact) at "
                       "0.999e-3 R^3 instead of refusing the run (counted in the summary)", 0};
  K("dem.reserve", SAREN_KEY_DOUBLE, &d->reserve, 0, 10, "", "capacity for deposited grains, fraction of dem.grains");
#undef K
  return n;
}

void saren_slope_dem_free(saren_slope_dem *s) {
  if (!s) return;
  saren_world_destroy(s->w);
  free(s->bed_top); free(s->surf);
  free(s->rad); free(s->xs); free(s->ys); free(s->xreach); free(s->was); free(s->now); free(s->cross);
  free(s->gdepth); free(s->gv); free(s->ctop);
  saren_slope_free(&s->view);
  if (s->rng) gsl_rng_free(s->rng);
  free(s);
}

static double grain_mass(const saren_slope_dem *s, double r) {
  double rho = s->def.world.density;
  return s->def.world.disk_mass ? rho * SAREN_PI * r * r : rho * 4.0 / 3.0 * SAREN_PI * r * r * r;
}

/* Lowest centre height for a grain of radius r at x that clears every grain
 * in the world by `gap` (touching from above); floor_y if none is in reach. */
static double clear_height(const saren_slope_dem *s, double x, double r, double gap, double floor_y) {
  saren_grains g = saren_world_grains(s->w);
  double y = floor_y;
  for (int j = 0; j < g.n; j++) {
    double reach = g.r[j] + r + gap, dx = x - g.x[j];
    if (fabs(dx) >= reach) continue;
    double yy = g.y[j] + sqrt(reach * reach - dx * dx);
    if (yy > y) y = yy;
  }
  return y;
}

static int cell_of(const saren_slope_dem *s, double x) {
  int c = (int)floor(x / s->cw);
  if (c < 0) c = 0;
  if (c >= s->view.n) c = s->view.n - 1;
  return c;
}

/* Raise top[c] of every cell that the disk (x, y, r) overlaps in x to the disk's
 * highest point within the cell: y + r where the cell holds x, else y + sqrt(r^2 - d^2)
 * with d the distance from x to the cell's nearer edge. (Taking only the cell of the
 * centre left cells between the columns of a freshly settled wet deposit empty.) */
static void raise_cells(const saren_slope_dem *s, double *top, double x, double y, double r) {
  int ca = cell_of(s, x - r), cb = cell_of(s, x + r);
  for (int c = ca; c <= cb; c++) {
    double lo = c * s->cw, hi = lo + s->cw;
    double d = x < lo ? lo - x : x > hi ? x - hi : 0.0;
    if (d >= r) continue;
    double t = y + sqrt(r * r - d * d);
    if (isnan(top[c]) || t > top[c]) top[c] = t;
  }
}

/* Free surface per cell (the envelope of the sand grains over the cell) and the view's h. */
static void update_view(saren_slope_dem *s) {
  saren_grains g = saren_world_grains(s->w);
  int n = s->view.n;
  for (int c = 0; c < n; c++) s->surf[c] = NAN;
  for (int i = 0; i < g.n; i++) {
    if (g.fixed[i]) continue;
    if (g.x[i] < 0 || g.x[i] >= s->L) continue;
    raise_cells(s, s->surf, g.x[i], g.y[i], g.r[i]);
  }
  for (int c = 0; c < n; c++) {
    double h = isnan(s->surf[c]) ? 0.0 : s->surf[c] - s->bed_top[c];
    s->view.h[c] = (h > 0 ? h : 0.0) / s->scale;
  }
}

/* Least-squares slope dy/dx of the surface over cells [a, a+wn); sand_only:
 * every cell must hold sand (else returns NAN); otherwise bare cells use the bed top. */
#define WINDOW_STACK 256 /* windows up to this many cells fit on the stack */

static double window_slope(const saren_slope_dem *s, int a, int wn, int sand_only) {
  double xb[WINDOW_STACK], yb[WINDOW_STACK];
  double *x = wn <= WINDOW_STACK ? xb : malloc((size_t)wn * sizeof *x);
  double *y = wn <= WINDOW_STACK ? yb : malloc((size_t)wn * sizeof *y);
  double hmin = SAREN_DEM_SAND_D * s->dmean, slope = NAN;
  int ok = x && y && wn >= 2;
  for (int c = a; c < a + wn && ok; c++) {
    int sand = !isnan(s->surf[c]) && s->surf[c] - s->bed_top[c] >= hmin;
    if (sand_only && !sand) ok = 0;
    x[c - a] = (c + 0.5) * s->cw;
    y[c - a] = sand ? s->surf[c] : s->bed_top[c];
  }
  if (ok) { /* least squares y = c0 + c1 x (GSL) */
    double c0, cov00, cov01, cov11, sumsq;
    gsl_fit_linear(x, 1, y, 1, (size_t)wn, &c0, &slope, &cov00, &cov01, &cov11, &sumsq);
  }
  if (x != xb) free(x);
  if (y != yb) free(y);
  return slope;
}

static int window_cells(const saren_slope_dem *s) {
  int wn = (int)lround(s->def.slope_window / s->def.cell_grains);
  if (wn < 2) wn = 2;
  if (wn > s->view.n) wn = s->view.n;
  return wn;
}

double saren_slope_dem_steepest(const saren_slope_dem *s, double *x_at) {
  int wn = window_cells(s);
  double best = -INFINITY;
  int bi = -1;
  for (int a = 0; a + wn <= s->view.n; a++) {
    double b = window_slope(s, a, wn, 1);
    if (isnan(b)) continue;
    if (-b > best) { best = -b; bi = a; }
  }
  if (x_at) *x_at = bi < 0 ? NAN : s->x0p + (bi + 0.5 * wn) * s->cw / s->scale;
  return bi < 0 ? -90.0 : atan(best) / DEG;
}

double saren_slope_dem_rsl_length(const saren_slope_dem *s, double t, double max_age) {
  return saren_slope_rsl_length(&s->view, t, max_age);
}

double saren_slope_dem_volume(const saren_slope_dem *s) { return saren_slope_volume(&s->view); }

const saren_slope *saren_slope_dem_view(const saren_slope_dem *s) { return &s->view; }
const saren_world *saren_slope_dem_world(const saren_slope_dem *s) { return s->w; }

saren_slope_dem_stats saren_slope_dem_get_stats(const saren_slope_dem *s) {
  saren_slope_dem_stats st = s->st;
  saren_world_stats ws = saren_world_get_stats(s->w);
  st.n_bed = s->n_bed;
  st.n_mobile = ws.n - s->n_bed;
  st.n_lost = ws.lost;
  st.wake_checks = ws.wake_checks;
  st.woken = ws.wake_woken;
  st.fast_forward_steps = ws.fast_forward_steps;
  st.dt = ws.dt;
  st.t_c = ws.t_c;
  st.depth_scale = s->def.depth_scale;
  return st;
}

saren_status saren_slope_dem_export(const saren_slope_dem *s, saren_slope *o, saren_error *err) {
  memset(o, 0, sizeof *o);
  int n = s->view.n;
  size_t b = (size_t)n * sizeof(double);
  o->x = malloc(b); o->zb = malloc(b); o->h = malloc(b); o->track_t = malloc(b); o->cover = malloc(b);
  o->flux = malloc(b); o->h_old = malloc(b); o->active = calloc((size_t)n, 1);
  if (!o->x || !o->zb || !o->h || !o->track_t || !o->cover || !o->flux || !o->h_old || !o->active) {
    saren_slope_free(o);
    return saren_fail(err, SAREN_ENOMEM, "slope dem: out of memory copying %d cells", n);
  }
  o->n = n; o->dx = s->view.dx; o->rho_bulk = s->view.rho_bulk; o->track_min = s->view.track_min; o->h_cover = s->view.h_cover;
  memcpy(o->x, s->view.x, b); memcpy(o->zb, s->view.zb, b); memcpy(o->h, s->view.h, b);
  memcpy(o->track_t, s->view.track_t, b); memcpy(o->cover, s->view.cover, b);
  memset(o->flux, 0, b); memset(o->h_old, 0, b);
  return SAREN_OK;
}

/* Step until at rest or t_max. Tracks the downslope-most x per grain id. */
static saren_status run_to_rest(saren_slope_dem *s, double t_max, int *at_rest, double *elapsed, double *sleep_share,
                                saren_error *err) {
  const double v_rest = s->def.rest_speed * sqrt(s->g * s->dmean);
  const double hold = s->def.rest_time * sqrt(s->dmean / s->g);
  saren_world_stats s0 = saren_world_get_stats(s->w);
  double t0 = s0.time, still = 0.0;
  long mob_sleep = 0, mob_all = 0;
  *at_rest = 0;
  for (;;) {
    saren_world_stats a = saren_world_get_stats(s->w);
    saren_status st = saren_world_step(s->w, CHECK_STEPS, err);
    if (st) return st;
    saren_world_stats b = saren_world_get_stats(s->w);
    long dsleep = b.sleeping_steps - a.sleeping_steps, dpart = b.particle_steps - a.particle_steps;
    long fixed_steps = (long)CHECK_STEPS * s->n_bed;
    long ms = dsleep - fixed_steps;
    if (ms < 0) ms = 0;
    mob_sleep += ms;
    mob_all += ms + dpart;
    s->st.particle_steps += dpart;
    s->st.mobile_sleeping += ms;
    saren_grains g = saren_world_grains(s->w);
    for (int i = 0; i < g.n; i++) {
      if (g.fixed[i]) continue;
      int id = g.id[i];
      if (g.x[i] > s->xreach[id]) s->xreach[id] = g.x[i];
    }
    int all_asleep = dpart == 0 && b.n == a.n; /* no mobile grain integrated in the whole chunk */
    if (b.max_speed < v_rest) still += CHECK_STEPS * b.dt;
    else still = 0.0;
    if (all_asleep || still >= hold) { *at_rest = 1; break; }
    if (b.time - t0 >= t_max) break;
  }
  *elapsed = saren_world_get_stats(s->w).time - t0;
  *sleep_share = mob_all > 0 ? (double)mob_sleep / (double)mob_all : 0.0;
  return SAREN_OK;
}

void saren_slope_dem_grain_depths(const saren_slope_dem *s, double *depth) {
  saren_grains g = saren_world_grains(s->w);
  int n = s->view.n;
  /* free surface per cell: the grains' envelope over the cell (bed grains included) */
  double *top = s->ctop;
  for (int c = 0; c < n; c++) top[c] = s->bed_top[c];
  for (int i = 0; i < g.n; i++) raise_cells(s, top, g.x[i], g.y[i], g.r[i]);
  for (int i = 0; i < g.n; i++) {
    double d = top[cell_of(s, g.x[i])] - g.y[i];
    depth[i] = d > 0 ? d : 0.0;
  }
}

void saren_slope_dem_v_range(const saren_slope_dem *s, double *vmin, double *vmax) {
  if (vmin) *vmin = s->vmin;
  if (vmax) *vmax = s->vmax;
}

static saren_status relax_body(saren_slope_dem *s, double t, int settle, saren_dem_flow *flow, double c0,
                               saren_error *err);

/* dem.v_cap: the largest V a grain of radius r is given */
static double v_cap_of(double r) { return SAREN_DEM_V_CAP_R3 * r * r * r; }

saren_status saren_slope_dem_relax(saren_slope_dem *s, double V, double t, int settle, saren_dem_flow *flow,
                                   saren_error *err) {
  double c0 = saren_thread_cpu_seconds();
  s->woken0 = saren_world_get_stats(s->w).wake_woken;
  if (s->def.v_cap) { /* the smallest grain sets the cap of the uniform V */
    saren_grains g = saren_world_grains(s->w);
    double rmin = INFINITY;
    for (int i = 0; i < g.n; i++) rmin = fmin(rmin, g.r[i]);
    if (g.n && V > v_cap_of(rmin)) { V = v_cap_of(rmin); s->st.v_capped += g.n; }
  }
  saren_status st = saren_world_set_bridge_volume(s->w, V, err);
  if (st) return st;
  s->vmin = s->vmax = V;
  return relax_body(s, t, settle, flow, c0, err);
}

saren_status saren_slope_dem_relax_profile(saren_slope_dem *s, saren_dem_vprofile vz, void *ctx, double t, int settle,
                                           saren_dem_flow *flow, saren_error *err) {
  double c0 = saren_thread_cpu_seconds();
  saren_grains g = saren_world_grains(s->w);
  saren_slope_dem_grain_depths(s, s->gdepth);
  for (int i = 0; i < g.n; i++) s->gdepth[i] *= s->def.depth_scale;
  saren_status st = vz(ctx, g.n, s->gdepth, s->gv, err);
  if (st) return st;
  for (int i = 0; s->def.v_cap && i < g.n; i++) { /* NaN and negative V stay for the world to refuse */
    if (s->gv[i] > v_cap_of(g.r[i])) { s->gv[i] = v_cap_of(g.r[i]); s->st.v_capped++; }
  }
  /* the world refuses a negative, NaN or too large V (naming the grain) */
  s->woken0 = saren_world_get_stats(s->w).wake_woken;
  if ((st = saren_world_set_grain_volumes(s->w, s->gv, err))) return st;
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < g.n; i++) {
    if (s->gv[i] < lo) lo = s->gv[i];
    if (s->gv[i] > hi) hi = s->gv[i];
  }
  s->vmin = g.n ? lo : 0.0;
  s->vmax = g.n ? hi : 0.0;
  return relax_body(s, t, settle, flow, c0, err);
}

/* SAREN_DEBUG_RELAX set: one line per relaxation on stderr (docs/performance.md, "Sleeping"):
 * steps, integrated and fast-forwarded steps, grains the change of V woke. */
static void relax_log(const saren_slope_dem *s, double t, const saren_dem_flow *f, const saren_world_stats *a) {
  saren_world_stats b = saren_world_get_stats(s->w);
  fprintf(stderr, "relax t %.0f s: %ld steps (%ld fast-forwarded), %ld grain-steps integrated, %ld grains woken by V, "
          "%d moved, %.3f s CPU\n", t, b.steps - a->steps, b.fast_forward_steps - a->fast_forward_steps,
          b.particle_steps - a->particle_steps, b.wake_woken - s->woken0, f->moved, f->cpu_time);
}

static saren_status relax_body(saren_slope_dem *s, double t, int settle, saren_dem_flow *flow, double c0,
                               saren_error *err) {
  saren_dem_flow f;
  memset(&f, 0, sizeof f);
  f.x_top = f.x_runout = NAN;
  saren_status st;
  saren_grains g = saren_world_grains(s->w);
  memset(s->was, 0, (size_t)s->cap);
  for (int i = 0; i < g.n; i++) {
    if (g.fixed[i]) continue;
    int id = g.id[i];
    s->was[id] = 1;
    s->xs[id] = g.x[i]; s->ys[id] = g.y[i]; s->xreach[id] = g.x[i];
  }
  const saren_world_stats w0 = saren_world_get_stats(s->w);
  int left0 = w0.removed_edge;
  double tmax = settle == 2 ? s->def.settle_time_max : s->def.relax_time_max;
  if ((st = run_to_rest(s, tmax, &f.at_rest, &f.sim_time, &f.sleep_share, err))) return st;
  saren_world_stats ws = saren_world_get_stats(s->w);
  f.left = ws.removed_edge - left0;
  s->st.n_left += f.left;
  g = saren_world_grains(s->w);
  memset(s->now, 0, (size_t)s->cap);
  const double dmin = s->def.move_min * s->dmean;
  double area = 0.0, xtop = INFINITY, xrun = -INFINITY;
  int n = s->view.n;
  memset(s->cross, 0, (size_t)n * sizeof *s->cross);
  for (int pass = 0; pass < 2; pass++) {
    /* pass 0: grains still on the strip; pass 1: grains that left */
    int count = pass == 0 ? g.n : s->cap;
    for (int k = 0; k < count; k++) {
      int id;
      double disp, xr;
      if (pass == 0) {
        if (g.fixed[k]) continue;
        id = g.id[k];
        s->now[id] = 1;
        if (!s->was[id]) continue;
        disp = hypot(g.x[k] - s->xs[id], g.y[k] - s->ys[id]);
        if (disp > f.max_disp) f.max_disp = disp;
        if (!(disp > dmin)) continue;
        xr = s->xreach[id];
      } else {
        id = k;
        if (!s->was[id] || s->now[id]) continue;
        xr = fmax(s->xreach[id], s->L);
      }
      f.moved++;
      f.mass += grain_mass(s, s->rad[id]);
      area += SAREN_PI * s->rad[id] * s->rad[id];
      if (s->xs[id] < xtop) xtop = s->xs[id];
      if (xr > xrun) xrun = xr;
      int ca = cell_of(s, fmin(s->xs[id], xr)), cb = cell_of(s, fmax(s->xs[id], xr));
      for (int c = ca; c <= cb; c++) s->cross[c]++;
    }
  }
  if (f.moved > 0) {
    f.x_top = s->x0p + xtop / s->scale;
    f.x_runout = s->x0p + fmin(xrun, s->L) / s->scale;
    double phi = s->st.solid_fraction > 0 ? s->st.solid_fraction : 1.0;
    f.volume = area / phi / (s->scale * s->scale);
    if (!settle)
      for (int c = 0; c < n; c++)
        if (s->cross[c] >= s->def.track_grains) { s->view.track_t[c] = t; s->view.cover[c] = 0.0; }
  }
  update_view(s);
  f.cpu_time = saren_thread_cpu_seconds() - c0;
  if (getenv("SAREN_DEBUG_RELAX")) relax_log(s, t, &f, &w0);
  s->st.relaxations++;
  if (!f.at_rest) s->st.not_at_rest++;
  s->st.sim_time += f.sim_time;
  s->st.cpu_time += f.cpu_time;
  if (flow) *flow = f;
  return SAREN_OK;
}

int saren_slope_dem_deposit(saren_slope_dem *s, double dh, double theta_max, saren_error *err) {
  if (!(dh > 0)) return 0;
  int n = s->view.n, wn = window_cells(s), elig = 0;
  double tmax = tan(theta_max * DEG);
  unsigned char *ok = (unsigned char *)s->cross; /* scratch */
  for (int c = 0; c < n; c++) {
    int a = c - wn / 2;
    if (a < 0) a = 0;
    if (a + wn > n) a = n - wn;
    double b = window_slope(s, a, wn, 0);
    ok[c] = !isnan(b) && -b < tmax;
    elig += ok[c];
  }
  /* cover on every track, as table mode (fines settle on the whole track) */
  for (int c = 0; c < n; c++) {
    if (isnan(s->view.track_t[c])) continue;
    s->view.cover[c] += dh;
    if (s->view.cover[c] >= s->view.h_cover * (1.0 - 1e-9)) { s->view.track_t[c] = NAN; s->view.cover[c] = 0.0; }
  }
  if (elig == 0) return 0;
  double phi = s->st.solid_fraction > 0 ? s->st.solid_fraction : 1.0;
  s->budget += dh * s->scale * s->cw * elig * phi;
  int inserted = 0;
  double gap = BED_GAP * s->rmin;
  for (;;) {
    if (s->n_added >= s->cap) break; /* reserve used up: the budget keeps accumulating (reported) */
    double r = 0.5 * (s->dmean + s->def.diameter_spread * (2.0 * gsl_rng_uniform(s->rng) - 1.0));
    if (s->budget < SAREN_PI * r * r) break;
    int pick = (int)gsl_rng_uniform_int(s->rng, (unsigned long)elig), c = 0;
    for (c = 0; c < n; c++)
      if (ok[c] && pick-- == 0) break;
    double x = (c + gsl_rng_uniform(s->rng)) * s->cw;
    if (x < r) x = r;
    if (x > s->L - r) x = s->L - r;
    double y = clear_height(s, x, r, gap, s->bed_top[c] + r);
    int i = saren_world_add_grain(s->w, x, y, r, 0);
    if (i < 0) return saren_fail(err, SAREN_ESTATE, "slope dem: could not insert a deposited grain at x = %g m", x), -1;
    saren_grains g = saren_world_grains(s->w);
    s->rad[g.id[i]] = r;
    s->n_added++;
    s->st.n_inserted++;
    s->budget -= SAREN_PI * r * r;
    s->st.deposited += SAREN_PI * r * r / phi / (s->scale * s->scale);
    inserted++;
  }
  /* restore the crossing counts' scratch use */
  memset(s->cross, 0, (size_t)n * sizeof *s->cross);
  return inserted;
}

/* The scaled profile: points (x, z) [m] from the lowest point, arclength. */
typedef struct dem_profile {
  int np;
  double PX[SAREN_LIST_MAX], PZ[SAREN_LIST_MAX], arc[SAREN_LIST_MAX];
} dem_profile;

static saren_status dem_check_def(const saren_slope_dem_def *d, saren_error *err) {
  const saren_list *px = &d->profile_x, *pz = &d->profile_z;
  if (px->n < 2 || px->n != pz->n)
    return saren_fail(err, SAREN_EINVAL, "slope dem: slope.profile_x and slope.profile_z need the same number (>= 2) of points (%d, %d)", px->n, pz->n);
  for (int i = 1; i < px->n; i++)
    if (!(px->v[i] > px->v[i - 1]))
      return saren_fail(err, SAREN_EINVAL, "slope dem: slope.profile_x must be strictly increasing (point %d)", i);
  if (d->grains < 1 || !(d->layers >= 1) || !(d->mean_diameter > 0) || d->diameter_spread < 0 ||
      d->diameter_spread >= d->mean_diameter || !(d->gravity > 0) || !(d->tc_per_dt >= 2) || !(d->cell_grains > 0) ||
      !(d->slope_window >= 2) || !(d->v_wet >= 0) || d->track_grains < 1 || !(d->rho_bulk > 0) || !(d->h_cover > 0))
    return saren_fail(err, SAREN_EINVAL, "slope dem: dem.grains >= 1, dem.layers >= 1, 0 <= dem.diameter_spread < dem.mean_diameter, "
                      "dem.gravity > 0, dem.tc_per_dt >= 2, dem.slope_window >= 2, dem.v_wet >= 0 required");
  return SAREN_OK;
}

/* Grain sizes, the strip's length and scale, the scaled profile. */
static void dem_scale(saren_slope_dem *s, const saren_slope_dem_def *d, dem_profile *p) {
  const saren_list *px = &d->profile_x, *pz = &d->profile_z;
  s->def = *d;
  s->dmean = d->mean_diameter;
  s->dmax = d->mean_diameter + d->diameter_spread;
  s->rmin = 0.5 * (d->mean_diameter - d->diameter_spread);
  s->g = d->gravity;
  double colsp = GEN_SPACING * s->dmax;
  int ncol = (int)ceil(d->grains / d->layers);
  s->L = ncol * colsp;
  double site_len = px->v[px->n - 1] - px->v[0];
  s->scale = s->L / site_len;
  s->x0p = px->v[0];
  double zmin = INFINITY, zmx = -INFINITY;
  for (int i = 0; i < pz->n; i++) { zmin = fmin(zmin, pz->v[i]); zmx = fmax(zmx, pz->v[i]); }
  s->z0p = zmin;
  s->zmax = (zmx - zmin) * s->scale;
  p->np = px->n;
  p->arc[0] = 0;
  for (int i = 0; i < p->np; i++) {
    p->PX[i] = (px->v[i] - s->x0p) * s->scale;
    p->PZ[i] = (pz->v[i] - zmin) * s->scale;
    if (i) p->arc[i] = p->arc[i - 1] + hypot(p->PX[i] - p->PX[i - 1], p->PZ[i] - p->PZ[i - 1]);
  }
}

static int dem_bed_cap(const saren_slope_dem *s, const dem_profile *p) {
  return (int)ceil(p->arc[p->np - 1] / (2.0 * s->rmin)) + 4;
}

/* The world (gravity, dt, sleeping from the dem.* keys), the RNG and the cell arrays. */
static saren_status dem_alloc(saren_slope_dem *s, const dem_profile *p, int *ncell_out, saren_error *err) {
  const saren_slope_dem_def *d = &s->def;
  int mobile_cap = d->grains + (int)ceil(d->reserve * d->grains);
  s->cap = dem_bed_cap(s, p) + mobile_cap;
  saren_world_def wd = d->world;
  wd.gravity_x = 0.0;
  wd.gravity_y = -d->gravity;
  wd.dt_fraction = 1.0 / d->tc_per_dt;
  if (d->skin > 0) wd.skin = d->skin * s->dmean;
  wd.bridge_volume = d->v_wet;
  wd.sleep_speed = d->sleep_speed * sqrt(s->g * s->dmean);
  wd.sleep_time = d->sleep_time * sqrt(s->dmean / s->g);
  wd.slow_speed = d->rest_speed * sqrt(s->g * s->dmean);
  wd.wake_rule = d->wake;
  wd.wake_force = d->wake_force;
  wd.wake_rings = d->wake_rings;
  s->w = saren_world_create(&wd, s->cap, err);
  s->rng = gsl_rng_alloc(gsl_rng_mt19937);
  int ncell = (int)floor(s->L / (d->cell_grains * s->dmean));
  if (ncell < 2) ncell = 2;
  s->cw = s->L / ncell;
  size_t nb = (size_t)ncell * sizeof(double), cb = (size_t)s->cap * sizeof(double);
  s->bed_top = malloc(nb); s->surf = malloc(nb); s->cross = calloc((size_t)ncell, sizeof *s->cross);
  s->rad = calloc((size_t)s->cap, sizeof(double)); s->xs = malloc(cb); s->ys = malloc(cb); s->xreach = malloc(cb);
  s->was = calloc((size_t)s->cap, 1); s->now = calloc((size_t)s->cap, 1);
  s->gdepth = malloc(cb); s->gv = malloc(cb); s->ctop = malloc(nb);
  saren_slope *v = &s->view;
  v->x = malloc(nb); v->zb = malloc(nb); v->h = calloc((size_t)ncell, sizeof(double)); v->track_t = malloc(nb);
  v->cover = calloc((size_t)ncell, sizeof(double)); v->flux = calloc((size_t)ncell, sizeof(double));
  v->h_old = calloc((size_t)ncell, sizeof(double)); v->active = calloc((size_t)ncell, 1);
  *ncell_out = ncell;
  if (!s->w || !s->rng || !s->bed_top || !s->surf || !s->cross || !s->rad || !s->xs || !s->ys || !s->xreach || !s->was ||
      !s->now || !s->gdepth || !s->gv || !s->ctop || !v->x || !v->zb || !v->h || !v->track_t || !v->cover || !v->flux || !v->h_old || !v->active)
    return s->w ? saren_fail(err, SAREN_ENOMEM, "slope dem: out of memory for %d grains", s->cap) : SAREN_ENOMEM;
  gsl_rng_set(s->rng, d->seed);
  return SAREN_OK;
}

/* Bed: glued grains along the scaled profile by arclength, nearly touching. */
static void dem_build_bed(saren_slope_dem *s, const dem_profile *p) {
  const saren_slope_dem_def *d = &s->def;
  const int bed_cap = dem_bed_cap(s, p), np = p->np;
  const double S = p->arc[np - 1], gap = BED_GAP * s->rmin;
  double sa = 0.0, rprev = 0.0;
  int seg = 0;
  for (;;) {
    double r = 0.5 * (s->dmean + d->diameter_spread * (2.0 * gsl_rng_uniform(s->rng) - 1.0));
    double sc = s->n_bed == 0 ? r : sa + rprev + r + gap;
    if (sc > S || s->n_bed >= bed_cap) break;
    while (seg + 2 < np && sc > p->arc[seg + 1]) seg++;
    double f = (sc - p->arc[seg]) / (p->arc[seg + 1] - p->arc[seg]);
    double x = p->PX[seg] + f * (p->PX[seg + 1] - p->PX[seg]), z = p->PZ[seg] + f * (p->PZ[seg + 1] - p->PZ[seg]);
    int i = saren_world_add_grain(s->w, x, z, r, 1);
    if (i < 0) break;
    s->rad[i] = r;
    s->n_bed++;
    sa = sc;
    rprev = r;
  }
  s->n_added = s->n_bed;
}

/* Bed top per cell (the glued grains covering the cell centre) and the
 * site-equivalent view's cells. */
static void dem_bed_view(saren_slope_dem *s, const dem_profile *p, int ncell) {
  const saren_slope_dem_def *d = &s->def;
  saren_slope *v = &s->view;
  const int np = p->np;
  saren_grains g = saren_world_grains(s->w);
  for (int c = 0; c < ncell; c++) {
    double xc = (c + 0.5) * s->cw, top = -INFINITY;
    for (int j = 0; j < g.n; j++) {
      double dx = xc - g.x[j];
      if (fabs(dx) < g.r[j]) top = fmax(top, g.y[j] + sqrt(g.r[j] * g.r[j] - dx * dx));
    }
    if (!isfinite(top)) { /* a gap exactly at the centre: interpolate the profile */
      int k = 0;
      while (k + 2 < np && xc > p->PX[k + 1]) k++;
      top = p->PZ[k] + (xc - p->PX[k]) / (p->PX[k + 1] - p->PX[k]) * (p->PZ[k + 1] - p->PZ[k]) + 0.5 * s->dmean;
    }
    s->bed_top[c] = top;
    v->x[c] = s->x0p + xc / s->scale;
    v->zb[c] = s->z0p + top / s->scale;
    v->track_t[c] = NAN;
  }
  v->n = ncell;
  v->dx = s->cw / s->scale;
  v->rho_bulk = d->rho_bulk;
  v->track_min = SAREN_SLOPE_HEPS; /* unused in DEM mode: tracks come from grains (dem.track_grains) */
  v->h_cover = d->h_cover;
}

/* Sand: columns of `layers` grains above the bed; the upper wall and the domain. */
static void dem_build_sand(saren_slope_dem *s) {
  const saren_slope_dem_def *d = &s->def;
  const double colsp = GEN_SPACING * s->dmax, gap = BED_GAP * s->rmin;
  const int ncol = (int)ceil(d->grains / d->layers);
  int made = 0;
  for (int k = 0; k < ncol && made < d->grains; k++) {
    int in_col = (int)lround((k + 1) * d->layers) - (int)lround(k * d->layers);
    double xc = (k + 0.5) * colsp;
    double y = -INFINITY;
    for (int q = 0; q < in_col && made < d->grains; q++) {
      double r = 0.5 * (s->dmean + d->diameter_spread * (2.0 * gsl_rng_uniform(s->rng) - 1.0));
      double x = xc + GEN_JITTER * s->dmax * (2.0 * gsl_rng_uniform(s->rng) - 1.0);
      double yy = q == 0 ? clear_height(s, x, r, gap, -INFINITY) : y + colsp;
      if (!isfinite(yy)) yy = s->bed_top[cell_of(s, x)] + r + gap;
      int i = saren_world_add_grain(s->w, x, yy, r, 0);
      if (i < 0) break;
      s->rad[saren_world_grains(s->w).id[i]] = r;
      y = yy;
      made++;
      s->n_added++;
    }
  }
  s->st.n_generated = made;
  double top_y = s->zmax + (d->layers + 10.0) * colsp;
  saren_world_add_wall(s->w, 0.0, -2.0 * s->dmax, 0.0, top_y + 200.0 * s->dmax);
  /* domain: past the lower end (x > L + 2 d_max, or dropping 10 d_max below
   * the lowest bed point within EDGE_SWING_D d_max of the end: wet grains swing
   * back under the edge on their bridges, and crawl along the underside of the
   * bed row, before they drop) is leaving over the end; elsewhere (through the
   * bed, over the top wall) it is lost */
  saren_world_set_domain(s->w, -2.0 * s->dmax, s->L + 2.0 * s->dmax, -10.0 * s->dmax, top_y + 400.0 * s->dmax,
                         s->L - EDGE_SWING_D * s->dmax, top_y + 1000.0 * s->dmax);
}

/* Settle wet (dem.v_wet) and measure the deposit's 2D solid fraction
 * (disk area / area under the free surface). */
static saren_status dem_settle(saren_slope_dem *s, int ncell, saren_error *err) {
  saren_status st = saren_world_prepare(s->w, err);
  if (st) return st;
  double c0 = saren_thread_cpu_seconds();
  saren_dem_flow f;
  st = saren_slope_dem_relax(s, s->def.v_wet, 0.0, 2, &f, err);
  s->st.settle_cpu = saren_thread_cpu_seconds() - c0;
  if (st) return st;
  saren_grains g = saren_world_grains(s->w);
  double disks = 0.0, bulk = 0.0;
  for (int i = 0; i < g.n; i++)
    if (!g.fixed[i] && g.x[i] >= 0 && g.x[i] < s->L) disks += SAREN_PI * g.r[i] * g.r[i];
  for (int c = 0; c < ncell; c++) bulk += s->view.h[c] * s->scale * s->cw;
  s->st.solid_fraction = bulk > 0 ? disks / bulk : 0.0;
  s->st.scale = s->scale;
  return SAREN_OK;
}

/* The strip as built from its definition: bed, bed view and sand, not yet settled
 * (NULL with err set); *ncell: the number of cells. */
static saren_slope_dem *dem_build(const saren_slope_dem_def *d, int *ncell, saren_error *err) {
  if (dem_check_def(d, err)) return NULL;
  saren_slope_dem *s = calloc(1, sizeof *s);
  if (!s) { saren_fail(err, SAREN_ENOMEM, "slope dem: out of memory"); return NULL; }
  dem_profile p;
  *ncell = 0;
  dem_scale(s, d, &p);
  if (dem_alloc(s, &p, ncell, err)) { saren_slope_dem_free(s); return NULL; }
  dem_build_bed(s, &p);
  dem_bed_view(s, &p, *ncell);
  dem_build_sand(s);
  return s;
}

saren_slope_dem *saren_slope_dem_create(const saren_slope_dem_def *d, saren_error *err) {
  int ncell;
  saren_slope_dem *s = dem_build(d, &ncell, err);
  if (s && dem_settle(s, ncell, err)) { saren_slope_dem_free(s); return NULL; }
  return s;
}

/* ---- restart ----------------------------------------------------------------- */

#define STRIP_SCALARS 26

saren_status saren_slope_dem_state(saren_slope_dem *s, const saren_state_io *io, saren_error *err) {
  saren_status st = saren_world_state(s->w, io, err);
  if (st) return st;
  saren_slope_dem_stats *t = &s->st;
  double d[STRIP_SCALARS] = {s->budget, s->n_added, s->vmin, s->vmax, t->n_generated, t->n_inserted, t->n_left,
                             t->n_lost, t->relaxations, t->not_at_rest, t->skipped, t->sim_time, t->cpu_time,
                             t->settle_cpu, t->particle_steps, t->mobile_sleeping, t->dt, t->t_c, t->solid_fraction,
                             t->deposited, t->v_by_depth, t->depth_scale, t->scale, s->view.n, s->cap,
                             (double)t->v_capped};
  const size_t nc = (size_t)s->view.n;
  if ((st = io->f64(io->user, "strip_scalars", STRIP_SCALARS, d, err))) return st;
  if (io->loading && (d[23] != s->view.n || d[24] != s->cap))
    return saren_fail(err, SAREN_EINVAL, "restart: the strip has %g cells and room for %g grains, this one %d and %d",
                      d[23], d[24], s->view.n, s->cap);
  if ((st = io->f64(io->user, "strip_h", nc, s->view.h, err))) return st;
  if ((st = io->f64(io->user, "strip_track_t", nc, s->view.track_t, err))) return st;
  if ((st = io->f64(io->user, "strip_cover", nc, s->view.cover, err))) return st;
  if ((st = io->f64(io->user, "strip_surface", nc, s->surf, err))) return st;
  if ((st = io->f64(io->user, "strip_grain_radius", (size_t)s->cap, s->rad, err))) return st;
  /* the generator of deposited grains (GSL mt19937: its whole state) */
  if ((st = io->u8(io->user, "strip_rng_state", gsl_rng_size(s->rng), gsl_rng_state(s->rng), err))) return st;
  if (!io->loading) return SAREN_OK;
  s->budget = d[0]; s->n_added = (int)d[1]; s->vmin = d[2]; s->vmax = d[3];
  t->n_generated = (int)d[4]; t->n_inserted = (int)d[5]; t->n_left = (int)d[6]; t->n_lost = (int)d[7];
  t->relaxations = (long)d[8]; t->not_at_rest = (long)d[9]; t->skipped = (long)d[10]; t->sim_time = d[11];
  t->cpu_time = d[12]; t->settle_cpu = d[13]; t->particle_steps = (long)d[14]; t->mobile_sleeping = (long)d[15];
  t->dt = d[16]; t->t_c = d[17]; t->solid_fraction = d[18]; t->deposited = d[19]; t->v_by_depth = (int)d[20];
  t->depth_scale = d[21]; t->scale = d[22]; t->v_capped = (long)d[25];
  return SAREN_OK;
}

saren_slope_dem *saren_slope_dem_create_resume(const saren_slope_dem_def *d, const saren_state_io *io, saren_error *err) {
  int ncell;
  saren_slope_dem *s = dem_build(d, &ncell, err); /* the world as the saved run built it, then its saved state */
  if (s && (saren_world_prepare(s->w, err) || saren_slope_dem_state(s, io, err))) { saren_slope_dem_free(s); return NULL; }
  return s;
}

/* ---- season in DEM mode -------------------------------------------------------- */

static saren_status dem_add_rec(saren_season_out *o, const saren_slope_dem *d, const saren_vstate *st, double tc, double tr,
                                double max_age, int event, saren_error *err) {
  const saren_slope *s = &d->view;
  return saren_season_add_rec(o, s, st, tc, tr, saren_slope_dem_steepest(d, NULL), saren_slope_rsl_length(s, st->t, max_age),
                              event, err);
}

static saren_status dem_add_flow(saren_season_out *o, const saren_vstate *st, const saren_dem_flow *f, double rho_bulk,
                                 saren_error *err) {
  saren_flow_event ev = {st->t, st->ls, st->v, f->volume * rho_bulk, f->volume, f->x_top, f->x_runout,
                         f->x_runout - f->x_top};
  return saren_season_add_flow(o, &ev, err);
}

saren_status saren_season_run_dem(const saren_season_def *def, saren_vsource *src, const saren_calib *cal,
                                  saren_slope_dem *dem, saren_season_out *out, saren_season_progress progress,
                                  void *progress_ctx, saren_error *err) {
  saren_status s;
  saren_vstate st;
  memset(out, 0, sizeof *out);
  if (!(def->output_dt > 0) || !(def->v_frac > 0) || !(def->v_abs >= 0) || !(def->q_dep >= 0))
    return saren_fail(err, SAREN_EINVAL, "season dem: output_dt and v_frac must be > 0, v_abs and q_dep >= 0");
  if ((s = src->query(src->self, &st, err))) return s;
  double t_end = isnan(def->t_end) ? src->t_end : fmin(def->t_end, src->t_end);
  if (!isnan(def->t_start) && def->t_start > st.t)
    if ((s = src->advance(src->self, def->t_start, NAN, NAN, &st, err))) return s;
  double t0 = st.t;
  if (!(t_end > t0) && !def->resume) return saren_fail(err, SAREN_EINVAL, "season dem: empty time range [%g, %g] s", t0, t_end);
  double vs = isnan(def->settle_v) ? st.v : def->settle_v;
  saren_dem_flow flow;
  const int by_depth = src->profile && dem->def.v_depth == SAREN_DEM_V_PROFILE;
  dem->st.v_by_depth = by_depth;
  double tc = NAN, tr = NAN, v_ref = st.v, next_out = t0 + def->output_dt, v_floor = vs;
  long steps = 0;
  if (def->resume) { /* the records, the strip and the source are the saved run's: its loop goes on */
    double L[SAREN_SEASON_STATE_N];
    if ((s = def->resume(def->restart_user, L, SAREN_SEASON_STATE_N, err))) return s;
    st.t = L[0]; st.ls = L[1]; st.v = L[2]; st.humid_s = L[3]; st.crossed = (int)L[4]; t0 = L[5]; t_end = L[6];
    v_ref = L[7]; next_out = L[8]; v_floor = L[9]; steps = (long)L[10];
  } else {
    /* the initial settling at a given settle_v is uniform; otherwise as every later relaxation */
    if (by_depth && isnan(def->settle_v)) s = saren_slope_dem_relax_profile(dem, src->profile, src->self, st.t, 1, &flow, err);
    else s = saren_slope_dem_relax(dem, vs, st.t, 1, &flow, err);
    if (s) return s;
    tc = cal ? saren_calib_theta_c(cal, st.v) : NAN;
    tr = cal ? saren_calib_theta_r(cal, st.v) : NAN;
    if ((s = dem_add_rec(out, dem, &st, tc, tr, def->track_max_age, 0, err))) return s;
  }
  while (st.t < t_end) {
    if (++steps > def->max_steps)
      return saren_fail(err, SAREN_ESOLVER, "season dem: more than %ld coupling steps by t = %g s: stuck", def->max_steps, st.t);
    double t_stop = fmin(next_out, t_end);
    double dv = fmax(def->v_frac * v_ref, def->v_abs);
    double v_lo = v_ref - dv, v_hi = v_ref + dv;
    if (v_lo < 0) v_lo = NAN;
    int theta_thr = 0;
    if (cal) {
      double smax = saren_slope_dem_steepest(dem, NULL), vstar;
      if (smax > 0 && saren_calib_theta_c_falls_to(cal, smax, st.v, &vstar) && vstar < st.v)
        if (isnan(v_lo) || vstar > v_lo) { v_lo = vstar; theta_thr = 1; }
    }
    double t_prev = st.t;
    if ((s = src->advance(src->self, t_stop, v_lo, v_hi, &st, err))) return s;
    if (st.t < t_prev) return saren_fail(err, SAREN_ESOLVER, "season dem: V source went back in time (%g -> %g s)", t_prev, st.t);
    if (st.crossed == 0 && st.t < t_stop)
      return saren_fail(err, SAREN_ESOLVER, "season dem: V source stopped at t = %g s before t_stop = %g s without an event", st.t, t_stop);
    tc = cal ? saren_calib_theta_c(cal, st.v) : NAN;
    tr = cal ? saren_calib_theta_r(cal, st.v) : NAN;
    int inserted = 0;
    if (def->q_dep > 0 && st.humid_s > 0) {
      double dh = def->q_dep * st.humid_s;
      inserted = saren_slope_dem_deposit(dem, dh, isnan(tr) ? 90.0 : tr, err);
      if (inserted < 0) return err ? err->status : SAREN_ESTATE;
      out->deposited = dem->st.deposited;
    }
    int event = st.crossed != 0, theta_event = 0;
    memset(&flow, 0, sizeof flow);
    /* relax at events (and after deposition); with relax_every = 0 only where V is below the
     * driest V this strip (unchanged since) has already stood at: wetter grains hold more */
    int drier = !(st.v >= v_floor);
    if ((event && (dem->def.relax_every || drier)) || inserted > 0) {
      s = by_depth ? saren_slope_dem_relax_profile(dem, src->profile, src->self, st.t, 0, &flow, err)
                   : saren_slope_dem_relax(dem, st.v, st.t, 0, &flow, err);
      if (s) return s;
      if (flow.moved > 0 && (s = dem_add_flow(out, &st, &flow, saren_slope_dem_view(dem)->rho_bulk, err))) return s;
      v_floor = (flow.moved > 0 || inserted > 0) ? st.v : fmin(v_floor, st.v);
    } else if (event) {
      dem->st.skipped++;
    }
    if (event) {
      out->nevents++;
      if (theta_thr && st.crossed < 0 && st.v <= v_lo) { out->ntheta_events++; theta_event = 1; }
      v_ref = st.v;
    }
    int regular = st.t >= next_out || st.t >= t_end;
    if ((event && (def->record_events || theta_event)) || regular || flow.moved > 0)
      if ((s = dem_add_rec(out, dem, &st, tc, tr, def->track_max_age, event, err))) return s;
    if (regular)
      while (next_out <= st.t) next_out += def->output_dt;
    if (progress) progress((st.t - t0) / (t_end - t0), &st, progress_ctx);
    if (def->checkpoint) {
      const double L[SAREN_SEASON_STATE_N] = {st.t, st.ls, st.v, st.humid_s, st.crossed, t0, t_end,
                                              v_ref, next_out, v_floor, (double)steps};
      if ((s = def->checkpoint(def->restart_user, L, SAREN_SEASON_STATE_N, err))) return s;
    }
  }
  return SAREN_OK;
}
