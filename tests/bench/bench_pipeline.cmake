cagex_add_benchmark(bench_pipeline SOURCES bench_pipeline.cpp LIBS cagex_pipeline)
# The whole run of issue 5 (transfer + detail optimisation + geodesic frames).
target_link_libraries(bench_pipeline PRIVATE cagex_shape)
target_compile_definitions(bench_pipeline PRIVATE CAGEX_BENCH_WHOLE_RUN)
# Not a Google Benchmark: the quality sweep behind BENCHMARKS.md's transfer table.
cagex_add_benchmark(transfer_quality_sweep SOURCES transfer_quality_sweep.cpp LIBS cagex_pipeline)
