cagex_add_test(NAME unit_mesh_basics SOURCES mesh_basics_test.cpp LIBS cagex_mesh LABELS unit)
