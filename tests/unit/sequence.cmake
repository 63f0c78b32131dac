# Whole source sequences and their exports (issue 14).
cagex_add_test(NAME unit_sequence SOURCES sequence_test.cpp LIBS cagex_pipeline LABELS unit)
# The refinement of every frame (issue 15) on the shared horse gallop -> camel.
cagex_add_test(NAME unit_sequence_refinement SOURCES sequence_refinement_test.cpp LIBS cagex_pipeline
               LABELS unit data TIMEOUT 300)
cagex_add_test(NAME unit_animation_export SOURCES animation_export_test.cpp LIBS cagex_export cagex_pipeline
               LABELS unit)
