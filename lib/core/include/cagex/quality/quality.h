// Quality measures as colour maps: the values, where they live (vertex or
// face), a suggested display range and a colour-map name suited to them.
// The VTK colour-map filters, the GUI and the report all use these, so they
// show the same numbers.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cagex/mesh/mesh.h"

namespace cagex {

// Colour-map names understood by lib/vtk (cagex::vtk::make_lookup_table):
//   "cool_warm" diverging, blue-white-red (Moreland 2009): signed values
//   "viridis"   sequential: magnitudes (errors, distortion >= 1)
//   "inverted"  two colours: 0 = fine (light grey), 1 = inverted (red)
enum class RangeKind { Symmetric, Percentile };

struct ScalarRange {
  double min = 0.0;
  double max = 1.0;
};

// [-m, m] with m the given quantile of |values| (e.g. 0.98); robust to a few
// spikes. Non-finite values are ignored. m = 1 when all values are 0.
ScalarRange symmetric_range(const Eigen::VectorXd& values, double quantile = 0.98);
// [q_lo, q_hi] quantiles of the finite values (q in [0, 1]); widened to a
// non-empty interval when all values are equal.
ScalarRange percentile_range(const Eigen::VectorXd& values, double lo = 0.02, double hi = 0.98);

// Summary of a measure's finite values (quantiles linear-interpolated, as
// percentile_range's): what the report's histograms and the window's
// Metrics dock print beside the pictures.
struct ValueStats {
  int count = 0;
  double mean = 0, median = 0, p95 = 0, max = 0, min = 0;
};
ValueStats value_stats(const Eigen::VectorXd& values);

// Counts of the finite values in `bins` equal bins over range; values beyond
// it are counted in the end bins.
std::vector<double> histogram_counts(const Eigen::VectorXd& values, ScalarRange range, int bins);

enum class Association { Vertex, Face };

struct QualityMap {
  std::string name;      // array name, e.g. "mean_curvature"
  std::string title;     // human title, e.g. "Mean curvature H (1/length)"
  Association association = Association::Vertex;
  Eigen::VectorXd values;  // #V or #F
  RangeKind range_kind = RangeKind::Symmetric;
  ScalarRange range;     // suggested display range
  std::string colormap;  // see above
};

// The maps of one mesh: "mean_curvature", "gaussian_curvature" (vertex,
// symmetric over the 0.9 quantile of |values|: thin parts such as ears
// would otherwise wash out the body; cool_warm).
std::vector<QualityMap> curvature_maps(const SurfaceMesh& mesh);

// The maps of a deformed mesh against its rest mesh:
//   "area_log2_ratio"      face,   symmetric,  cool_warm
//   "conformal_distortion" face,   percentile [1, q98], viridis
//   "edge_length_change"   vertex, symmetric,  cool_warm
//   "inverted"             face,   [0, 1],     inverted
std::vector<QualityMap> distortion_maps(const SurfaceMesh& rest, const SurfaceMesh& deformed);

// "reference_error" vertex, percentile [0, q98], viridis (see reference_error).
QualityMap reference_error_map(const Eigen::MatrixX3d& V, const Eigen::MatrixX3d& reference);

// A map from given per-vertex values (e.g. detail loss), magnitude style:
// percentile [0, q98], viridis.
QualityMap magnitude_map(const std::string& name, const std::string& title,
                         const Eigen::VectorXd& values);

}  // namespace cagex
