if(TARGET cagex_coords)
  cagex_add_benchmark(bench_pipeline SOURCES bench_pipeline.cpp LIBS cagex_pipeline)
endif()
if(TARGET cagex_pipeline)
  # Not a Google Benchmark: the quality sweep behind BENCHMARKS.md's transfer table.
  cagex_add_benchmark(transfer_quality_sweep SOURCES transfer_quality_sweep.cpp LIBS cagex_pipeline)
endif()
