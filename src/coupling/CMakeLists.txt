# coupling: table-mode slope, calibration table, V(t) sources, season driver, pulses, compare
target_sources(saren PRIVATE calib.c slope.c vsource.c vsource_climate.c season.c pulse.c compare.c ncread.c)
target_sources(saren PRIVATE slope_dem.c)  # DEM-mode slope (saren/slope_dem.h)
