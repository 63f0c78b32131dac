# The Blender add-on, headless: blender -b --factory-startup --python
# test_addon.py installs the add-on zip the build made, imports the example
# OBJs, runs "Transfer pose through a cage" and checks the shape keys against
# `cagex run`'s output. Skipped (exit 77, with a message) where Blender is
# absent; scripts/test.sh installs it.
add_test(NAME blender_addon
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_blender_test.sh ${CMAKE_CURRENT_SOURCE_DIR}/test_addon.py
          ${CAGEX_BLENDER_ZIP} $<TARGET_FILE:cagex> ${CMAKE_SOURCE_DIR}/resources/examples
          ${CMAKE_CURRENT_BINARY_DIR}/blender_addon)
set_tests_properties(blender_addon PROPERTIES LABELS "blender" TIMEOUT 600 SKIP_RETURN_CODE 77)
