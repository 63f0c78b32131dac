// Renders one named case (procedural meshes, the project's own renderer) and
// compares it with its baseline PNG through vtkTesting.
//   render_driver CASE BASELINE.png OUTPUT.png THRESHOLD WIDTH HEIGHT
// Exit 0 when the images match within THRESHOLD; 1 otherwise. A missing
// baseline is written from the render (exit 1: look at it, then commit it).
#include <vtkNew.h>
#include <vtkTesting.h>

#include <filesystem>
#include <iostream>
#include <string>

#include "cagex/quality/distortion.h"
#include "cagex/quality/quality.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/render.h"
#include "test_meshes.h"

namespace {

namespace cv = cagex::vtk;
using cagex::SurfaceMesh;

vtkSmartPointer<vtkPolyData> with_maps(const SurfaceMesh& m, const std::vector<cagex::QualityMap>& maps) {
  auto pd = cv::to_polydata(m);
  for (const auto& q : maps) cv::attach_map(pd, q);
  return pd;
}

SurfaceMesh box_cage(const SurfaceMesh& m, double margin) {
  const Eigen::Vector3d lo = m.V.colwise().minCoeff().transpose(), hi = m.V.colwise().maxCoeff().transpose();
  const Eigen::Vector3d c = (lo + hi) / 2, h = (hi - lo) / 2 * (1 + margin);
  SurfaceMesh b;
  b.V.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    b.V.row(i) << c.x() + (i & 1 ? h.x() : -h.x()), c.y() + (i & 2 ? h.y() : -h.y()), c.z() + (i & 4 ? h.z() : -h.z());
  for (auto f : {std::vector<int>{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}})
    b.add_face(f);
  return b;
}

bool make_case(const std::string& name, std::vector<cv::RenderPanel>* panels, cv::RenderOptions* options) {
  if (name == "mean_curvature") {
    const SurfaceMesh m = cagex::test::bumpy_ellipsoid(4);
    panels->push_back({{{with_maps(m, cagex::curvature_maps(m)), "mean_curvature"}}, ""});
    options->title = "Mean curvature";
    return true;
  }
  if (name == "quad_torus_edges") {
    const SurfaceMesh m = cagex::test::quad_torus(36, 16, 2.0, 0.6);
    cv::RenderItem item{with_maps(m, cagex::curvature_maps(m)), "gaussian_curvature"};
    item.edges = true;
    panels->push_back({{item}, "quads, Gaussian curvature"});
    return true;
  }
  if (name == "distortion_side_by_side") {
    const SurfaceMesh rest = cagex::test::bumpy_ellipsoid(3);
    const SurfaceMesh deformed = cagex::test::bent(rest, 3.0);
    cv::RenderItem cage{cv::to_polydata(box_cage(rest, 0.1))};
    cage.wireframe = true;
    cage.color = {0.1, 0.3, 0.8};
    panels->push_back({{{cv::to_polydata(rest)}, cage}, "rest, with cage"});
    panels->push_back({{{with_maps(deformed, cagex::distortion_maps(rest, deformed)), "area_log2_ratio"}},
                       "bent: area change"});
    return true;
  }
  if (name == "blown_up_cage") {
    // A fit that blew up: one cage vertex 150 cage diagonals away. The
    // models are framed, the cage is clipped, a line says so.
    const SurfaceMesh m = cagex::test::bumpy_ellipsoid(3);
    SurfaceMesh cage_mesh = box_cage(m, 0.1);
    const double d = (cage_mesh.V.colwise().maxCoeff() - cage_mesh.V.colwise().minCoeff()).norm();
    cage_mesh.V(7, 0) += 150.0 * d;
    cv::RenderItem cage{cv::to_polydata(cage_mesh)};
    cage.wireframe = true;
    cage.color = {0.8, 0.2, 0.1};
    panels->push_back({{{cv::to_polydata(m)}, cage}, "T1 with the deformed cage"});
    return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 7) {
    std::cerr << "usage: render_driver CASE BASELINE.png OUTPUT.png THRESHOLD WIDTH HEIGHT\n";
    return 2;
  }
  const std::string name = argv[1];
  const std::filesystem::path baseline = argv[2], output = argv[3];
  const double threshold = std::stod(argv[4]);
  std::vector<cv::RenderPanel> panels;
  cv::RenderOptions options;
  options.width = std::stoi(argv[5]);
  options.height = std::stoi(argv[6]);
  if (!make_case(name, &panels, &options)) {
    std::cerr << "render_driver: unknown case '" << name << "'\n";
    return 2;
  }
  try {
    cv::render_to_png(panels, options, output);
  } catch (const std::exception& e) {
    std::cerr << "render_driver: " << name << ": " << e.what() << "\n";
    return 1;
  }
  if (!std::filesystem::exists(baseline)) {
    std::filesystem::create_directories(baseline.parent_path());
    std::filesystem::copy_file(output, baseline);
    std::cerr << "render_driver: no baseline for '" << name << "': wrote " << baseline
              << " from this render; look at it and commit it. FAILED\n";
    return 1;
  }
  vtkNew<vtkTesting> testing;
  testing->AddArgument("-V");
  testing->AddArgument(baseline.string().c_str());
  testing->AddArgument("-T");
  testing->AddArgument(output.parent_path().string().c_str());
  const int result = testing->RegressionTest(output.string(), threshold, std::cout);
  std::cout << "render_driver: " << name << ": " << (result == vtkTesting::PASSED ? "passed" : "FAILED")
            << " (threshold " << threshold << ")\n";
  return result == vtkTesting::PASSED ? 0 : 1;
}
