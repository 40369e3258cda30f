/* Season output records shared by table mode (season.c) and DEM mode
 * (slope_dem.c): one place appends records and flow events (private). */
#ifndef SAREN_COUPLING_SEASON_OUT_H
#define SAREN_COUPLING_SEASON_OUT_H

#include "saren/coupling.h"
#include "saren/slope.h"

/* Append a record of slope s (thickness per cell) at state st; a record at the
 * time of the last one replaces it (time stays monotonic, events are OR-ed). */
saren_status saren_season_add_rec(saren_season_out *o, const saren_slope *s, const saren_vstate *st, double tc,
                                  double tr, double steepest, double rsl_length, int event, saren_error *err);
/* Append one flow event. */
saren_status saren_season_add_flow(saren_season_out *o, const saren_flow_event *ev, saren_error *err);

#endif
