cagex_add_test(NAME unit_quality SOURCES quality_test.cpp LIBS cagex_quality LABELS unit)
