# Climate forcing: orbit and calendar, sun and slope insolation, site files.
saren_test(test_orbit test_orbit.c)
saren_test(test_sun test_sun.c)
saren_test(test_site test_site.c)
add_test(NAME test_ls_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_ls_cli.sh ${SAREN_EXE}
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
