# Smoke tests of the real main window of cage-explorer (issue 7), under Xvfb
# (scripts/with-display.sh, QT_QPA_PLATFORM=xcb).
if(TARGET cagex_ui)
  cagex_add_test(NAME gui_main_window SOURCES ${CMAKE_CURRENT_LIST_DIR}/gui_main_window_test.cpp
                 LIBS cagex_gui_test_support cagex_ui Qt5::Test LABELS gui render TIMEOUT 120)
  vtk_module_autoinit(TARGETS gui_main_window MODULES ${VTK_LIBRARIES})
  # The window's export equals `cagex run` of the same project (issue 11).
  add_test(NAME gui_export_equals_cli
           COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/export_equals_cli.sh $<TARGET_FILE:cagex>
                   $<TARGET_FILE:cage-explorer> ${CMAKE_SOURCE_DIR})
  set_tests_properties(gui_export_equals_cli PROPERTIES LABELS "gui;cli" TIMEOUT 300
                       ENVIRONMENT "QT_QPA_PLATFORM=xcb")
  # File > Report... (issue 13): the same document as `cagex report`, written in the background.
  add_test(NAME gui_report
           COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/report_from_window.sh $<TARGET_FILE:cage-explorer> ${CMAKE_SOURCE_DIR})
  set_tests_properties(gui_report PROPERTIES LABELS "gui;render" TIMEOUT 300 ENVIRONMENT "QT_QPA_PLATFORM=xcb")
  # The Study panel (issue 13): cagex study in the background, the top row loaded and run.
  add_test(NAME gui_study
           COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/study_from_window.sh $<TARGET_FILE:cage-explorer> ${CMAKE_SOURCE_DIR})
  set_tests_properties(gui_study PROPERTIES LABELS "gui;render" TIMEOUT 300 ENVIRONMENT "QT_QPA_PLATFORM=xcb")
endif()
