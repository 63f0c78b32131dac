// Colour maps shown on the result meshes (issue 7): the per-vertex or
// per-face quantity, computed by the colour-map filters, and the range
// presets that keep compared views on one scale.
#pragma once

#include <QString>

#include <array>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

class vtkPolyData;
class vtkLookupTable;

namespace cagex::ui {

enum class ColourMap {
  None,
  MeanCurvature,        // Meyer et al. 2003, signed
  GaussianCurvature,    // angle defect, signed
  AreaDistortion,       // log2 of the per-face area ratio to the rest mesh
  ConformalDistortion,  // ratio of the deformation gradient's singular values
  EdgeLengthChange,     // relative edge-length change to the rest mesh
  DetailLoss,           // | ||L x|| - ||delta(x0)|| | per vertex (paper Eq. 5)
  ErrorToReference,     // distance to the reference / its bounding-box diagonal
  FoldedFaces,          // faces turned over against the rest mesh (lib/core's folded_faces), 0/1 per face
};
constexpr int kColourMapCount = 9;
const char* colour_map_key(ColourMap map);    // "none", "mean-curvature", ...
const char* colour_map_title(ColourMap map);  // "Mean curvature", ...
// Signed measures (curvatures, log2 area ratio, edge-length change): the
// symmetric range preset is offered only for these.
bool colour_map_is_signed(ColourMap map);
ColourMap colour_map_from_key(const QString& key);  // None when unknown

enum class RangePreset { Auto, Symmetric, Percentile, Fixed };
const char* range_preset_key(RangePreset preset);  // "auto", "symmetric", "percentile", "fixed"
RangePreset range_preset_from_key(const QString& key);

struct Colouring {
  vtkSmartPointer<vtkPolyData> mesh;  // a shallow copy of the input with the array active
  bool on_cells = false;
  std::string array;
  std::vector<double> values;  // the array's values, for ranges and summaries
  bool diverging = false;      // signed quantity: a diverging colour table
  bool has_suggested = false;  // the filter's suggested display range
  std::array<double, 2> suggested{{0, 1}};
  std::string colormap;        // lib/vtk's colour-map name ("cool_warm", "viridis", ...)
  QString unavailable;         // non-empty: why the map cannot be shown
};

// mesh: the shown mesh; rest: the mesh it deforms from (same vertex order,
// for distortion maps); reference: the answer (same vertex order, may be null).
Colouring colour_mesh(ColourMap map, vtkPolyData* mesh, vtkPolyData* rest, vtkPolyData* reference);

// One range for every compared view: auto = the union of the filters'
// suggested ranges (robust: percentile or symmetric quantile), else [min, max]; symmetric =
// [-m, m] with m the largest magnitude; percentile = the 2nd and 98th
// percentiles; fixed = the given range.
std::array<double, 2> shared_range(RangePreset preset, const std::vector<const Colouring*>& maps,
                                   std::array<double, 2> fixed);

// Diverging (blue-white-red) for signed maps, sequential otherwise; lib/vtk's
// table for colormap when it is built and the name is given.
vtkSmartPointer<vtkLookupTable> make_lookup_table(bool diverging, std::array<double, 2> range,
                                                  const std::string& colormap = {});

}  // namespace cagex::ui
