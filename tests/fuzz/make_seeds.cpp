// Writes the seed corpora of the fuzz harnesses, made by the project's own
// code: the bundled example's meshes (themselves made by lib/examples) in
// every format the writers have (ASCII and binary), a small quad mesh with a
// hole, VTP files in VTK's data modes, project files and cage files.
// Usage: make_seeds EXAMPLES_DIR OUT_DIR  (OUT_DIR/<format>/...)
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataWriter.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

#include "cagex/cage/cage_builder.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/mesh/shapes.h"
#include "cagex/pipeline/project.h"
#include "cagex/vtk/convert.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_seeds EXAMPLES_DIR OUT_DIR\n");
    return 2;
  }
  const fs::path examples = argv[1], out = argv[2];
  for (const char* f : {"obj", "off", "ply", "stl", "om", "vtp", "project", "cage"}) fs::create_directories(out / f);

  // Small meshes keep the fuzzer fast: a sphere, a quad grid with a hole, and
  // the example's smallest part (its cage-sized icosphere).
  const cagex::SurfaceMesh sphere = cagex::SurfaceMesh::from_triangles(cagex::icosphere(1).V, cagex::icosphere(1).F);
  cagex::SurfaceMesh grid;
  grid.V.resize(16, 3);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) grid.V.row(4 * j + i) << i, j, 0.1 * i * j;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      if (i != 1 || j != 1) grid.add_face({4 * j + i, 4 * j + i + 1, 4 * j + i + 5, 4 * j + i + 4});
  const cagex::SurfaceMesh example = cagex::read_mesh(examples / "quadruped-rest.obj");
  int n = 0;
  for (const cagex::SurfaceMesh* m : std::initializer_list<const cagex::SurfaceMesh*>{&sphere, &grid, &example}) {
    const std::string base = "seed" + std::to_string(n++);
    for (const char* ext : {"obj", "off", "om"}) cagex::write_mesh(out / ext / (base + "." + ext), *m);
    for (bool binary : {false, true}) {
      const std::string tag = binary ? "-binary" : "-ascii";
      cagex::write_mesh(out / "ply" / (base + tag + ".ply"), *m, {binary});
      if (m != &grid) cagex::write_mesh(out / "stl" / (base + tag + ".stl"), *m, {binary});  // STL: triangles
    }
    if (m != &example) cagex::write_mesh(out / "cage" / (base + ".obj"), *m);
    for (int mode : {0, 1, 2}) {  // ascii, binary (base64 inline), appended
      vtkNew<vtkXMLPolyDataWriter> writer;
      const vtkSmartPointer<vtkPolyData> polydata = cagex::vtk::to_polydata(*m);
      writer->SetInputData(polydata);
      writer->SetDataMode(mode);
      writer->SetFileName((out / "vtp" / (base + "-mode" + std::to_string(mode) + ".vtp")).c_str());
      if (mode == 1) writer->SetCompressorTypeToZLib();
      else writer->SetCompressorTypeToNone();
      writer->Write();
    }
  }
  // Projects: the defaults, and every parameter set away from its default.
  cagex::PipelineParams params;
  params.s0 = examples / "quadruped-rest.obj";
  params.s1 = examples / "quadruped-gallop.obj";
  params.t0 = {examples / "longneck-rest.obj"};
  cagex::write_project(out / "project" / "default.json", params);
  params.coords = cagex::CoordinateKind::Green;
  params.cage.kind = cagex::CageKind::Sphere42;
  params.interpolation.frames = 7;
  params.detail.omega = 0.5;
  params.align.mode = cagex::AlignMode::Pca;
  cagex::write_project(out / "project" / "changed.json", params);
  std::printf("seeds written into %s\n", out.c_str());
  return 0;
}
