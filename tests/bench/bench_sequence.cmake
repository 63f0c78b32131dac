# Whole-sequence transfer (issue 14): frames per second and temporal coherence.
cagex_add_benchmark(bench_sequence SOURCES bench_sequence.cpp LIBS cagex_pipeline)
