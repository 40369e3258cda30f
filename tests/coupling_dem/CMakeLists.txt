# coupling_dem: DEM-mode slope strip (saren/slope_dem.h); each test is a tiny strip (< 500 grains)
saren_test(test_dem_drying test_dem_drying.c)
saren_test(test_dem_constant test_dem_constant.c)
