# cagex study end to end (issue 13) on resources/examples.
add_test(NAME cli_study COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/study_test.sh $<TARGET_FILE:cagex> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_study PROPERTIES LABELS "cli" TIMEOUT 300)
