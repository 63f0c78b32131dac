cagex_add_test(NAME unit_memory SOURCES memory_test.cpp LIBS cagex_mesh LABELS unit)
