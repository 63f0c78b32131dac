# `cagex info` end to end: a good file (exit 0, JSON parses, the numbers are
# right) and bad ones (non-zero exit, one line on stderr naming the file).
cagex_add_test(NAME info_cli_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/info_cli_test.cpp
  LIBS cagex_mesh nlohmann_json::nlohmann_json LABELS cli TIMEOUT 60)
set_property(TEST info_cli_test APPEND PROPERTY ENVIRONMENT "CAGEX_BIN=$<TARGET_FILE:cagex>")
add_dependencies(info_cli_test cagex)
