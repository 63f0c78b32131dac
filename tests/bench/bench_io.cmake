# Mesh loading (issue 2): read the 42k-vertex elephant OBJ; write + read it as
# binary PLY. Results in BENCHMARKS.md, "Mesh loading".
cagex_add_benchmark(bench_io SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_io.cpp LIBS cagex_mesh)
