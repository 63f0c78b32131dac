# Not a Google Benchmark: the leave-one-pose-out choice of the refinement's
# defaults and the per-pose table behind BENCHMARKS.md's "Refinement".
cagex_add_benchmark(refinement_sweep SOURCES refinement_sweep.cpp LIBS cagex_pipeline)
cagex_add_benchmark(bench_refinement SOURCES bench_refinement.cpp LIBS cagex_pipeline)
