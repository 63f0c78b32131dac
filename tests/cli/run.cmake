# cagex run / cagex deform end to end (on resources/examples).
add_test(NAME cli_run COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh $<TARGET_FILE:cagex> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_run PROPERTIES LABELS "cli" TIMEOUT 300)
# Sequences and the animation exports (issue 14): Blender and ffprobe when installed.
add_test(NAME cli_animation_export
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/animation_export_test.sh $<TARGET_FILE:cagex> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_animation_export PROPERTIES LABELS "cli;render" TIMEOUT 600)
# Screenshots of every target, and of a run whose cage fit blew up (issue 12).
add_test(NAME cli_screenshots COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/screenshots_test.sh $<TARGET_FILE:cagex> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_screenshots PROPERTIES LABELS "cli;render" TIMEOUT 300)
