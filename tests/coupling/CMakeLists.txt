# coupling: slope model, calibration table, events, pulses, compare
saren_test(test_slope test_slope.c)
saren_test(test_pulse test_pulse.c)
saren_test(test_coupling test_coupling.c)
