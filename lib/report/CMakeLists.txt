# cagex_report: the report of cagex run folders (HTML and PDF): lib/vtk's
# rendering for the pictures, VTK's charts for the histograms, Qt's
# QPdfWriter + QTextDocument for the PDF (Qt Gui only, no widgets, no web engine).
find_package(Qt5 5.15 REQUIRED COMPONENTS Core Gui)
add_library(cagex_report STATIC
  src/run_data.cpp
  src/figures.cxx
  src/document.cpp
  src/html.cpp
  src/pdf.cpp
  src/report.cpp
  src/study_report.cpp
  src/study_figures.cxx)
target_include_directories(cagex_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set(CAGEX_REPORT_VTK_MODULES VTK::ChartsCore VTK::CommonColor VTK::ViewsContext2D VTK::RenderingContext2D VTK::RenderingContextOpenGL2)
target_link_libraries(cagex_report
  PUBLIC cagex_core
  PRIVATE cagex_vtk ${CAGEX_REPORT_VTK_MODULES} Qt5::Gui nlohmann_json::nlohmann_json)
vtk_module_autoinit(TARGETS cagex_report MODULES ${CAGEX_REPORT_VTK_MODULES})
cagex_target_defaults(cagex_report)
