# coupling: table-mode slope, calibration table, V(t) sources, season driver, pulses, compare
target_sources(saren PRIVATE calib.c slope.c vsource.c season.c pulse.c compare.c ncread.c)
