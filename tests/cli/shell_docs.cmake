# The generated bash completion (sourced in a plain bash: `complete -p cagex`,
# options and values of `cagex run`) and man page (rendered by groff
# without warnings, with every subcommand and parameter key).
add_test(NAME cli_bash_completion
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bash_completion_test.sh ${CAGEX_COMPLETION} $<TARGET_FILE:cagex>)
add_test(NAME cli_man_page
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/man_page_test.sh ${CAGEX_MAN_PAGE} $<TARGET_FILE:cagex>)
set_tests_properties(cli_bash_completion cli_man_page PROPERTIES LABELS cli TIMEOUT 60)
