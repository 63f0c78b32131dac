# Not a Google Benchmark: the leave-one-pose-out choice of the refinement's
# defaults and the per-pose table behind BENCHMARKS.md's "Refinement".
cagex_add_benchmark(refinement_sweep SOURCES refinement_sweep.cpp LIBS cagex_pipeline)
cagex_add_benchmark(bench_refinement SOURCES bench_refinement.cpp LIBS cagex_pipeline)
# Local cages against the global cage (BENCHMARKS.md "Local cages (issue 15)").
cagex_add_benchmark(local_cages_sweep SOURCES local_cages_sweep.cpp LIBS cagex_pipeline)
