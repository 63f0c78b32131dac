// The quantities come from lib/vtk's colour-map filters (vtkCurvatureFilter,
// vtkDistortionFilter, vtkReferenceErrorFilter) and lib/core's detail_loss,
// so the GUI shows the numbers of the command line and the report.
#include "cagex/ui/colour_maps.h"

#include <algorithm>
#include <cmath>

#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include "cagex/shape/detail_optimization.h"
#include "cagex/quality/quality.h"
#include "cagex/vtk/colormap.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/vtkCurvatureFilter.h"
#include "cagex/vtk/vtkDistortionFilter.h"
#include "cagex/vtk/vtkReferenceErrorFilter.h"

namespace cagex::ui {

const char* colour_map_key(ColourMap map) {
  static const char* keys[] = {"none", "mean-curvature", "gaussian-curvature", "area-distortion",
                               "conformal-distortion", "edge-length-change", "detail-loss",
                               "error-to-reference", "folded-faces"};
  return keys[int(map)];
}
const char* colour_map_title(ColourMap map) {
  static const char* titles[] = {"None", "Mean curvature", "Gaussian curvature",
                                 "Area distortion (log2)", "Conformal distortion",
                                 "Edge-length change", "Detail loss", "Error to reference",
                                 "Folded faces"};
  return titles[int(map)];
}
bool colour_map_is_signed(ColourMap map) {
  return map == ColourMap::MeanCurvature || map == ColourMap::GaussianCurvature ||
         map == ColourMap::AreaDistortion || map == ColourMap::EdgeLengthChange;
}
ColourMap colour_map_from_key(const QString& key) {
  for (int i = 0; i < kColourMapCount; ++i)
    if (key == colour_map_key(ColourMap(i))) return ColourMap(i);
  return ColourMap::None;
}
const char* range_preset_key(RangePreset preset) {
  static const char* keys[] = {"auto", "symmetric", "percentile", "fixed"};
  return keys[int(preset)];
}
RangePreset range_preset_from_key(const QString& key) {
  for (int i = 0; i < 4; ++i)
    if (key == range_preset_key(RangePreset(i))) return RangePreset(i);
  return RangePreset::Auto;
}

namespace {

std::vector<double> values_of(vtkDataArray* a) {
  std::vector<double> v(a ? a->GetNumberOfTuples() : 0);
  for (size_t i = 0; i < v.size(); ++i) v[i] = a->GetComponent(vtkIdType(i), 0);
  return v;
}

}  // namespace

namespace {
// The named array of a colour-map filter's output, with lib/vtk's metadata.
Colouring from_filter_output(vtkPolyData* out, const std::string& name) {
  Colouring c;
  c.mesh = vtkSmartPointer<vtkPolyData>::New();
  c.mesh->ShallowCopy(out);
  vtkDataArray* points = out->GetPointData()->GetArray(name.c_str());
  vtkDataArray* cells = out->GetCellData()->GetArray(name.c_str());
  if (!points && !cells) {
    c.unavailable = QString::fromStdString(name + ": not computed (see the log)");
    c.mesh = nullptr;
    return c;
  }
  c.array = name;
  c.on_cells = !points;
  c.values = values_of(points ? points : cells);
  // Only this array is active, so the mapper colours by it.
  c.mesh->GetPointData()->SetActiveScalars(points ? name.c_str() : nullptr);
  c.mesh->GetCellData()->SetActiveScalars(points ? nullptr : name.c_str());
  cagex::ScalarRange range;
  if (cagex::vtk::map_metadata(out, name, &range, &c.colormap)) {
    c.diverging = c.colormap == "cool_warm";
    c.has_suggested = range.max > range.min;
    c.suggested = {range.min, range.max};
  }
  return c;
}
}  // namespace

Colouring colour_mesh(ColourMap map, vtkPolyData* mesh, vtkPolyData* rest, vtkPolyData* reference) {
  Colouring c;
  if (!mesh) {
    c.unavailable = "no mesh";
    return c;
  }
  try {
    switch (map) {
      case ColourMap::None:
        c.mesh = mesh;
        return c;
      case ColourMap::MeanCurvature:
      case ColourMap::GaussianCurvature: {
        vtkNew<vtkCurvatureFilter> f;
        f->SetInputData(mesh);
        f->SetCurvatureType(map == ColourMap::MeanCurvature ? vtkCurvatureFilter::MEAN : vtkCurvatureFilter::GAUSSIAN);
        f->Update();
        return from_filter_output(f->GetOutput(), map == ColourMap::MeanCurvature ? "mean_curvature"
                                                                                  : "gaussian_curvature");
      }
      case ColourMap::AreaDistortion:
      case ColourMap::ConformalDistortion:
      case ColourMap::EdgeLengthChange:
      case ColourMap::FoldedFaces: {
        if (!rest || rest->GetNumberOfPoints() != mesh->GetNumberOfPoints()) {
          c.unavailable = "needs the rest mesh T0 (same vertices)";
          return c;
        }
        vtkNew<vtkDistortionFilter> f;
        f->SetInputData(mesh);
        f->SetRestData(rest);
        f->Update();
        // Folded faces: the filter's "inverted" cells, lib/core's folded_faces
        // (the count the run reports for T1 and T_op).
        return from_filter_output(f->GetOutput(), map == ColourMap::AreaDistortion ? "area_log2_ratio"
                                                  : map == ColourMap::ConformalDistortion ? "conformal_distortion"
                                                  : map == ColourMap::FoldedFaces         ? "inverted"
                                                                                          : "edge_length_change");
      }
      case ColourMap::ErrorToReference: {
        if (!reference || reference->GetNumberOfPoints() != mesh->GetNumberOfPoints()) {
          c.unavailable = reference ? "the reference has another vertex count" : "no reference mesh loaded";
          return c;
        }
        vtkNew<vtkReferenceErrorFilter> f;
        f->SetInputData(mesh);
        f->SetReferenceData(reference);
        f->Update();
        return from_filter_output(f->GetOutput(), "reference_error");
      }
      case ColourMap::DetailLoss: {
        if (!rest || rest->GetNumberOfPoints() != mesh->GetNumberOfPoints()) {
          c.unavailable = "needs the rest mesh T0 (same vertices)";
          return c;
        }
        // | ||L x|| - ||delta(x0)|| | per vertex (paper Eq. 5), lib/core's.
        const SurfaceMesh t0 = cagex::vtk::from_polydata(rest, "T0");
        const QualityMap m = magnitude_map("detail_loss", "Detail loss",
                                           detail_loss(t0, cagex::vtk::points_of(mesh)));
        auto out = vtkSmartPointer<vtkPolyData>::New();
        out->ShallowCopy(mesh);
        cagex::vtk::attach_map(out, m);
        return from_filter_output(out, "detail_loss");
      }
    }
  } catch (const std::exception& e) {
    c.unavailable = QString::fromLocal8Bit(e.what());
  }
  return c;
}


std::array<double, 2> shared_range(RangePreset preset, const std::vector<const Colouring*>& maps,
                                   std::array<double, 2> fixed) {
  if (preset == RangePreset::Fixed) return fixed;
  if (preset == RangePreset::Auto && !maps.empty() &&
      std::all_of(maps.begin(), maps.end(), [](const Colouring* c) { return c && c->has_suggested; })) {
    std::array<double, 2> r = maps[0]->suggested;
    for (const Colouring* c : maps) r = {std::min(r[0], c->suggested[0]), std::max(r[1], c->suggested[1])};
    return r;
  }
  std::vector<double> all;
  for (const Colouring* c : maps)
    if (c) all.insert(all.end(), c->values.begin(), c->values.end());
  all.erase(std::remove_if(all.begin(), all.end(), [](double v) { return !std::isfinite(v); }), all.end());
  if (all.empty()) return {0.0, 1.0};
  std::array<double, 2> r;
  if (preset == RangePreset::Percentile) {
    const cagex::ScalarRange p =
        cagex::percentile_range(Eigen::Map<const Eigen::VectorXd>(all.data(), Eigen::Index(all.size())), 0.02, 0.98);
    r = {p.min, p.max};
  } else {
    auto [lo, hi] = std::minmax_element(all.begin(), all.end());
    r = {*lo, *hi};
  }
  if (preset == RangePreset::Symmetric) {
    const double m = std::max(std::abs(r[0]), std::abs(r[1]));
    r = {-m, m};
  }
  if (r[1] <= r[0]) r = {r[0] - 0.5, r[0] + 0.5};
  return r;
}

vtkSmartPointer<vtkLookupTable> make_lookup_table(bool diverging, std::array<double, 2> range,
                                                  const std::string& colormap) {
  // lib/vtk's tables (the same colours as cagex render and the report).
  return cagex::vtk::make_lookup_table(colormap.empty() ? (diverging ? "cool_warm" : "viridis") : colormap, range[0],
                                       range[1]);
}

}  // namespace cagex::ui
