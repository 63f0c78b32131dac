# Local cages (issue 15): a bent bar where they provably beat the global
# cage, their weights, the options.
cagex_add_test(NAME unit_local_cages SOURCES local_cages_test.cpp LIBS cagex_pipeline LABELS unit)
