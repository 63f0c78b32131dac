cagex_add_benchmark(bench_detail SOURCES bench_detail.cpp LIBS cagex_shape)
