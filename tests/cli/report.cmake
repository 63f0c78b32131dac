# cagex report end to end (on resources/examples; renders: needs the X display).
add_test(NAME cli_report COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh $<TARGET_FILE:cagex> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_report PROPERTIES LABELS "cli;render" TIMEOUT 600)
