# File > Export animation... (issue 14): the window's glTF and OBJ sequence
# equal `cagex export` of the run of its saved project; the Ogg video
# decodes (ffprobe); cancel leaves no file.
if(TARGET cagex_ui)
  cagex_add_test(NAME gui_animation_export SOURCES ${CMAKE_CURRENT_LIST_DIR}/gui_animation_export_test.cpp
                 LIBS cagex_gui_test_support cagex_ui cagex_export Qt5::Test nlohmann_json::nlohmann_json LABELS gui render TIMEOUT 300)
  target_compile_definitions(gui_animation_export PRIVATE CAGEX_PROGRAM="$<TARGET_FILE:cagex>")
  add_dependencies(gui_animation_export cagex)
  vtk_module_autoinit(TARGETS gui_animation_export MODULES ${VTK_LIBRARIES})
endif()
