/* DEM world: grains, walls, parameters, integration (velocity Verlet). */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "world_internal.h"

/* Table 1 of the seed paper on Mars (dry). */
saren_world_def saren_default_world_def(void) {
  saren_world_def d;
  memset(&d, 0, sizeof d);
  d.gravity_x = 0.0;
  d.gravity_y = -3.7;     /* Mars surface gravity [m s^-2] (paper §4) */
  d.density = 2000.0;     /* Chojnacki et al. 2016 (paper Table 1) */
  d.disk_mass = 0;
  /* Normal stiffness: not the paper's Table 1 value 1e6 N/m (Nakashima et al. 2011;
   * ~1e8 steps per repose run) but the softest whose repose angle agrees with the
   * stiffest feasible one within the seed spread (docs/performance.md); k = 1e6 runs
   * the paper's value. */
  d.k = 10.0;
  d.kt_ratio = 0.25;      /* paper Table 1 */
  d.damping = 1.8;        /* paper Table 1 */
  d.mu = 0.6;             /* paper §3.3 */
  /* Rolling friction calibrated as the paper did (§3.3): the mu_r that gives a 30 deg
   * dry repose angle at mu = 0.6 on Mars; Table 1's 0.075 gives 27.0 +- 2.1 deg here
   * (10 seeds; docs/repose.md). */
  d.mu_r = 0.1;
  d.bridge_volume = 0.0;
  d.surface_tension = 0.073; /* Liu et al. 2011 (paper Table 1) */
  d.contact_angle = 20.0;    /* Roy et al. 2016 (paper Table 1) */
  d.s_min = 0.5e-6;          /* paper §3.2: 2S = 1 um roughness cap */
  d.dt_fraction = 1.0 / 50.0;
  d.skin = 0.0;
  d.sleep_speed = 0.0;
  d.sleep_time = 0.0;
  d.wake_rule = SAREN_WAKE_ALL;
  d.wake_force = 0.0;
  d.wake_rings = 0;
  return d;
}

#define ALLOC(p, n) ((p) = calloc((size_t)(n), sizeof *(p)))

saren_world *saren_world_create(const saren_world_def *def, int capacity, saren_error *err) {
  if (capacity < 1) { saren_fail(err, SAREN_EINVAL, "world capacity %d must be >= 1", capacity); return NULL; }
  saren_world *w = calloc(1, sizeof *w);
  if (!w) { saren_fail(err, SAREN_ENOMEM, "out of memory"); return NULL; }
  w->def = *def;
  w->cap = capacity;
  int ok = ALLOC(w->x, capacity) && ALLOC(w->y, capacity) && ALLOC(w->vx, capacity) && ALLOC(w->vy, capacity) &&
           ALLOC(w->w, capacity) && ALLOC(w->fx, capacity) && ALLOC(w->fy, capacity) && ALLOC(w->tq, capacity) &&
           ALLOC(w->r, capacity) && ALLOC(w->m, capacity) && ALLOC(w->inv_m, capacity) &&
           ALLOC(w->inv_i, capacity) && ALLOC(w->x0, capacity) && ALLOC(w->y0, capacity) &&
           ALLOC(w->fixed, capacity) && ALLOC(w->id, capacity) && ALLOC(w->still, capacity) &&
           ALLOC(w->asleep, capacity) && ALLOC(w->gv, capacity) && ALLOC(w->gr, capacity) &&
           ALLOC(w->gq, capacity) && ALLOC(w->gg, capacity) && ALLOC(w->awake, capacity) &&
           ALLOC(w->woken, capacity);
  if (!ok) { saren_world_destroy(w); saren_fail(err, SAREN_ENOMEM, "out of memory for %d grains", capacity); return NULL; }
  w->need_rebuild = 1;
  w->awake_dirty = w->active_dirty = 1;
  return w;
}

static void free_pairs(pair_list *p) {
  free(p->i); free(p->j); free(p->xi_t); free(p->xi_r); free(p->pull); free(p->bridge);
  memset(p, 0, sizeof *p);
}

void saren_world_destroy(saren_world *w) {
  if (!w) return;
  free(w->x); free(w->y); free(w->vx); free(w->vy); free(w->w); free(w->fx); free(w->fy); free(w->tq);
  free(w->r); free(w->m); free(w->inv_m); free(w->inv_i); free(w->x0); free(w->y0); free(w->fixed);
  free(w->id); free(w->still); free(w->asleep); free(w->gv); free(w->gr); free(w->gq); free(w->gg);
  free(w->awake); free(w->woken); free(w->active);
  for (int k = 0; k < w->nwalls; k++) {
    free(w->walls[k].xi_t); free(w->walls[k].xi_r); free(w->walls[k].pull); free(w->walls[k].bridge);
  }
  free_pairs(&w->pairs);
  free_pairs(&w->spare);
  free(w->cell_head); free(w->cell_next);
  free(w);
}

static void set_mass(saren_world *w, int i) {
  double r = w->r[i], rho = w->def.density, m, I;
  if (w->def.disk_mass) { /* disk of unit thickness (1 m): m = rho pi r^2, I = m r^2 / 2 */
    m = rho * SAREN_PI * r * r;
    I = 0.5 * m * r * r;
  } else { /* sphere: m = rho 4/3 pi r^3, I = 2/5 m r^2 */
    m = rho * 4.0 / 3.0 * SAREN_PI * r * r * r;
    I = 0.4 * m * r * r;
  }
  w->m[i] = m;
  w->inv_m[i] = w->fixed[i] ? 0.0 : 1.0 / m;
  w->inv_i[i] = w->fixed[i] ? 0.0 : 1.0 / I;
}

int saren_world_add_grain(saren_world *w, double x, double y, double r, int fixed) {
  if (w->n >= w->cap || !(r > 0.0) || !isfinite(r) || !isfinite(x) || !isfinite(y)) return -1;
  int i = w->n++;
  w->x[i] = x; w->y[i] = y; w->r[i] = r;
  w->vx[i] = w->vy[i] = w->w[i] = 0.0;
  w->fx[i] = w->fy[i] = w->tq[i] = 0.0;
  w->fixed[i] = fixed ? 1 : 0;
  w->id[i] = w->next_id++;
  w->still[i] = 0.0;
  w->asleep[i] = 0;
  w->gv[i] = w->gr[i] = w->gq[i] = w->gg[i] = 0.0; /* per-grain mode: dry until set_grain_volumes */
  set_mass(w, i);
  w->awake_dirty = w->active_dirty = 1;
  for (int k = 0; k < w->nwalls; k++) {
    w->walls[k].xi_t[i] = w->walls[k].xi_r[i] = w->walls[k].pull[i] = 0.0;
    w->walls[k].bridge[i] = 0;
  }
  w->need_rebuild = 1;
  w->domain_dirty = 1;
  w->prepared = 0;
  return i;
}

void saren_world_set_velocity(saren_world *w, int i, double vx, double vy, double omega) {
  if (i < 0 || i >= w->n || w->fixed[i]) return;
  w->vx[i] = vx; w->vy[i] = vy; w->w[i] = omega;
  w->asleep[i] = 0; w->still[i] = 0.0;
  w->awake_dirty = w->active_dirty = 1;
}

/* Every grain awake (still time reset): a change that can move any of them. */
static void wake_all(saren_world *w) {
  for (int i = 0; i < w->n; i++) { w->asleep[i] = 0; w->still[i] = 0.0; }
  w->awake_dirty = w->active_dirty = 1;
}

void saren_dem_refresh_awake(saren_world *w) {
  int m = 0;
  for (int i = 0; i < w->n; i++)
    if (!w->fixed[i] && !w->asleep[i]) w->awake[m++] = i;
  w->nawake = m;
  w->awake_dirty = 0;
}

/* active[] = the pairs with a moving grain, exactly. */
saren_status saren_dem_refresh_active(saren_world *w) {
  const pair_list *p = &w->pairs;
  if (p->n > w->active_cap) {
    int cap = p->cap > p->n ? p->cap : p->n;
    int *a = realloc(w->active, (size_t)cap * sizeof *a);
    if (!a) return SAREN_ENOMEM;
    w->active = a;
    w->active_cap = cap;
  }
  int m = 0;
  for (int k = 0; k < p->n; k++)
    if (!saren_dem_frozen(w, p->i[k]) || !saren_dem_frozen(w, p->j[k])) w->active[m++] = k;
  w->nactive = m;
  w->active_awake = w->nawake;
  w->active_dirty = 0;
  return SAREN_OK;
}

int saren_world_add_wall(saren_world *w, double x0, double y0, double x1, double y1) {
  if (w->nwalls >= SAREN_MAX_WALLS) return -1;
  double dx = x1 - x0, dy = y1 - y0, len = sqrt(dx * dx + dy * dy);
  if (!(len > 0.0)) return -1;
  wall *wl = &w->walls[w->nwalls];
  memset(wl, 0, sizeof *wl);
  if (!ALLOC(wl->xi_t, w->cap) || !ALLOC(wl->xi_r, w->cap) || !ALLOC(wl->pull, w->cap) || !ALLOC(wl->bridge, w->cap)) {
    free(wl->xi_t); free(wl->xi_r); free(wl->pull); free(wl->bridge);
    return -1;
  }
  wl->active = 1;
  wl->x0 = x0; wl->y0 = y0; wl->x1 = x1; wl->y1 = y1;
  wl->ux = dx / len; wl->uy = dy / len; wl->len = len;
  for (int i = 0; i < w->n; i++) w->asleep[i] = 0;
  w->awake_dirty = w->active_dirty = 1;
  return w->nwalls++;
}

void saren_world_remove_wall(saren_world *w, int id) {
  if (id < 0 || id >= w->nwalls) return;
  w->walls[id].active = 0;
  wake_all(w);
}

void saren_world_set_domain(saren_world *w, double xmin, double xmax, double ymin, double ymax, double x_edge,
                            double y_edge) {
  w->has_domain = 1;
  w->domain_dirty = 1;
  w->dxmin = xmin; w->dxmax = xmax; w->dymin = ymin; w->dymax = ymax;
  w->x_edge = x_edge; w->y_edge = y_edge;
}

void saren_world_set_gravity(saren_world *w, double gx, double gy) {
  w->def.gravity_x = gx;
  w->def.gravity_y = gy;
  wake_all(w);
}

void saren_world_set_sleep(saren_world *w, double speed, double time) {
  w->def.sleep_speed = speed;
  w->def.sleep_time = time;
  wake_all(w);
}

/* Bridge volume and rupture distance of a pair or (j < 0) a wall contact, as force.c. */
static void contact_bridge(const saren_world *w, int i, int j, double *V, double *rupture) {
  if (!w->per_grain) { *V = w->bridge.volume; *rupture = w->rupture_max; return; }
  if (j < 0) { *V = w->gv[i]; *rupture = w->gr[i]; return; }
  const int same = w->gv[i] == w->gv[j];
  *V = same ? w->gv[i] : w->gq[i] * w->gq[j];
  *rupture = same ? w->gr[i] : w->gg[i] * w->gg[j];
}

/* The pull [N] the current law gives a resting contact at its next evaluation
 * (a bridge forms on overlap, one apart holds until rupture). */
static double pull_now(const saren_world *w, int i, int j, double R, double delta, unsigned char bridge) {
  double V, rupture;
  contact_bridge(w, i, j, &V, &rupture);
  if (!(V > 0.0) || (!(delta > 0.0) && !(bridge && -delta < rupture))) return 0.0;
  return saren_bridge_force_v(&w->bridge, V, R, -delta);
}

/* SAREN_WAKE_YIELD: can a resting contact (overlap delta, < 0 apart; frozen springs
 * xi_t, xi_r; pull ref at its last evaluation, now fc) move? tol [N]. Assumes the
 * spring takes the change of pull and the contact's net normal force is kept
 * (a statically determinate contact network), f_n = k delta - (ref - fc). */
static int contact_yields(const saren_world *w, double delta, double ref, double fc, double xi_t, double xi_r,
                          double tol) {
  if (!(delta > 0.0)) return ref - fc > tol; /* apart: the pull lost goes to the grain's other contacts */
  const double fn0 = w->k * delta, fn1 = fn0 - (ref - fc);
  if (!(fn1 > 0.0)) return 1; /* the contact opens */
  const double ft = w->kt * fabs(xi_t), fr = w->kt * fabs(xi_r);
  /* excess over the cap beyond what the contact already had when it froze */
  const double et = fmax(0.0, ft - w->def.mu * fn1) - fmax(0.0, ft - w->def.mu * fn0);
  const double er = fmax(0.0, fr - w->def.mu_r * fn1) - fmax(0.0, fr - w->def.mu_r * fn0);
  return et > tol || er > tol;
}

static int sleeper(const saren_world *w, int i) { return !w->fixed[i] && w->asleep[i]; }

static int wake_one(saren_world *w, int i) {
  if (!sleeper(w, i)) return 0;
  w->asleep[i] = 0;
  w->still[i] = 0.0;
  w->woken[w->nwoken++] = i; /* this round's wakes (the rings start from them) */
  return 1;
}

/* One ring: the sleepers touching (overlap or bridge) a grain woken in the last
 * round, woken[from, to) (flagged meanwhile by still = -1). */
static long wake_ring(saren_world *w, int from, int to) {
  for (int a = from; a < to; a++) w->still[w->woken[a]] = -1.0;
  const pair_list *p = &w->pairs;
  long woken = 0;
  for (int k = 0; k < p->n; k++) {
    const int i = p->i[k], j = p->j[k];
    const int fi = !w->asleep[i] && w->still[i] < 0.0, fj = !w->asleep[j] && w->still[j] < 0.0;
    if (fi == fj) continue;
    const int z = fi ? j : i;
    if (!sleeper(w, z)) continue;
    const double dx = w->x[j] - w->x[i], dy = w->y[j] - w->y[i], rs = w->r[i] + w->r[j];
    if (!p->bridge[k] && dx * dx + dy * dy >= rs * rs) continue; /* neither touching nor bridged */
    woken += wake_one(w, z);
  }
  for (int a = from; a < to; a++) w->still[w->woken[a]] = 0.0;
  return woken;
}

/* Sleepers in grain-grain contacts that yield; returns how many woke. */
static long wake_yielding_pairs(saren_world *w, double tol_per_kg) {
  pair_list *p = &w->pairs;
  long woken = 0;
  for (int k = 0; k < p->n; k++) {
    const int i = p->i[k], j = p->j[k], si = sleeper(w, i), sj = sleeper(w, j);
    if (!si && !sj) continue;
    const double dx = w->x[j] - w->x[i], dy = w->y[j] - w->y[i], rs = w->r[i] + w->r[j];
    const double delta = rs - sqrt(dx * dx + dy * dy), R = 2.0 * w->r[i] * w->r[j] / rs;
    const double m = si && sj ? fmin(w->m[i], w->m[j]) : si ? w->m[i] : w->m[j];
    const double fc = pull_now(w, i, j, R, delta, p->bridge[k]);
    if (!contact_yields(w, delta, p->pull[k], fc, p->xi_t[k], p->xi_r[k], tol_per_kg * m)) continue;
    woken += wake_one(w, i) + wake_one(w, j);
  }
  return woken;
}

/* Sleepers in wall contacts that yield (geometry as force.c); returns how many woke. */
static long wake_yielding_walls(saren_world *w, double tol_per_kg) {
  long woken = 0;
  for (int kw = 0; kw < w->nwalls; kw++) {
    const wall *wl = &w->walls[kw];
    if (!wl->active) continue;
    for (int i = 0; i < w->n; i++) {
      if (!sleeper(w, i) || (!(wl->pull[i] > 0.0) && !(wl->xi_t[i] != 0.0 || wl->xi_r[i] != 0.0))) continue;
      const double px = w->x[i] - wl->x0, py = w->y[i] - wl->y0;
      const double s = fmin(fmax(px * wl->ux + py * wl->uy, 0.0), wl->len);
      const double qx = px - s * wl->ux, qy = py - s * wl->uy;
      const double delta = w->r[i] - sqrt(qx * qx + qy * qy);
      const double fc = pull_now(w, i, -1, 2.0 * w->r[i], delta, wl->bridge[i]);
      if (contact_yields(w, delta, wl->pull[i], fc, wl->xi_t[i], wl->xi_r[i], tol_per_kg * w->m[i]))
        woken += wake_one(w, i);
    }
  }
  return woken;
}

/* After a change of the bridge law: wake by the world's rule (saren_world_def.wake_rule). */
static void wake_after_bridge_change(saren_world *w) {
  if (w->def.wake_rule != SAREN_WAKE_YIELD || !w->prepared || !(w->def.sleep_speed > 0.0)) { wake_all(w); return; }
  const double tol_per_kg = w->def.wake_force * hypot(w->def.gravity_x, w->def.gravity_y);
  w->nwoken = 0;
  long woken = wake_yielding_pairs(w, tol_per_kg) + wake_yielding_walls(w, tol_per_kg);
  for (int ring = 0, from = 0; ring < w->def.wake_rings && from < w->nwoken; ring++) {
    const int to = w->nwoken;
    woken += wake_ring(w, from, to);
    from = to;
  }
  w->nwoken = 0;
  w->stats.wake_checks++;
  w->stats.wake_woken += woken;
  if (woken) w->awake_dirty = w->active_dirty = 1;
}

/* Constants shared by both bridge modes: gamma, cos phi, s_min. */
static void bridge_constants(saren_world *w) {
  w->bridge.gamma = w->def.surface_tension;
  w->bridge.cos_phi = cos(w->def.contact_angle * SAREN_PI / 180.0);
  w->bridge.s_min = w->def.s_min;
}

/* Uniform mode: bridge law constants and the list cutoff follow from V. */
static saren_status setup_bridge(saren_world *w, double V, saren_error *err) {
  if (!isfinite(V) || V < 0.0)
    return saren_fail(err, SAREN_EINVAL, "bridge volume %g m^3 must be finite and >= 0", V);
  if (V > 0.0 && w->n > 0) {
    /* the smallest effective radius of any pair is that of the two smallest grains: r_min */
    saren_status st = saren_bridge_check(V, w->r_min, err);
    if (st) return st;
  }
  double phi = w->def.contact_angle * SAREN_PI / 180.0;
  bridge_constants(w);
  w->bridge.volume = V;
  w->bridge.rupture = V > 0.0 ? saren_bridge_rupture(V, phi) : 0.0;
  w->wet = V > 0.0;
  w->def.bridge_volume = V;
  w->rupture_max = w->bridge.rupture;
  return SAREN_OK;
}

/* Per-grain mode: gr_i = 2 S_c(V_i), gq_i = sqrt(V_i), gg_i = sqrt(gr_i), so that
 * a pair has V_ij = sqrt(V_i V_j) = gq_i gq_j and 2 S_c(V_ij) = (1 + phi/2) V_ij^(1/3)
 * = gg_i gg_j (V_i and gr_i exactly when V_i = V_j, and at a wall).
 * rupture_max = max_i gr_i bounds every contact's rupture. */
static void setup_grain_bridges(saren_world *w) {
  const double phi = w->def.contact_angle * SAREN_PI / 180.0;
  double rmax = 0.0;
  bridge_constants(w);
  for (int i = 0; i < w->n; i++) {
    const double V = w->gv[i];
    w->gr[i] = V > 0.0 ? saren_bridge_rupture(V, phi) : 0.0;
    w->gq[i] = sqrt(V);
    w->gg[i] = sqrt(w->gr[i]);
    if (w->gr[i] > rmax) rmax = w->gr[i];
  }
  w->rupture_max = rmax;
  w->wet = 0; /* the uniform flag; per-grain contacts test V_ij > 0 */
}

saren_status saren_world_set_bridge_volume(saren_world *w, double V, saren_error *err) {
  double old_extra = w->cutoff_extra;
  saren_status st = setup_bridge(w, V, err);
  if (st) return st;
  w->per_grain = 0;
  w->cutoff_extra = w->rupture_max + w->skin;
  if (w->cutoff_extra > old_extra) w->need_rebuild = 1;
  if (!w->wet) { /* drying out completely removes every bridge */
    for (int p = 0; p < w->pairs.n; p++) w->pairs.bridge[p] = 0;
    for (int k = 0; k < w->nwalls; k++) memset(w->walls[k].bridge, 0, (size_t)w->n);
  }
  wake_after_bridge_change(w);
  return SAREN_OK;
}

saren_status saren_world_set_grain_volumes(saren_world *w, const double *V, saren_error *err) {
  if (!V) return saren_fail(err, SAREN_EINVAL, "grain volumes: NULL array");
  /* validate everything first: a refused call leaves the world as it was */
  for (int i = 0; i < w->n; i++) {
    saren_error e = {0};
    if (saren_bridge_check(V[i], w->r[i], &e) != SAREN_OK)
      return saren_fail(err, SAREN_EINVAL, "grain %d (id %d, radius %g m): %s", i, w->id[i], w->r[i], e.msg);
  }
  double old_extra = w->cutoff_extra;
  for (int i = 0; i < w->n; i++) w->gv[i] = V[i];
  w->per_grain = 1;
  setup_grain_bridges(w);
  w->cutoff_extra = w->rupture_max + w->skin;
  if (w->cutoff_extra > old_extra) w->need_rebuild = 1;
  /* a dry grain dries each of its bridges (as drying out does in uniform mode) */
  for (int p = 0; p < w->pairs.n; p++)
    if (w->gv[w->pairs.i[p]] == 0.0 || w->gv[w->pairs.j[p]] == 0.0) w->pairs.bridge[p] = 0;
  for (int k = 0; k < w->nwalls; k++)
    for (int i = 0; i < w->n; i++)
      if (w->gv[i] == 0.0) w->walls[k].bridge[i] = 0;
  wake_after_bridge_change(w);
  return SAREN_OK;
}

double saren_world_grain_volume(const saren_world *w, int i) {
  if (i < 0 || i >= w->n) return NAN;
  return w->per_grain ? w->gv[i] : w->def.bridge_volume;
}

saren_status saren_world_prepare(saren_world *w, saren_error *err) {
  const saren_world_def *d = &w->def;
  if (w->n < 1) return saren_fail(err, SAREN_EINVAL, "world has no grains");
  if (!(d->k > 0.0) || !isfinite(d->k)) return saren_fail(err, SAREN_EINVAL, "contact.k = %g must be > 0", d->k);
  if (!(d->kt_ratio > 0.0)) return saren_fail(err, SAREN_EINVAL, "k_t/k = %g must be > 0", d->kt_ratio);
  if (!(d->density > 0.0)) return saren_fail(err, SAREN_EINVAL, "density %g must be > 0", d->density);
  if (d->damping < 0.0 || d->mu < 0.0 || d->mu_r < 0.0)
    return saren_fail(err, SAREN_EINVAL, "damping, mu and mu_r must be >= 0");
  if (!(d->dt_fraction > 0.0) || d->dt_fraction > 0.5)
    return saren_fail(err, SAREN_EINVAL, "dt fraction %g of t_c must be in (0, 0.5]", d->dt_fraction);
  double m_min = INFINITY;
  w->r_max = 0.0;
  w->r_min = INFINITY;
  for (int i = 0; i < w->n; i++) {
    set_mass(w, i);
    if (w->m[i] < m_min) m_min = w->m[i];
    if (w->r[i] > w->r_max) w->r_max = w->r[i];
    if (w->r[i] < w->r_min) w->r_min = w->r[i];
  }
  w->k = d->k;
  w->kt = d->kt_ratio * d->k;
  /* paper Table 1: eta = 1.8 sqrt(m_min k), eta_t = 1.8 sqrt(m_min k_t) */
  w->eta = d->damping * sqrt(m_min * w->k);
  w->eta_t = d->damping * sqrt(m_min * w->kt);
  /* undamped collision time of the smallest pair (reduced mass m_min/2) */
  w->t_c = SAREN_PI * sqrt(0.5 * m_min / w->k);
  w->dt = d->dt_fraction * w->t_c;
  saren_status st = SAREN_OK;
  if (w->per_grain) setup_grain_bridges(w); /* volumes were checked against each grain's radius when set */
  else st = setup_bridge(w, d->bridge_volume, err);
  if (st) return st;
  w->skin = d->skin > 0.0 ? d->skin : 0.2 * w->r_max;
  w->cutoff_extra = w->rupture_max + w->skin;
  w->stats.dt = w->dt;
  w->stats.t_c = w->t_c;
  st = saren_dem_build_pairs(w, err);
  if (st) return st;
  st = saren_dem_forces(w, err);
  if (st) return st;
  w->prepared = 1;
  return SAREN_OK;
}

/* Remove grains flagged in `remove`, keeping order (so pair order survives). */
void saren_dem_compact(saren_world *w, const unsigned char *remove) {
  int *map = malloc((size_t)w->n * sizeof *map);
  int n = 0;
  for (int i = 0; i < w->n; i++) {
    if (remove[i]) { map[i] = -1; continue; }
    map[i] = n;
    if (n != i) {
      w->x[n] = w->x[i]; w->y[n] = w->y[i]; w->vx[n] = w->vx[i]; w->vy[n] = w->vy[i]; w->w[n] = w->w[i];
      w->fx[n] = w->fx[i]; w->fy[n] = w->fy[i]; w->tq[n] = w->tq[i];
      w->r[n] = w->r[i]; w->m[n] = w->m[i]; w->inv_m[n] = w->inv_m[i]; w->inv_i[n] = w->inv_i[i];
      w->x0[n] = w->x0[i]; w->y0[n] = w->y0[i]; w->fixed[n] = w->fixed[i]; w->id[n] = w->id[i];
      w->still[n] = w->still[i]; w->asleep[n] = w->asleep[i];
      w->gv[n] = w->gv[i]; w->gr[n] = w->gr[i]; w->gq[n] = w->gq[i]; w->gg[n] = w->gg[i];
      for (int k = 0; k < w->nwalls; k++) {
        wall *wl = &w->walls[k];
        wl->xi_t[n] = wl->xi_t[i]; wl->xi_r[n] = wl->xi_r[i]; wl->pull[n] = wl->pull[i]; wl->bridge[n] = wl->bridge[i];
      }
    }
    n++;
  }
  /* pairs: drop those with a removed grain, renumber the rest (order kept) */
  pair_list *p = &w->pairs;
  int q = 0;
  for (int k = 0; k < p->n; k++) {
    int a = map[p->i[k]], b = map[p->j[k]];
    if (a < 0 || b < 0) continue;
    p->i[q] = a; p->j[q] = b; p->xi_t[q] = p->xi_t[k]; p->xi_r[q] = p->xi_r[k]; p->bridge[q] = p->bridge[k];
    p->pull[q] = p->pull[k];
    q++;
  }
  p->n = q;
  w->n = n;
  w->awake_dirty = w->active_dirty = 1;
  free(map);
}

/* Grains outside the domain: removed over the edge (expected) or lost. */
static void apply_domain(saren_world *w) {
  if (!w->has_domain) return;
  int any = 0;
  for (int i = 0; i < w->n; i++) {
    double x = w->x[i], y = w->y[i];
    if (!(x >= w->dxmin && x <= w->dxmax && y >= w->dymin && y <= w->dymax)) { any = 1; break; }
  }
  if (!any) return;
  unsigned char *rm = calloc((size_t)w->n, 1);
  for (int i = 0; i < w->n; i++) {
    double x = w->x[i], y = w->y[i];
    if (x >= w->dxmin && x <= w->dxmax && y >= w->dymin && y <= w->dymax) continue;
    rm[i] = 1;
    if (x > w->x_edge && y < w->y_edge) w->stats.removed_edge++;
    else {
      w->stats.lost++;
      if (getenv("SAREN_DEBUG_LOST")) fprintf(stderr, "lost grain id %d at (%g, %g) v (%g, %g) t %g\n", w->id[i], x, y, w->vx[i], w->vy[i], w->time);
    }
  }
  saren_dem_compact(w, rm);
  free(rm);
}

/* No grain can move and no list rebuild is pending: a step would change only the
 * clock and the counters (a pass skips every pair, however stale active[] is),
 * and no observer is due to see the steps. Depends on the saved state only. */
static int all_frozen(const saren_world *w) {
  return w->nawake == 0 && !w->awake_dirty && !w->need_rebuild && !(w->def.observer && w->def.observer_every > 0);
}

/* nsteps steps of an all-frozen world without visiting a grain: exactly what
 * stepping gives (time summed step by step for the same rounding). */
static void fast_forward(saren_world *w, long nsteps) {
  for (long s = 0; s < nsteps; s++) w->time += w->dt;
  w->stats.steps += nsteps;
  w->stats.sleeping_steps += nsteps * (long)w->n;
  w->stats.fast_forward_steps += nsteps;
  w->stats.contacts = w->stats.bridges = 0;
  w->stats.kinetic = 0.0;
  w->stats.max_speed = 0.0;
}

/* Half kick of the moving grains (forces and gravity), then drift. */
/* First half kick and drift of the moving grains; returns 1 when one of them has left the
 * domain (only moving grains can) */
static int kick_drift(saren_world *w, double hdt, double dt) {
  const double gx = w->def.gravity_x, gy = w->def.gravity_y;
  int out = 0;
  for (int a = 0; a < w->nawake; a++) {
    const int i = w->awake[a];
    w->vx[i] += hdt * (w->fx[i] * w->inv_m[i] + gx);
    w->vy[i] += hdt * (w->fy[i] * w->inv_m[i] + gy);
    w->w[i] += hdt * w->tq[i] * w->inv_i[i];
    w->x[i] += dt * w->vx[i];
    w->y[i] += dt * w->vy[i];
    out |= !(w->x[i] >= w->dxmin && w->x[i] <= w->dxmax && w->y[i] >= w->dymin && w->y[i] <= w->dymax);
  }
  return out && w->has_domain;
}

/* Second half kick of the moving grains; kinetic energy and speed bookkeeping;
 * grains slow for sleep_time fall asleep (velocities zeroed, forces kept) and
 * leave awake[]. Returns the kinetic energy. */
static double kick_sleep(saren_world *w, double hdt, double *v2max_out, long *slow_out) {
  const double gx = w->def.gravity_x, gy = w->def.gravity_y, dt = w->dt;
  const double sleep_v2 = w->def.sleep_speed * w->def.sleep_speed;
  const int sleeping = w->def.sleep_speed > 0.0;
  const double slow_v2 = w->def.slow_speed * w->def.slow_speed;
  double ke = 0.0, v2max = 0.0;
  long slow = 0;
  int m = 0;
  for (int a = 0; a < w->nawake; a++) {
    const int i = w->awake[a];
    w->vx[i] += hdt * (w->fx[i] * w->inv_m[i] + gx);
    w->vy[i] += hdt * (w->fy[i] * w->inv_m[i] + gy);
    w->w[i] += hdt * w->tq[i] * w->inv_i[i];
    double v2 = w->vx[i] * w->vx[i] + w->vy[i] * w->vy[i];
    double rot = w->w[i] * w->w[i] / w->inv_i[i];
    ke += 0.5 * (w->m[i] * v2 + rot);
    if (v2 > v2max) v2max = v2;
    double wr = w->w[i] * w->r[i];
    if (v2 + wr * wr < slow_v2) slow++;
    w->awake[m++] = i;
    if (!sleeping) continue;
    if (v2 + wr * wr >= sleep_v2) { w->still[i] = 0.0; continue; }
    w->still[i] += dt;
    if (w->still[i] >= w->def.sleep_time) {
      w->asleep[i] = 1;
      w->vx[i] = w->vy[i] = w->w[i] = 0.0; /* its force stays that of its last step (force.c) */
      m--;
    }
  }
  w->nawake = m;
  *v2max_out = v2max;
  *slow_out = slow;
  return ke;
}

saren_status saren_world_step(saren_world *w, long nsteps, saren_error *err) {
  if (!w->prepared) {
    saren_status st = saren_world_prepare(w, err);
    if (st) return st;
  }
  const double dt = w->dt, hdt = 0.5 * dt;
  for (long s = 0; s < nsteps; s++) {
    if (w->awake_dirty) saren_dem_refresh_awake(w);
    if (all_frozen(w)) {
      fast_forward(w, nsteps - s);
      break;
    }
    /* a grain that left the domain (or was added, or sat, outside it) goes at once, not at the
     * next list rebuild: what the strip does must not depend on the neighbour skin (the pair
     * list is renumbered) */
    if (kick_drift(w, hdt, dt) || w->domain_dirty) {
      apply_domain(w);
      w->domain_dirty = 0;
      saren_dem_refresh_awake(w);
    }
    if (w->need_rebuild || saren_dem_needs_rebuild(w)) {
      saren_status st = saren_dem_build_pairs(w, err);
      if (st) return st;
    }
    saren_status st = saren_dem_forces(w, err);
    if (st) return st;
    if (w->awake_dirty) saren_dem_refresh_awake(w); /* woken by a neighbour in the pass */
    const long awake = w->nawake;
    double v2max;
    long slow;
    const double ke = kick_sleep(w, hdt, &v2max, &slow);
    if (!isfinite(ke))
      return saren_fail(err, SAREN_ESTATE, "non-finite grain state at t = %g s (time step too large for k?)", w->time);
    w->time += dt;
    w->stats.steps++;
    w->stats.particle_steps += awake;
    w->stats.slow_steps += slow;
    w->stats.sleeping_steps += (long)w->n - awake;
    w->stats.kinetic = ke;
    w->stats.max_speed = sqrt(v2max);
    if (w->def.observer && w->def.observer_every > 0 && w->stats.steps % w->def.observer_every == 0) {
      st = w->def.observer(w->def.observer_user, w, err);
      if (st) return st;
    }
  }
  return SAREN_OK;
}

saren_status saren_world_run_to_rest(saren_world *w, double v_rest, double hold, double t_max, long check_steps,
                                     void (*progress)(void *user, int phase, double elapsed), void *user,
                                     int phase, int *at_rest, double *elapsed, saren_error *err) {
  const double t0 = w->time;
  double still = 0.0;
  long chunks = 0;
  *at_rest = 0;
  for (;;) {
    saren_status st = saren_world_step(w, check_steps, err);
    if (st) return st;
    if (w->stats.max_speed < v_rest) still += (double)check_steps * w->dt;
    else still = 0.0;
    if (still >= hold) { *at_rest = 1; break; }
    if (w->time - t0 >= t_max) break;
    if (progress && (++chunks % 50) == 0) progress(user, phase, w->time - t0);
  }
  *elapsed = w->time - t0;
  return SAREN_OK;
}

saren_grains saren_world_grains(const saren_world *w) {
  saren_grains g = {w->n, w->x, w->y, w->vx, w->vy, w->w, w->r, w->m, w->fixed, w->id};
  return g;
}

saren_world_stats saren_world_get_stats(const saren_world *w) {
  saren_world_stats s = w->stats;
  s.time = w->time;
  s.n = w->n;
  return s;
}

void saren_world_reset_max_overlap(saren_world *w) { w->stats.max_overlap = 0.0; }

void saren_world_energy(const saren_world *w, double *kinetic, double *gravitational, double *elastic) {
  double ke = 0.0, pe = 0.0, el = 0.0;
  for (int i = 0; i < w->n; i++) {
    if (w->inv_m[i] == 0.0) continue;
    ke += 0.5 * w->m[i] * (w->vx[i] * w->vx[i] + w->vy[i] * w->vy[i]) + 0.5 * w->w[i] * w->w[i] / w->inv_i[i];
    pe -= w->m[i] * (w->def.gravity_x * w->x[i] + w->def.gravity_y * w->y[i]);
  }
  const pair_list *p = &w->pairs;
  for (int k = 0; k < p->n; k++) {
    int i = p->i[k], j = p->j[k];
    double dx = w->x[j] - w->x[i], dy = w->y[j] - w->y[i];
    double delta = w->r[i] + w->r[j] - sqrt(dx * dx + dy * dy);
    if (delta > 0.0) el += 0.5 * w->k * delta * delta;
    el += 0.5 * w->kt * (p->xi_t[k] * p->xi_t[k] + p->xi_r[k] * p->xi_r[k]);
  }
  for (int k = 0; k < w->nwalls; k++) {
    const wall *wl = &w->walls[k];
    if (!wl->active) continue;
    for (int i = 0; i < w->n; i++) {
      double px = w->x[i] - wl->x0, py = w->y[i] - wl->y0;
      double s = px * wl->ux + py * wl->uy;
      if (s < 0.0) s = 0.0;
      if (s > wl->len) s = wl->len;
      double qx = px - s * wl->ux, qy = py - s * wl->uy;
      double delta = w->r[i] - sqrt(qx * qx + qy * qy);
      if (delta > 0.0) el += 0.5 * w->k * delta * delta;
      el += 0.5 * w->kt * (wl->xi_t[i] * wl->xi_t[i] + wl->xi_r[i] * wl->xi_r[i]);
    }
  }
  if (kinetic) *kinetic = ke;
  if (gravitational) *gravitational = pe;
  if (elastic) *elastic = el;
}

unsigned long long saren_world_hash(const saren_world *w) {
  unsigned long long h = 1469598103934665603ULL;
  const double *arrs[] = {w->x, w->y, w->vx, w->vy, w->w};
  for (int a = 0; a < 5; a++) {
    const unsigned char *b = (const unsigned char *)arrs[a];
    for (size_t k = 0; k < (size_t)w->n * sizeof(double); k++) { h ^= b[k]; h *= 1099511628211ULL; }
  }
  return h;
}


/* Fill the force part of c (overlap, vn, R and the bridge flag set); 0 if it does not interact. */
static int contact_forces(const saren_world *w, int i, int j, double R, double vn, saren_contact_info *c) {
  double V, rupture;
  contact_bridge(w, i, j, &V, &rupture);
  if (!(c->overlap > 0.0) && !(c->bridge && -c->overlap < rupture)) return 0;
  c->fn = c->overlap > 0.0 ? saren_normal_force(w->k, w->eta, c->overlap, vn) : 0.0;
  c->fc = c->bridge && V > 0.0 ? saren_bridge_force_v(&w->bridge, V, R, -c->overlap) : 0.0;
  return 1;
}

int saren_world_foreach_contact(const saren_world *w, void (*fn)(void *user, const saren_contact_info *c),
                                void *user) {
  int count = 0;
  const pair_list *p = &w->pairs;
  for (int k = 0; k < p->n; k++) {
    const int i = p->i[k], j = p->j[k];
    const double dx = w->x[j] - w->x[i], dy = w->y[j] - w->y[i], rs = w->r[i] + w->r[j];
    const double d = sqrt(dx * dx + dy * dy);
    if (!(d > 0.0)) continue;
    saren_contact_info c = {i, j, -1, w->x[j], w->y[j], dx / d, dy / d, rs - d, 0.0, 0.0,
                            p->xi_t[k], p->xi_r[k], p->bridge[k]};
    const double vn = (w->vx[i] - w->vx[j]) * c.nx + (w->vy[i] - w->vy[j]) * c.ny;
    if (!contact_forces(w, i, j, 2.0 * w->r[i] * w->r[j] / rs, vn, &c)) continue;
    count++;
    if (fn) fn(user, &c);
  }
  for (int kw = 0; kw < w->nwalls; kw++) {
    const wall *wl = &w->walls[kw];
    if (!wl->active) continue;
    for (int i = 0; i < w->n; i++) {
      const double px = w->x[i] - wl->x0, py = w->y[i] - wl->y0;
      double s = px * wl->ux + py * wl->uy;
      if (s < 0.0) s = 0.0;
      if (s > wl->len) s = wl->len;
      const double qx = px - s * wl->ux, qy = py - s * wl->uy, d = sqrt(qx * qx + qy * qy);
      if (!(d > 0.0)) continue;
      saren_contact_info c = {i, -1, kw, wl->x0 + s * wl->ux, wl->y0 + s * wl->uy, -qx / d, -qy / d,
                              w->r[i] - d, 0.0, 0.0, wl->xi_t[i], wl->xi_r[i], wl->bridge[i]};
      const double vn = w->vx[i] * c.nx + w->vy[i] * c.ny;
      if (!contact_forces(w, i, -1, 2.0 * w->r[i], vn, &c)) continue;
      count++;
      if (fn) fn(user, &c);
    }
  }
  return count;
}

/* ---- restart state ---------------------------------------------------------- */

#define STATE_TRY(call) do { saren_status st_ = (call); if (st_) return st_; } while (0)

/* Scalars: derived parameters, bridge law, modified definition fields, time, statistics. */
static saren_status state_scalars(saren_world *w, const saren_state_io *io, saren_error *err) {
  saren_world_stats *t = &w->stats;
  double d[] = {w->k, w->kt, w->eta, w->eta_t, w->dt, w->t_c, w->r_max, w->r_min, w->skin, w->cutoff_extra,
                w->rupture_max, w->time, w->def.gravity_x, w->def.gravity_y, w->def.bridge_volume,
                w->def.sleep_speed, w->def.sleep_time, w->bridge.volume, w->bridge.rupture, w->bridge.gamma,
                w->bridge.cos_phi, w->bridge.s_min, t->max_overlap, t->max_speed, t->kinetic,
                (double)t->steps, (double)t->rebuilds, (double)t->sleeping_steps, (double)t->particle_steps,
                (double)t->slow_steps, (double)t->fast_forward_steps, (double)t->wake_checks, (double)t->wake_woken};
  int iv[] = {w->n, w->next_id, w->pairs.n, w->nwalls, w->per_grain, w->wet, w->need_rebuild, w->prepared,
              t->removed_edge, t->lost, t->contacts, t->bridges};
  const size_t nd = sizeof d / sizeof d[0], ni = sizeof iv / sizeof iv[0];
  STATE_TRY(io->i32(io->user, "world_counts", ni, iv, err));
  STATE_TRY(io->f64(io->user, "world_scalars", nd, d, err));
  if (!io->loading) return SAREN_OK;
  if (iv[0] < 0 || iv[0] > w->cap || iv[2] < 0 || iv[3] != w->nwalls)
    return saren_fail(err, SAREN_EINVAL, "restart: %d grains and %d walls do not fit this world (capacity %d, %d walls)",
                      iv[0], iv[3], w->cap, w->nwalls);
  w->k = d[0]; w->kt = d[1]; w->eta = d[2]; w->eta_t = d[3]; w->dt = d[4]; w->t_c = d[5]; w->r_max = d[6];
  w->r_min = d[7]; w->skin = d[8]; w->cutoff_extra = d[9]; w->rupture_max = d[10]; w->time = d[11];
  w->def.gravity_x = d[12]; w->def.gravity_y = d[13]; w->def.bridge_volume = d[14]; w->def.sleep_speed = d[15];
  w->def.sleep_time = d[16]; w->bridge.volume = d[17]; w->bridge.rupture = d[18]; w->bridge.gamma = d[19];
  w->bridge.cos_phi = d[20]; w->bridge.s_min = d[21]; t->max_overlap = d[22]; t->max_speed = d[23];
  t->kinetic = d[24]; t->steps = (long)d[25]; t->rebuilds = (long)d[26]; t->sleeping_steps = (long)d[27];
  t->particle_steps = (long)d[28]; t->slow_steps = (long)d[29]; t->fast_forward_steps = (long)d[30];
  t->wake_checks = (long)d[31]; t->wake_woken = (long)d[32];
  w->n = iv[0]; w->next_id = iv[1]; w->pairs.n = iv[2]; w->per_grain = iv[4]; w->wet = iv[5];
  w->need_rebuild = iv[6]; w->prepared = iv[7]; t->removed_edge = iv[8]; t->lost = iv[9]; t->contacts = iv[10];
  t->bridges = iv[11];
  t->dt = w->dt;
  t->t_c = w->t_c;
  w->awake_dirty = w->active_dirty = 1; /* awake[] and active[] follow from asleep[] */
  w->domain_dirty = 1; /* checked at the next step, as a grain added before the save would be */
  w->nwoken = 0;
  return SAREN_OK;
}

static saren_status state_grains(saren_world *w, const saren_state_io *io, saren_error *err) {
  const size_t n = (size_t)w->n;
  struct { const char *name; double *v; } dd[] = {
      {"grain_x", w->x}, {"grain_y", w->y}, {"grain_vx", w->vx}, {"grain_vy", w->vy}, {"grain_omega", w->w},
      {"grain_fx", w->fx}, {"grain_fy", w->fy}, {"grain_torque", w->tq}, {"grain_radius", w->r},
      {"grain_mass", w->m}, {"grain_inv_mass", w->inv_m}, {"grain_inv_inertia", w->inv_i},
      {"grain_x_list", w->x0}, {"grain_y_list", w->y0}, {"grain_still_time", w->still},
      {"grain_volume", w->gv}, {"grain_rupture", w->gr}, {"grain_sqrt_volume", w->gq}, {"grain_sqrt_rupture", w->gg}};
  for (size_t k = 0; k < sizeof dd / sizeof dd[0]; k++) STATE_TRY(io->f64(io->user, dd[k].name, n, dd[k].v, err));
  STATE_TRY(io->i32(io->user, "grain_id", n, w->id, err));
  STATE_TRY(io->u8(io->user, "grain_fixed", n, w->fixed, err));
  STATE_TRY(io->u8(io->user, "grain_asleep", n, w->asleep, err));
  return SAREN_OK;
}

static saren_status state_pairs(saren_world *w, const saren_state_io *io, saren_error *err) {
  pair_list *p = &w->pairs;
  const size_t n = (size_t)p->n;
  if (io->loading && p->n > p->cap) {
    int *i = realloc(p->i, n * sizeof *i), *j = i ? realloc(p->j, n * sizeof *j) : NULL;
    if (i) p->i = i;
    if (j) p->j = j;
    double *a = j ? realloc(p->xi_t, n * sizeof *a) : NULL;
    if (a) p->xi_t = a;
    double *b = a ? realloc(p->xi_r, n * sizeof *b) : NULL;
    if (b) p->xi_r = b;
    double *f = b ? realloc(p->pull, n * sizeof *f) : NULL;
    if (f) p->pull = f;
    unsigned char *c = f ? realloc(p->bridge, n) : NULL;
    if (c) p->bridge = c;
    if (!c) return saren_fail(err, SAREN_ENOMEM, "restart: out of memory for %d pairs", p->n);
    p->cap = p->n;
  }
  STATE_TRY(io->i32(io->user, "pair_i", n, p->i, err));
  STATE_TRY(io->i32(io->user, "pair_j", n, p->j, err));
  STATE_TRY(io->f64(io->user, "pair_xi_t", n, p->xi_t, err));
  STATE_TRY(io->f64(io->user, "pair_xi_r", n, p->xi_r, err));
  STATE_TRY(io->f64(io->user, "pair_pull", n, p->pull, err));
  STATE_TRY(io->u8(io->user, "pair_bridge", n, p->bridge, err));
  return SAREN_OK;
}

/* Walls: active flags and their per-grain histories, wall-major [nwalls * n]. */
/* One per-grain wall array (wall-major [nwalls * n]) through buf. */
static saren_status state_wall_f64(saren_world *w, const saren_state_io *io, const char *name, size_t field, double *buf,
                                   saren_error *err) {
  const int nw = w->nwalls, n = w->n;
  for (int k = 0; k < nw && !io->loading; k++)
    memcpy(buf + (size_t)k * n, *(double **)((char *)&w->walls[k] + field), (size_t)n * sizeof *buf);
  saren_status st = io->f64(io->user, name, (size_t)nw * (size_t)n, buf, err);
  for (int k = 0; k < nw && io->loading && !st; k++)
    memcpy(*(double **)((char *)&w->walls[k] + field), buf + (size_t)k * n, (size_t)n * sizeof *buf);
  return st;
}

/* Walls: active flags and their per-grain histories, wall-major [nwalls * n]. */
static saren_status state_walls(saren_world *w, const saren_state_io *io, saren_error *err) {
  const int nw = w->nwalls, n = w->n;
  unsigned char active[SAREN_MAX_WALLS];
  for (int k = 0; k < nw; k++) active[k] = (unsigned char)w->walls[k].active;
  STATE_TRY(io->u8(io->user, "wall_active", (size_t)nw, active, err));
  const size_t m = (size_t)nw * (size_t)n;
  double *t = malloc((m + 1) * sizeof *t);
  unsigned char *b = malloc(m + 1);
  saren_status st = t && b ? SAREN_OK : saren_fail(err, SAREN_ENOMEM, "restart: out of memory");
  if (!st) st = state_wall_f64(w, io, "wall_xi_t", offsetof(wall, xi_t), t, err);
  if (!st) st = state_wall_f64(w, io, "wall_xi_r", offsetof(wall, xi_r), t, err);
  if (!st) st = state_wall_f64(w, io, "wall_pull", offsetof(wall, pull), t, err);
  for (int k = 0; k < nw && !io->loading && !st; k++) memcpy(b + (size_t)k * n, w->walls[k].bridge, (size_t)n);
  if (!st) st = io->u8(io->user, "wall_bridge", m, b, err);
  for (int k = 0; k < nw && io->loading && !st; k++) {
    w->walls[k].active = active[k];
    memcpy(w->walls[k].bridge, b + (size_t)k * n, (size_t)n);
  }
  free(t); free(b);
  return st;
}

saren_status saren_world_state(saren_world *w, const saren_state_io *io, saren_error *err) {
  STATE_TRY(state_scalars(w, io, err));
  STATE_TRY(state_grains(w, io, err));
  STATE_TRY(state_pairs(w, io, err));
  return state_walls(w, io, err);
}
#undef STATE_TRY
