cagex_add_test(NAME unit_alignment SOURCES alignment_test.cpp LIBS cagex_pipeline LABELS unit TIMEOUT 60)
