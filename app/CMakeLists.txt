# cagex: the command line. Each subcommand lives in its own cmd_*.cpp and
# registers itself (see command.h), so main.cpp stays a thin dispatcher.
file(GLOB CAGEX_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cagex/cmd_*.cpp)
add_executable(cagex cagex/main.cpp cagex/command.cpp cagex/animation_options.cpp cagex/parameter_options.cpp ${CAGEX_COMMAND_SOURCES})
target_link_libraries(cagex PRIVATE cagex_core cagex_vtk cagex_report cagex_examples CLI11::CLI11 nlohmann_json::nlohmann_json)
vtk_module_autoinit(TARGETS cagex MODULES ${VTK_LIBRARIES})
cagex_target_defaults(cagex)
install(TARGETS cagex RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The bundled example, where the window looks beside its executable.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/examples DESTINATION ${CMAKE_INSTALL_DATADIR}/cage-explorer)
# cagex --version: the project version and the git commit of the build.
set(CAGEX_GIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/cagex_git_commit.h)
add_custom_target(cagex_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${CAGEX_GIT_HEADER}
          -P ${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${CAGEX_GIT_HEADER}
  COMMENT "version and git commit for cagex --version")
add_dependencies(cagex cagex_git_commit)
target_include_directories(cagex PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The bash completion script and the man page, written by cagex itself from
# its options and the parameter table (cmd_docs.cpp), so they follow the program.
set(CAGEX_COMPLETION ${CMAKE_CURRENT_BINARY_DIR}/share/bash-completion/completions/cagex CACHE INTERNAL
    "The generated bash completion of cagex")
set(CAGEX_MAN_PAGE ${CMAKE_CURRENT_BINARY_DIR}/share/man/man1/cagex.1 CACHE INTERNAL "The generated man page of cagex")
add_custom_command(OUTPUT ${CAGEX_COMPLETION} ${CAGEX_MAN_PAGE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/share/bash-completion/completions
          ${CMAKE_CURRENT_BINARY_DIR}/share/man/man1
  COMMAND cagex completion --output ${CAGEX_COMPLETION}
  COMMAND cagex man --output ${CAGEX_MAN_PAGE}
  DEPENDS cagex
  COMMENT "bash completion and man page of cagex"
  VERBATIM)
add_custom_target(cagex_shell_docs ALL DEPENDS ${CAGEX_COMPLETION} ${CAGEX_MAN_PAGE})
install(FILES ${CAGEX_COMPLETION} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
install(FILES ${CAGEX_MAN_PAGE} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

if(CAGEX_BUILD_GUI)
  add_subdirectory(cage-explorer)
endif()
