// Reads S0, S1 and T0 (any format the core reads; .vtp through lib/vtk) and
// runs the whole pipeline with the default parameters (no frames); prints
// T1's vertex count and first vertex.
#include <cstdio>
#include <exception>

#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/vtk/formats.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: consumer S0 S1 T0\n");
    return 2;
  }
  try {
    cagex::vtk::register_formats();
    cagex::PipelineInputs inputs;
    inputs.s0 = cagex::read_mesh(argv[1]);
    inputs.s1 = cagex::read_mesh(argv[2]);
    inputs.t0 = {cagex::read_mesh(argv[3])};
    cagex::PipelineParams params;
    params.interpolation.frames = 0;
    const cagex::PipelineResult result = cagex::run_pipeline(inputs, params);
    const cagex::TargetResult& t = result.targets.front();
    std::printf("T1 %d vertices, first %.17g %.17g %.17g\n", t.T1.num_vertices(), t.T1.V(0, 0), t.T1.V(0, 1),
                t.T1.V(0, 2));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
