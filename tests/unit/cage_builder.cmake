# Cage construction and the cage fit / transfer need the coordinates library
# (check_cage, compute_coordinates).
cagex_add_test(NAME unit_cage_builder SOURCES cage_builder_test.cpp LIBS cagex_pipeline LABELS unit TIMEOUT 120)
cagex_add_test(NAME unit_cage_fit SOURCES cage_fit_test.cpp LIBS cagex_pipeline LABELS unit TIMEOUT 120)
