if(TARGET cagex_coords)
  cagex_add_benchmark(bench_pipeline SOURCES bench_pipeline.cpp LIBS cagex_pipeline)
endif()
