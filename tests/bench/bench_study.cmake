# The 30-configuration study against 30 separate runs (issue 13).
cagex_add_benchmark(bench_study SOURCES bench_study.cpp LIBS cagex_pipeline)
