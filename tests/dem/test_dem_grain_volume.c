/* Per-grain bridge volumes (saren_world_set_grain_volumes):
 * 1. a pair with V_1 != V_2 pulls with the Willett force of V_12 = sqrt(V_1 V_2)
 *    and ruptures at 2 S_c = (1 + phi/2) V_12^(1/3); a grain on a wall uses its own V;
 * 2. a dry grain (V = 0) makes a dry contact, and drying a grain removes its bridges;
 * 3. equal per-grain volumes reproduce uniform mode (a settling pile, to rounding);
 * 4. NaN, negative and out-of-Willett-range entries are refused with SAREN_EINVAL,
 *    naming the grain, and leave the world unchanged;
 * 5. grains removed over the domain edge take their V along, the others keep theirs;
 * 6. grains added in per-grain mode are dry; saren_world_set_bridge_volume returns
 *    to uniform mode.
 * Forces are read through the public API: dt is made tiny (dt_fraction 1e-6) so a
 * grain at rest does not move within one step, and the step's velocity is
 * v = dt F / m, the force at the gap the test placed it at. */
#include <string.h>

#include "check.h"
#include "saren/contact.h"
#include "saren/dem.h"

static const double GAMMA = 0.073, S_MIN = 0.5e-6;
static double phi(void) { return 20.0 * SAREN_PI / 180.0; }

/* Zero gravity, tiny dt (forces readable from one step), no sleeping. */
static saren_world_def probe_def(void) {
  saren_world_def def = saren_default_world_def();
  def.gravity_y = 0.0;
  def.dt_fraction = 1e-6;
  return def;
}

/* Capped Willett force at surface gap for volume V (what the world should apply). */
static double willett(double R, double V, double gap) {
  double S = 0.5 * gap;
  if (S < S_MIN) S = S_MIN;
  return saren_willett_force(R, V, GAMMA, cos(phi()), S);
}

/* Move free grain i to (x, y) in one step, then stop it there. */
static void move_to(saren_world *w, int i, double x, double y) {
  saren_error err = {0};
  saren_grains g = saren_world_grains(w);
  double dt = saren_world_get_stats(w).dt;
  saren_world_set_velocity(w, i, (x - g.x[i]) / dt, (y - g.y[i]) / dt, 0.0);
  saren_world_step(w, 1, &err);
  saren_world_set_velocity(w, i, 0.0, 0.0, 0.0);
}

/* Force on grain i (at rest) from one step: F = m v / dt. */
static void force_on(saren_world *w, int i, double *Fx, double *Fy) {
  saren_error err = {0};
  double dt = saren_world_get_stats(w).dt;
  saren_world_step(w, 1, &err);
  saren_grains g = saren_world_grains(w);
  *Fx = g.m[i] * g.vx[i] / dt;
  *Fy = g.m[i] * g.vy[i] / dt;
  saren_world_set_velocity(w, i, 0.0, 0.0, 0.0);
}

/* Fixed grain 0 at the origin, free grain 1 overlapping it by 10 nm along +x:
 * bridges (if any) form when the world is prepared. */
static saren_world *pair_world(double r0, double r1, double V0, double V1) {
  saren_error err = {0};
  saren_world_def def = probe_def();
  saren_world *w = saren_world_create(&def, 4, &err);
  saren_world_add_grain(w, 0.0, 0.0, r0, 1);
  saren_world_add_grain(w, r0 + r1 - 1e-8, 0.0, r1, 0);
  double V[2] = {V0, V1};
  if (saren_world_set_grain_volumes(w, V, &err) != SAREN_OK) printf("set_grain_volumes: %s\n", err.msg);
  if (saren_world_prepare(w, &err) != SAREN_OK) printf("prepare: %s\n", err.msg);
  return w;
}

static void test_pair_law(void) {
  const double r0 = 125e-6, r1 = 100e-6, V0 = 2e-18, V1 = 5e-19;
  const double V01 = sqrt(V0 * V1), R = 2.0 * r0 * r1 / (r0 + r1);
  const double rupture = saren_bridge_rupture(V01, phi());
  saren_world *w = pair_world(r0, r1, V0, V1);
  CHECK(saren_world_get_stats(w).bridges == 1, "1: bridge formed on contact between two wet grains");
  CHECK(saren_world_grain_volume(w, 0) == V0 && saren_world_grain_volume(w, 1) == V1,
        "1: saren_world_grain_volume returns each grain's V (%g, %g)", saren_world_grain_volume(w, 0),
        saren_world_grain_volume(w, 1));
  double Fx, Fy;
  /* gaps in the Willett range (S > s_min) and under the cap */
  const double gaps[3] = {0.5 * rupture, 0.9 * rupture, 0.4e-6};
  for (int k = 0; k < 3; k++) {
    move_to(w, 1, r0 + r1 + gaps[k], 0.0);
    saren_grains g = saren_world_grains(w);
    double gap = g.x[1] - g.x[0] - r0 - r1;
    force_on(w, 1, &Fx, &Fy);
    char what[160];
    snprintf(what, sizeof what, "1: pull at gap %.3g um = Willett force of sqrt(V1 V2) = %.3g m^3 (N)", gap * 1e6, V01);
    CHECK_REL(-Fx, willett(R, V01, gap), 1e-9, what);
  }
  /* rupture: present just inside 2 S_c(V_12), absent just outside (the largest
   * grain's rupture 2 S_c(V_0) is 26% further out) */
  move_to(w, 1, r0 + r1 + rupture * (1.0 - 1e-6), 0.0);
  force_on(w, 1, &Fx, &Fy);
  CHECK(saren_world_get_stats(w).bridges == 1 && Fx < 0.0,
        "1: bridge holds at gap (1 - 1e-6) x (1 + phi/2) cbrt(sqrt(V1 V2)) = %.6g um (F = %.3g N)",
        rupture * 1e6, Fx);
  move_to(w, 1, r0 + r1 + rupture * (1.0 + 1e-6), 0.0);
  force_on(w, 1, &Fx, &Fy);
  CHECK(saren_world_get_stats(w).bridges == 0 && Fx == 0.0,
        "1: bridge ruptured at gap (1 + 1e-6) x (1 + phi/2) cbrt(sqrt(V1 V2)) (bridges %d, F = %.3g N)",
        saren_world_get_stats(w).bridges, Fx);
  saren_world_destroy(w);

  /* a grain on a wall: its own V, R = 2 r */
  saren_error err = {0};
  saren_world_def def = probe_def();
  w = saren_world_create(&def, 2, &err);
  saren_world_add_wall(w, -1e-3, 0.0, 1e-3, 0.0);
  saren_world_add_grain(w, 0.0, r1 - 1e-8, r1, 0);
  double V[1] = {V1};
  saren_world_set_grain_volumes(w, V, &err);
  saren_world_prepare(w, &err);
  double rw = saren_bridge_rupture(V1, phi());
  move_to(w, 0, 0.0, r1 + 0.5 * rw);
  saren_grains g = saren_world_grains(w);
  double gap = g.y[0] - r1;
  force_on(w, 0, &Fx, &Fy);
  CHECK_REL(-Fy, willett(2.0 * r1, V1, gap), 1e-9, "1: grain on a wall pulls with the Willett force of its own V (N)");
  move_to(w, 0, 0.0, r1 + rw * (1.0 + 1e-6));
  force_on(w, 0, &Fx, &Fy);
  CHECK(saren_world_get_stats(w).bridges == 0 && Fy == 0.0, "1: wall bridge ruptured just beyond 2 S_c(V_i)");
  saren_world_destroy(w);
}

static void test_dry_grain(void) {
  const double r = 125e-6, Vw = 2e-18;
  const double rw = saren_bridge_rupture(Vw, phi());
  double Fx, Fy;
  /* control: both wet */
  saren_world *w = pair_world(r, r, Vw, Vw);
  CHECK(saren_world_get_stats(w).bridges == 1, "2: control: two wet grains in contact form a bridge");
  /* drying one grain removes the existing bridge */
  double Vd[2] = {0.0, Vw};
  saren_error err = {0};
  CHECK(saren_world_set_grain_volumes(w, Vd, &err) == SAREN_OK, "2: grain 0 dried");
  move_to(w, 1, 2 * r + 0.3 * rw, 0.0);
  force_on(w, 1, &Fx, &Fy);
  CHECK(saren_world_get_stats(w).bridges == 0 && Fx == 0.0,
        "2: drying grain 0 removed its bridge (bridges %d, F at 0.3 2S_c = %.3g N)", saren_world_get_stats(w).bridges,
        Fx);
  saren_world_destroy(w);

  /* one grain dry from the start */
  w = pair_world(r, r, 0.0, Vw);
  saren_world_step(w, 1, &err);
  saren_world_stats st = saren_world_get_stats(w);
  CHECK(st.contacts == 1 && st.bridges == 0, "2: dry + wet grain in contact: no bridge (contacts %d, bridges %d)",
        st.contacts, st.bridges);
  move_to(w, 1, 2 * r + 0.3 * rw, 0.0);
  force_on(w, 1, &Fx, &Fy);
  CHECK(Fx == 0.0, "2: dry + wet grain apart by 0.3 2S_c(V_wet): no attraction (F = %.3g N)", Fx);
  saren_world_destroy(w);

  /* a dry grain on a wall next to a wet one */
  saren_world_def def = probe_def();
  w = saren_world_create(&def, 2, &err);
  saren_world_add_wall(w, -1e-2, 0.0, 1e-2, 0.0);
  saren_world_add_grain(w, 0.0, r - 1e-8, r, 0);
  saren_world_add_grain(w, 1e-3, r - 1e-8, r, 0);
  double V[2] = {0.0, Vw};
  saren_world_set_grain_volumes(w, V, &err);
  saren_world_prepare(w, &err);
  st = saren_world_get_stats(w);
  CHECK(st.contacts == 2 && st.bridges == 1, "2: on a wall: the wet grain bridges, the dry one does not (contacts %d, "
        "bridges %d)", st.contacts, st.bridges);
  saren_world_destroy(w);
}

/* ~100 grains settling in a box under gravity; mode 0: uniform V, 1: per-grain V. */
static saren_world *pile(int mode, double V, long steps) {
  saren_error err = {0};
  saren_world_def def = saren_default_world_def();
  def.k = 10.0;
  def.gravity_y = -100.0; /* settles within the run */
  if (mode == 0) def.bridge_volume = V;
  const int nx = 10, ny = 10;
  const double rmax = 150e-6, L = nx * 2.1 * rmax;
  saren_world *w = saren_world_create(&def, nx * ny, &err);
  unsigned long long s = 42;
  for (int k = 0; k < nx * ny; k++) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    double r = 100e-6 + 50e-6 * (double)(s >> 11) / 9007199254740992.0;
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    double jitter = 0.04 * rmax * (2.0 * (double)(s >> 11) / 9007199254740992.0 - 1.0); /* no stacked columns */
    saren_world_add_grain(w, (k % nx + 0.5) * 2.1 * rmax + jitter, (k / nx + 0.5) * 2.1 * rmax, r, 0);
  }
  saren_world_add_wall(w, 0.0, 0.0, L, 0.0);
  saren_world_add_wall(w, 0.0, 0.0, 0.0, 4 * L);
  saren_world_add_wall(w, L, 0.0, L, 4 * L);
  if (mode == 1) {
    double Vs[100];
    for (int k = 0; k < nx * ny; k++) Vs[k] = V;
    if (saren_world_set_grain_volumes(w, Vs, &err)) printf("set_grain_volumes: %s\n", err.msg);
  }
  if (saren_world_prepare(w, &err)) printf("prepare: %s\n", err.msg);
  if (saren_world_step(w, steps, &err)) printf("step: %s\n", err.msg);
  return w;
}

static void test_equal_volumes(void) {
  const double V = 3e-19;
  const long steps = 30000;
  saren_world *a = pile(0, V, steps), *b = pile(1, V, steps);
  saren_grains ga = saren_world_grains(a), gb = saren_world_grains(b);
  saren_world_stats sa = saren_world_get_stats(a), sb = saren_world_get_stats(b);
  double worst = 0.0, rmin = INFINITY, ymax = 0.0;
  for (int i = 0; i < ga.n; i++) {
    double d = hypot(ga.x[i] - gb.x[i], ga.y[i] - gb.y[i]);
    if (d > worst) worst = d;
    if (ga.r[i] < rmin) rmin = ga.r[i];
    if (ga.y[i] > ymax) ymax = ga.y[i];
  }
  printf("3: pile after %ld steps: %d bridges, %d contacts (uniform) / %d, %d (per-grain), max speed %.3g m/s, "
         "top %.3g mm\n", steps, sa.bridges, sa.contacts, sb.bridges, sb.contacts, sa.max_speed, ymax * 1e3);
  CHECK(sa.bridges > 100 && sa.bridges == sb.bridges, "3: settled wet pile: %d bridges in both modes", sa.bridges);
  CHECK(worst <= 1e-9 * rmin, "3: equal per-grain volumes reproduce uniform mode: max position difference %.3g r_min "
        "(tol 1e-9)", worst / rmin);
  /* stronger, by design (V_ij = V_i exactly when V_i = V_j): the same bits */
  CHECK(saren_world_hash(a) == saren_world_hash(b), "3: ... bit for bit (state hash %016llx vs %016llx)",
        saren_world_hash(a), saren_world_hash(b));
  saren_world_destroy(a);
  saren_world_destroy(b);
}

/* three grains in a touching row, the last small (r = 50 um: V limit 1.25e-16 m^3) */
static saren_world *row_world(const double *Vg) {
  saren_error err = {0};
  saren_world_def def = saren_default_world_def();
  def.k = 10.0;
  def.gravity_y = 0.0;
  def.bridge_volume = 1e-18;
  saren_world *w = saren_world_create(&def, 3, &err);
  saren_world_add_grain(w, 0.0, 0.0, 125e-6, 0);
  saren_world_add_grain(w, 250e-6 - 1e-7, 0.0, 125e-6, 0);
  saren_world_add_grain(w, 425e-6 - 2e-7, 0.0, 50e-6, 0);
  saren_world_set_velocity(w, 0, 0.01, 0.0, 0.0);
  if (Vg) saren_world_set_grain_volumes(w, Vg, &err);
  saren_world_prepare(w, &err);
  saren_world_step(w, 100, &err);
  return w;
}

static void test_bad_input(void) {
  const double good[3] = {1e-18, 2e-18, 3e-19};
  saren_world *w = row_world(good), *twin = row_world(good);
  const double bad[3][3] = {{1e-18, NAN, 1e-18}, {-1e-18, 1e-18, 1e-18}, {1e-18, 1e-18, 2e-16}};
  const char *name[3] = {"grain 1 (", "grain 0 (", "grain 2 ("}, *value[3] = {"nan", "-1e-18", "2e-16"};
  const char *why[3] = {"NaN", "negative", "above the Willett limit of grain 2 (valid for grains 0, 1)"};
  unsigned long long h0 = saren_world_hash(w);
  for (int k = 0; k < 3; k++) {
    saren_error err = {0};
    saren_status st = saren_world_set_grain_volumes(w, bad[k], &err);
    CHECK(st == SAREN_EINVAL && strstr(err.msg, name[k]) && strstr(err.msg, value[k]),
          "4: %s refused with SAREN_EINVAL naming the grain and value: \"%s\"", why[k], err.msg);
    int same = saren_world_hash(w) == h0;
    for (int i = 0; i < 3; i++) same = same && saren_world_grain_volume(w, i) == good[i];
    CHECK(same, "4: world unchanged after the refused call (hash, volumes)");
  }
  saren_error err = {0};
  saren_world_step(w, 2000, &err);
  saren_world_step(twin, 2000, &err);
  CHECK(saren_world_hash(w) == saren_world_hash(twin) && saren_world_get_stats(w).bridges > 0,
        "4: 2000 steps later it matches a twin that never saw the bad calls (%d bridges)",
        saren_world_get_stats(w).bridges);
  saren_world_destroy(w);
  saren_world_destroy(twin);

  /* in uniform mode a refused call keeps uniform mode */
  w = row_world(NULL);
  err.msg[0] = 0;
  saren_status st = saren_world_set_grain_volumes(w, bad[2], &err);
  CHECK(st == SAREN_EINVAL && saren_world_grain_volume(w, 0) == 1e-18 && saren_world_grain_volume(w, 2) == 1e-18,
        "4: refused in uniform mode: still uniform (V_2 = %g)", saren_world_grain_volume(w, 2));
  saren_world_destroy(w);
}

static void test_removal(void) {
  /* ids 0..5 in a row; ids 0 and 3 fall over the edge; ids 4 (fixed) and 5
   * (touching it) keep a bridge whose force must still use their own V */
  const double r = 125e-6, y0 = 0.0;
  saren_error err = {0};
  saren_world_def def = probe_def();
  def.k = 10.0;
  saren_world *w = saren_world_create(&def, 6, &err);
  for (int k = 0; k < 4; k++) saren_world_add_grain(w, 1e-3 * k, y0, r, 0);
  saren_world_add_grain(w, 5e-3, y0, r, 1);
  saren_world_add_grain(w, 5e-3 + 2 * r - 1e-8, y0, r, 0);
  double V[6];
  for (int k = 0; k < 6; k++) V[k] = (k + 1) * 1e-19;
  saren_world_set_grain_volumes(w, V, &err);
  saren_world_set_domain(w, -1e-2, 1e-2, y0 - 1e-3, 1e-2, -1.0, y0);
  saren_world_prepare(w, &err);
  saren_world_set_velocity(w, 0, 0.0, -100.0, 0.0);
  saren_world_set_velocity(w, 3, 0.0, -100.0, 0.0);
  long steps = 0;
  while (saren_world_get_stats(w).n > 4 && steps < 1000000) {
    saren_world_step(w, 1000, &err);
    steps += 1000;
  }
  saren_world_stats st = saren_world_get_stats(w);
  saren_grains g = saren_world_grains(w);
  CHECK(st.removed_edge == 2 && st.n == 4, "5: two grains removed over the edge after %ld steps (n = %d)", steps, st.n);
  int ok = 1;
  for (int i = 0; i < g.n; i++) {
    printf("   index %d: id %d, V %g m^3\n", i, g.id[i], saren_world_grain_volume(w, i));
    ok = ok && saren_world_grain_volume(w, i) == V[g.id[i]];
  }
  CHECK(ok && g.id[g.n - 1] == 5, "5: the remaining grains keep their own V under their new indices");
  /* the law uses the carried data: the pair (ids 4, 5) pulls with sqrt(V_4 V_5) */
  int a = g.n - 2, b = g.n - 1;
  move_to(w, b, g.x[a] + 2 * r + 0.5 * saren_bridge_rupture(sqrt(V[4] * V[5]), phi()), y0);
  g = saren_world_grains(w);
  double gap = hypot(g.x[b] - g.x[a], g.y[b] - g.y[a]) - 2 * r, Fx, Fy;
  force_on(w, b, &Fx, &Fy);
  CHECK_REL(-Fx, willett(r, sqrt(V[4] * V[5]), gap), 1e-9, "5: after the removal the pair (ids 4, 5) pulls with "
            "the Willett force of sqrt(V_4 V_5) (N)");
  /* a grain added now reuses a freed slot (that held a wet grain's data): dry */
  int i = saren_world_add_grain(w, -5e-3, y0, r, 0);
  CHECK(i == 4 && saren_world_grain_volume(w, i) == 0.0 && saren_world_grain_volume(w, 3) == V[5],
        "5: a grain added into a freed slot is dry (index %d, V = %g)", i, saren_world_grain_volume(w, i));
  saren_world_destroy(w);
}

static void test_added_and_uniform(void) {
  const double r = 125e-6, Vw = 2e-18;
  saren_error err = {0};
  saren_world_def def = probe_def();
  saren_world *w = saren_world_create(&def, 3, &err);
  saren_world_add_grain(w, 0.0, 0.0, r, 1);
  double V[1] = {Vw};
  saren_world_set_grain_volumes(w, V, &err);
  saren_world_prepare(w, &err);
  int i = saren_world_add_grain(w, 2 * r - 1e-8, 0.0, r, 0);
  saren_world_step(w, 1, &err);
  saren_world_stats st = saren_world_get_stats(w);
  CHECK(saren_world_grain_volume(w, i) == 0.0 && saren_world_grain_volume(w, 0) == Vw && st.contacts == 1 &&
        st.bridges == 0, "6: a grain added in per-grain mode is dry (V = %g; contacts %d, bridges %d)",
        saren_world_grain_volume(w, i), st.contacts, st.bridges);
  CHECK(saren_world_set_bridge_volume(w, 1e-18, &err) == SAREN_OK && saren_world_grain_volume(w, 0) == 1e-18 &&
        saren_world_grain_volume(w, i) == 1e-18, "6: saren_world_set_bridge_volume returns to uniform mode");
  saren_world_step(w, 1, &err);
  CHECK(saren_world_get_stats(w).bridges == 1, "6: uniform mode: the touching pair now bridges");
  CHECK(isnan(saren_world_grain_volume(w, 2)), "6: saren_world_grain_volume of a non-grain index is NaN");
  saren_world_destroy(w);
}

int main(void) {
  test_pair_law();
  test_dry_grain();
  test_equal_volumes();
  test_bad_input();
  test_removal();
  test_added_and_uniform();
  return check_done();
}
