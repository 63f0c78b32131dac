# Tests of the example-creature generator (lib/examples) and of the bundled
# files in resources/examples.
cagex_add_test(NAME unit_examples
  SOURCES examples_test.cpp examples_self_intersection.cpp
  LIBS cagex_examples CGAL::CGAL
  LABELS unit TIMEOUT 120)
# Issue 15: the default pipeline keeps the example's legs' thickness.
cagex_add_test(NAME unit_example_legs SOURCES example_legs_test.cpp LIBS cagex_pipeline cagex_examples
               LABELS unit TIMEOUT 120)
