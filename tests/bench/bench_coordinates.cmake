# Cage coordinates throughput (issue 3): MVC and GC against VTK's
# vtkMeanValueCoordinatesInterpolator on the horse and the elephant.
cagex_add_benchmark(bench_coordinates SOURCES bench_coordinates.cpp
                    LIBS cagex_coordinates cagex_mesh VTK::CommonDataModel VTK::CommonCore)
target_include_directories(bench_coordinates PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../unit)
