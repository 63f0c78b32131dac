# Studies (issue 13): shared stages bit for bit, cache counts, ranking rule,
# cross-validation, bad axis values; on the bundled example.
cagex_add_test(NAME unit_study SOURCES study_test.cpp LIBS cagex_pipeline LABELS unit TIMEOUT 300)
