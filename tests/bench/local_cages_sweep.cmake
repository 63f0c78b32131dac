# Local cages against the global cage (BENCHMARKS.md "Local cages (issue 15)").
cagex_add_benchmark(local_cages_sweep SOURCES local_cages_sweep.cpp LIBS cagex_pipeline)
