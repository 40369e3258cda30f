/* saren/scene.h — DEM scenes built on saren/dem.h: the paper's repose test.
 *
 * Repose test (seed paper §3.3, design §1): walls at x = -5 d_max and
 * x = 20 d_max on a floor (y = 0) that ends at the right wall; one grain per
 * cell of cell_size x cell_size (cell_size = 2 d_max in the paper) at a random
 * position inside its cell, rows stacked upwards; free fall until at rest;
 * the right wall is removed; grains that fall over the floor's edge are
 * removed; when at rest, theta(x) = atan(h / (20 d_max - x)) with (x, h) the
 * centre of the highest grain whose centre lies within d_max/2 of x, and
 * theta_r = mean of theta(0) and theta(10 d_max).
 * At rest: the largest grain speed stays below rest_speed * sqrt(g d_mean)
 * for rest_time * sqrt(d_mean / g). A pile that does not flow (its right face
 * keeps more than half its height) is flagged and theta_r = 90 deg, as the
 * paper reports for 150 um grains. */
#ifndef SAREN_SCENE_H
#define SAREN_SCENE_H

#include "saren/dem.h"

typedef struct saren_repose_def {
  saren_world_def world;   /* contact, bridge, gravity (gravity_y < 0) */
  int count;               /* grains; 800 (paper Table 1) */
  double mean_diameter;    /* [m]; 250e-6 (paper Fig. 2: 200-300 um) */
  double diameter_spread;  /* diameters uniform in mean +- spread [m]; 50e-6 (paper §3.3) */
  double cell_size;        /* generation cell / d_max; 2 (paper §3.3) */
  double rest_speed;       /* at-rest speed / sqrt(g d_mean); 0.01 */
  double rest_time;        /* at-rest hold / sqrt(d_mean / g); 5 */
  double sleep_speed;      /* sleeping: grains slower than this / sqrt(g d_mean)...; 0 = off */
  double sleep_time;       /* ...for this / sqrt(d_mean / g) sleep (docs/performance.md) */
  double settle_time_max;  /* limit for the fall [s]; 5 */
  double flow_time_max;    /* limit for the flow [s]; 5 */
  unsigned long seed;      /* GSL mt19937 seed */
  int keep_grains;         /* 1: return final grain positions in the result */
  /* progress: called now and then with the fraction of the time limit used */
  void (*progress)(void *user, int phase, double sim_time);
  void *progress_user;
} saren_repose_def;

saren_repose_def saren_default_repose_def(void);

typedef struct saren_repose_result {
  double theta_r;          /* [deg]; 90 when the pile did not flow */
  double theta_0, theta_10;/* [deg] at x = 0 and x = 10 d_max */
  int flowed;              /* 0: the pile stood (theta_r = 90 by convention) */
  int settled;             /* 1: at rest before the fall's time limit */
  int at_rest;             /* 1: at rest before the flow's time limit */
  int lost;                /* grains that left the domain other than over the edge */
  int removed;             /* grains removed over the edge */
  int remaining;           /* grains left in the pile */
  double settle_time, flow_time; /* simulated [s] */
  double wall_time;        /* [s] */
  double max_overlap;      /* largest overlap during the flow [m] */
  double mean_overlap_rest;/* mean overlap of contacts in the final pile [m] */
  double dt, t_c;          /* [s] */
  long steps, particle_steps, sleeping_steps, rebuilds;
  double settle_slow_share;   /* fall phase: share of integrated grain-steps spent on resting grains */
  double settle_sleep_share;  /* fall phase: share of grain-steps skipped by sleeping */
  int n_final;             /* grains in x, y, r below (keep_grains) */
  double *x, *y, *r;       /* caller frees with saren_repose_result_free */
} saren_repose_result;

saren_status saren_repose_run(const saren_repose_def *def, saren_repose_result *res, saren_error *err);
void saren_repose_result_free(saren_repose_result *res);

/* theta(x) of the paper: the highest grain centre within half_width of x_at,
 * angle atan(y / (x_right - x)) in degrees (y measured from the floor at 0).
 * Returns NAN if no grain is within reach. */
double saren_pile_angle(const double *x, const double *y, int n, double x_at, double half_width, double x_right);

#endif
