# Quality against known answers (issue 4's table): shared data when present.
cagex_add_test(NAME unit_pipeline_quality SOURCES pipeline_quality_test.cpp LIBS cagex_pipeline
               LABELS unit data TIMEOUT 300)
# The parameter table and the project file (issue 11).
cagex_add_test(NAME unit_parameters SOURCES parameters_test.cpp LIBS cagex_pipeline LABELS unit)
# The user's cage correction (the window's cage editing, issue 18).
cagex_add_test(NAME unit_cage_correction SOURCES cage_correction_test.cpp LIBS cagex_pipeline LABELS unit)
