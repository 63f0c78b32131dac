# The shape-preserving refinement (issue 15): its mathematics on procedural
# meshes, and its effect on a shared Sumner pair through the whole run.
cagex_add_test(NAME unit_refinement SOURCES refinement_test.cpp LIBS cagex_shape cagex_quality LABELS unit)
cagex_add_test(NAME unit_refinement_pipeline SOURCES refinement_pipeline_test.cpp LIBS cagex_pipeline
               LABELS unit data TIMEOUT 300)
