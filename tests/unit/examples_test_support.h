// Shared by the example-generator tests: the generated set (made once per
// test program) and a self-intersection check (CGAL, in its own .cpp).
#pragma once

#include "cagex/examples.h"
#include "cagex/mesh/mesh.h"

namespace cagex::examples::test {

// generate_examples(0), computed on first use.
const ExampleSet& bundled_set();

// True when two non-adjacent triangles of the (triangulated) mesh intersect.
bool self_intersects(const SurfaceMesh& mesh);

}  // namespace cagex::examples::test
