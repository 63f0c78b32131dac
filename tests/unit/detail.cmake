# Unit tests of cagex_shape (Laplacians, detail optimisation, interpolation).
cagex_add_test(NAME unit_laplacian SOURCES laplacian_test.cpp LIBS cagex_shape LABELS unit)
cagex_add_test(NAME unit_detail_optimization SOURCES detail_optimization_test.cpp
  LIBS cagex_shape LABELS unit data)
cagex_add_test(NAME unit_interpolation SOURCES interpolation_test.cpp LIBS cagex_shape
  LABELS unit data)
