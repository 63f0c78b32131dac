# Cage coordinates (issue 3).
cagex_add_test(NAME unit_coordinates SOURCES coordinates_test.cpp LIBS cagex_coordinates LABELS unit)
cagex_add_test(NAME unit_coordinates_vtk SOURCES coordinates_vtk_test.cpp
               LIBS cagex_coordinates VTK::CommonDataModel VTK::CommonCore LABELS unit)
cagex_add_test(NAME unit_coordinates_harmonic SOURCES coordinates_harmonic_test.cpp
               LIBS cagex_coordinates LABELS unit)
# Batched (SIMD) kernels against the scalar ones: includes the private
# headers of lib/core/src.
cagex_add_test(NAME unit_coordinates_batch SOURCES coordinates_batch_test.cpp
               LIBS cagex_coordinates LABELS unit)
target_include_directories(unit_coordinates_batch PRIVATE ${PROJECT_SOURCE_DIR}/lib/core/src/coordinates)
