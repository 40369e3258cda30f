saren_test(test_tilt test_tilt.c)
add_test(NAME scene_tilt_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_tilt_cli.sh ${SAREN_EXE} ${CF_CHECK}
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
