# cagex run / cagex deform end to end (on resources/examples).
add_test(NAME cli_run COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh $<TARGET_FILE:cagex> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_run PROPERTIES LABELS "cli" TIMEOUT 300)
