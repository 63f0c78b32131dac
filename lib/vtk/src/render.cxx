#include "cagex/vtk/render.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "cagex/mesh/error.h"
#include "cagex/vtk/colormap.h"
#include "cagex/vtk/convert.h"

namespace cagex::vtk {

vtkSmartPointer<vtkCamera> make_camera(const ViewFrame& frame, double azimuth, double elevation) {
  auto camera = vtkSmartPointer<vtkCamera>::New();
  const Eigen::Vector3d pos = frame.centre + frame.towards_viewer;
  camera->SetFocalPoint(frame.centre.data());
  camera->SetPosition(pos.data());
  camera->SetViewUp(frame.up.data());
  camera->Azimuth(azimuth);
  camera->Elevation(elevation);
  camera->OrthogonalizeViewUp();
  camera->SetViewAngle(30.0);
  return camera;
}

ViewFrame principal_view(const Eigen::MatrixX3d& P) {
  ViewFrame f;
  if (P.rows() == 0) return f;
  f.centre = P.colwise().mean().transpose();
  const Eigen::MatrixX3d C = P.rowwise() - f.centre.transpose();
  const Eigen::Matrix3d cov = C.transpose() * C / static_cast<double>(P.rows());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // ascending eigenvalues
  // View along the world axis nearest the thinnest principal direction (a
  // creature is seen from its side), with world y up (world z when looking
  // along y): models made y-up or z-up are then seen upright, and nearly
  // symmetric shapes get a stable view. A small azimuth and elevation give a
  // three-quarter view that shows depth.
  int view_axis = 0;
  const Eigen::Vector3d thin = eig.eigenvectors().col(0);
  for (int k = 1; k < 3; ++k)
    if (std::abs(thin[k]) > std::abs(thin[view_axis])) view_axis = k;
  const Eigen::Vector3d up = Eigen::Vector3d::Unit(view_axis == 1 ? 2 : 1);
  Eigen::Vector3d towards = Eigen::Vector3d::Unit(view_axis);
  if (view_axis == 0) towards = -towards;  // keep a right-handed (right, up, towards) frame
  if (up.cross(towards).norm() < 0.5) towards = Eigen::Vector3d::UnitZ();
  const double azimuth = 15.0 * M_PI / 180.0, elevation = 15.0 * M_PI / 180.0;
  towards = Eigen::AngleAxisd(azimuth, up) * towards;
  const Eigen::Vector3d right = up.cross(towards).normalized();
  towards = Eigen::AngleAxisd(-elevation, right) * towards;
  f.towards_viewer = towards.normalized();
  f.up = towards.cross(right).normalized();
  return f;
}

namespace {

// Frame the models alone when everything shown is this many times larger.
constexpr double kCageFramingRatio = 3.0;

void add_text(vtkRenderer* r, const std::string& text, int size, double x, double y, int justify) {
  if (text.empty()) return;
  auto t = vtkSmartPointer<vtkTextActor>::New();
  t->SetInput(text.c_str());
  t->GetTextProperty()->SetFontSize(size);
  t->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
  t->GetTextProperty()->SetJustification(justify);
  t->GetTextProperty()->SetVerticalJustificationToTop();
  t->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  t->GetPositionCoordinate()->SetValue(x, y);
  r->AddViewProp(t);
}

}  // namespace

vtkSmartPointer<vtkImageData> render_panels(const std::vector<RenderPanel>& panels,
                                            const RenderOptions& options) {
  require_display();
  if (panels.empty()) throw Error(ErrorKind::InvalidArgument, "render: no panels");
  // All points of all panels: one camera for the whole figure.
  std::vector<Eigen::MatrixX3d> all;
  Eigen::Index total = 0;
  double bounds[6] = {1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
  double surfaces[6] = {1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
  auto grow = [](double* into, const double* b) {
    for (int k = 0; k < 3; ++k) {
      into[2 * k] = std::min(into[2 * k], b[2 * k]);
      into[2 * k + 1] = std::max(into[2 * k + 1], b[2 * k + 1]);
    }
  };
  auto diagonal = [](const double* b) {
    return b[0] > b[1] ? 0.0 : std::hypot(b[1] - b[0], b[3] - b[2], b[5] - b[4]);
  };
  for (const RenderPanel& p : panels)
    for (const RenderItem& it : p.items) {
      if (!it.mesh || it.mesh->GetNumberOfPoints() == 0)
        throw Error(ErrorKind::InvalidArgument, "render: panel '" + p.title + "' has an empty mesh");
      all.push_back(points_of(it.mesh));
      total += all.back().rows();
      double b[6];
      it.mesh->GetBounds(b);
      grow(bounds, b);
      if (!it.wireframe) grow(surfaces, b);
    }
  // A cage far larger than the models (a fit that blew up throws cage
  // vertices many diagonals away) would shrink the models to a dot: frame
  // the models then, show the cage clipped, and say so.
  double frame_bounds[6];
  std::copy(bounds, bounds + 6, frame_bounds);
  double cage_ratio = 0.0;
  if (diagonal(surfaces) > 0.0 && diagonal(bounds) > kCageFramingRatio * diagonal(surfaces)) {
    cage_ratio = diagonal(bounds) / diagonal(surfaces);
    std::copy(surfaces, surfaces + 6, frame_bounds);
  }
  // The principal frame of the first item of the first panel (the model the
  // figure is about); the bounds cover everything.
  const ViewFrame frame = options.view ? *options.view : principal_view(all.front());
  (void)total;

  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(options.width * static_cast<int>(panels.size()), options.height);
  auto camera = make_camera(frame, options.azimuth, options.elevation);

  auto font = [&](int size) { return static_cast<int>(std::lround(size * options.font_scale)); };
  bool bar_done = false;
  const double n = static_cast<double>(panels.size());
  std::vector<vtkSmartPointer<vtkRenderer>> renderers;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    auto r = vtkSmartPointer<vtkRenderer>::New();
    r->SetViewport(i / n, 0.0, (i + 1) / n, 1.0);
    r->SetBackground(options.background[0], options.background[1], options.background[2]);
    r->SetActiveCamera(camera);
    r->TwoSidedLightingOn();
    for (const RenderItem& it : panels[i].items) {
      auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
      if (it.wireframe) {
        mapper->SetInputData(it.mesh);
      } else {
        // Smooth shading: point normals, without splitting sharp edges (the
        // vertex order, and so point arrays, stay as they are).
        auto normals = vtkSmartPointer<vtkPolyDataNormals>::New();
        normals->SetInputData(it.mesh);
        normals->SplittingOff();
        normals->ConsistencyOff();
        normals->ComputePointNormalsOn();
        normals->ComputeCellNormalsOff();
        normals->Update();
        mapper->SetInputData(normals->GetOutput());
      }
      auto actor = vtkSmartPointer<vtkActor>::New();
      actor->SetMapper(mapper);
      vtkProperty* prop = actor->GetProperty();
      prop->SetInterpolationToPhong();
      prop->SetOpacity(it.opacity);
      prop->SetSpecular(0.15);
      prop->SetSpecularPower(20.0);
      ScalarRange range;
      std::string cmap, title;
      if (!it.scalars.empty() && map_metadata(it.mesh, it.scalars, &range, &cmap, &title)) {
        auto lut = make_lookup_table(cmap, range.min, range.max);
        const bool on_points = it.mesh->GetPointData()->GetArray(it.scalars.c_str()) != nullptr;
        if (on_points) mapper->SetScalarModeToUsePointFieldData();
        else mapper->SetScalarModeToUseCellFieldData();
        mapper->SelectColorArray(it.scalars.c_str());
        mapper->SetLookupTable(lut);
        mapper->SetScalarRange(range.min, range.max);
        mapper->UseLookupTableScalarRangeOn();
        mapper->ScalarVisibilityOn();
        mapper->InterpolateScalarsBeforeMappingOn();
        if (options.scalar_bar && !bar_done) {
          auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
          bar->SetLookupTable(lut);
          bar->SetTitle(title.c_str());
          bar->SetNumberOfLabels(cmap == "inverted" ? 2 : 5);
          bar->SetLabelFormat(std::max(std::abs(range.min), std::abs(range.max)) < 0.01 ? "%-#6.2e" : "%-#6.3g");
          bar->SetOrientationToHorizontal();
          bar->SetPosition(0.15, 0.02);
          bar->SetWidth(0.7);
          bar->SetHeight(0.14 * std::max(1.0, 0.6 * options.font_scale));
          bar->UnconstrainedFontSizeOn();
          for (vtkTextProperty* tp : {bar->GetTitleTextProperty(), bar->GetLabelTextProperty()}) {
            tp->SetColor(0.1, 0.1, 0.1);
            tp->ShadowOff();
            tp->BoldOff();
            tp->ItalicOff();
          }
          bar->GetTitleTextProperty()->SetFontSize(font(16));
          bar->GetLabelTextProperty()->SetFontSize(font(13));
          r->AddViewProp(bar);
          bar_done = true;
        }
      } else {
        mapper->ScalarVisibilityOff();
        prop->SetColor(it.color[0], it.color[1], it.color[2]);
      }
      if (it.wireframe) {
        prop->SetRepresentationToWireframe();
        prop->SetLineWidth(1.5);
        prop->LightingOff();
        prop->SetColor(it.color[0], it.color[1], it.color[2]);
      } else if (it.edges) {
        prop->EdgeVisibilityOn();
        prop->SetEdgeColor(0.15, 0.15, 0.15);
        prop->SetLineWidth(1.0);
      }
      r->AddActor(actor);
    }
    // Below the figure's title (on the first panel), so that the two never
    // overlap; on every panel, so that the panel titles stay in one line.
    const double below = !options.title.empty() ? (font(20) + 10.0) / options.height : 0.0;
    add_text(r, panels[i].title, font(18), 0.5, 0.97 - below, VTK_TEXT_CENTERED);
    if (i == 0) add_text(r, options.title, font(20), 0.02, 0.97, VTK_TEXT_LEFT);
    if (cage_ratio > 0.0 && i == 0) {
      char note[96];
      std::snprintf(note, sizeof note, "the cage reaches %.0f times the models' size: clipped", cage_ratio);
      add_text(r, note, font(14), 0.02, 0.97 - below - (font(18) + 8.0) / options.height, VTK_TEXT_LEFT);
    }
    window->AddRenderer(r);
    renderers.push_back(r);
  }
  // Fit the shared camera to the union of all bounds, leaving room for the
  // title and the scalar bar.
  renderers.front()->ResetCamera(frame_bounds);
  camera->Zoom(options.zoom);
  if (options.shift_up != 0.0) camera->SetWindowCenter(0.0, -2.0 * options.shift_up);
  for (auto& r : renderers) r->ResetCameraClippingRange(bounds);
  vtkSmartPointer<vtkImageData> image = capture_window(window);
  window->Finalize();
  return image;
}

vtkSmartPointer<vtkImageData> capture_window(vtkRenderWindow* window) {
  window->Render();
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(grab->GetOutput());
  return image;
}

void write_png(vtkImageData* image, const std::filesystem::path& path) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  const std::filesystem::path tmp = path.string() + ".tmp.png";
  auto writer = vtkSmartPointer<vtkPNGWriter>::New();
  writer->SetInputData(image);
  writer->SetFileName(tmp.string().c_str());
  writer->Write();
  if (writer->GetErrorCode() != 0 || !std::filesystem::exists(tmp))
    throw Error(ErrorKind::IoError, path.string() + ": could not write the PNG");
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(ErrorKind::IoError, path.string() + ": " + ec.message());
}

void render_to_png(const std::vector<RenderPanel>& panels, const RenderOptions& options,
                   const std::filesystem::path& path) {
  write_png(render_panels(panels, options), path);
}

}  // namespace cagex::vtk
