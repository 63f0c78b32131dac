// Off-screen rendering of meshes to PNG (needs an X display: VTK 9.1 on
// Debian has no EGL/OSMesa path; scripts/with-display.sh provides one).
// A figure is a row of panels; every panel shows the same camera, fit to the
// principal axes of everything shown, so models side by side compare.
#pragma once

#include <vtkCamera.h>
#include <vtkSmartPointer.h>

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cagex/quality/quality.h"
#include "cagex/vtk/view_frame.h"
#include <vtkPolyData.h>

class vtkImageData;
class vtkRenderWindow;


namespace cagex::vtk {

struct RenderItem {
  RenderItem() = default;
  RenderItem(vtkSmartPointer<vtkPolyData> m, std::string array = {})
      : mesh(std::move(m)), scalars(std::move(array)) {}
  vtkSmartPointer<vtkPolyData> mesh;
  // Colour by this point or cell array ("" = solid colour). Range and colour
  // map come from the field data written by attach_map (convert.h).
  std::string scalars;
  std::array<double, 3> color{0.87, 0.84, 0.76};
  double opacity = 1.0;
  bool wireframe = false;  // draw only the edges (e.g. a cage)
  bool edges = false;      // surface with its polygon edges on top
};

struct RenderPanel {
  std::vector<RenderItem> items;
  std::string title;  // drawn at the top of the panel
};

struct RenderOptions {
  int width = 800;   // per panel, pixels
  int height = 600;
  bool scalar_bar = true;  // one bar, for the first coloured item
  std::string title;       // figure title (on the first panel when non-empty)
  std::array<double, 3> background{1.0, 1.0, 1.0};
  // Camera turn away from the principal view (degrees): azimuth about the
  // up axis, elevation towards it, so the view is not flat-on.
  double azimuth = 30.0;
  double elevation = 15.0;
  // The camera's frame; empty: principal_view of the figure's first item.
  // One frame for several figures (the report) shows them all from one
  // direction.
  std::optional<ViewFrame> view;
  // Multiplies every font size (titles, scalar bar); for images shown
  // smaller than their pixel size (the report's 2x images).
  double font_scale = 1.0;
  // Camera zoom after fitting everything in (1: all of the bounding sphere).
  double zoom = 0.9;
  // Moves the scene up by this fraction of the picture's height (e.g. to
  // keep a mesh clear of the scalar bar at the bottom).
  double shift_up = 0.0;
};

ViewFrame principal_view(const Eigen::MatrixX3d& P);

// The camera of a figure: looking at frame.centre from frame.towards_viewer,
// frame.up up, turned by azimuth and elevation (degrees), 30 degree view
// angle. The caller fits it to its bounds (ResetCamera).
vtkSmartPointer<vtkCamera> make_camera(const ViewFrame& frame, double azimuth, double elevation);

// VTK 9.1 on Debian renders through X only (no offscreen path): throws
// Error(Unavailable), one line saying how to get a display, when no X display
// can be opened (VTK itself would abort the process).
void require_display();

// Renders the panels side by side (width * panels by height pixels) and
// returns the RGB image. Throws Error(InvalidArgument) for no panels or an
// empty mesh, Error(Unavailable) without an X display.
vtkSmartPointer<vtkImageData> render_panels(const std::vector<RenderPanel>& panels,
                                            const RenderOptions& options = {});

// Renders window and returns a copy of its back buffer as RGB (what
// render_panels, the report's charts and the study's figures save).
vtkSmartPointer<vtkImageData> capture_window(vtkRenderWindow* window);

// Writes image as PNG (atomically: temporary file, then rename); throws
// Error(IoError) when it cannot.
void write_png(vtkImageData* image, const std::filesystem::path& path);

// render_panels + write_png.
void render_to_png(const std::vector<RenderPanel>& panels, const RenderOptions& options,
                   const std::filesystem::path& path);

}  // namespace cagex::vtk
