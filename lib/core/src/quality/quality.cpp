// Quality measures packaged as colour maps (values + range + colour-map name).
#include "cagex/quality/quality.h"

#include <algorithm>
#include <cmath>

#include "cagex/quality/curvature.h"
#include "cagex/quality/distortion.h"

namespace cagex {
namespace {

std::vector<double> finite_values(const Eigen::VectorXd& values, bool absolute) {
  std::vector<double> v;
  v.reserve(values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (std::isfinite(values[i])) v.push_back(absolute ? std::abs(values[i]) : values[i]);
  return v;
}

// Linear-interpolated quantile of sorted data (q in [0, 1]).
double quantile(std::vector<double>& v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(q, 0.0, 1.0) * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - i) * (v[j] - v[i]);
}

}  // namespace

ValueStats value_stats(const Eigen::VectorXd& values) {
  std::vector<double> v = finite_values(values, false);
  ValueStats s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / v.size();
  s.median = quantile(v, 0.5);  // sorts v
  s.p95 = quantile(v, 0.95);
  s.min = v.front();
  s.max = v.back();
  return s;
}

std::vector<double> histogram_counts(const Eigen::VectorXd& values, ScalarRange range, int bins) {
  std::vector<double> counts(static_cast<std::size_t>(std::max(bins, 1)), 0.0);
  const double width = (range.max - range.min) / counts.size();
  const int last = static_cast<int>(counts.size()) - 1;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) continue;
    const double at = width > 0 ? std::floor((values[i] - range.min) / width) : 0.0;
    counts[static_cast<std::size_t>(std::clamp(at, 0.0, double(last)))] += 1.0;
  }
  return counts;
}

ScalarRange symmetric_range(const Eigen::VectorXd& values, double q) {
  std::vector<double> v = finite_values(values, true);
  double m = v.empty() ? 0.0 : quantile(v, q);
  if (!(m > 0.0)) m = v.empty() ? 1.0 : *std::max_element(v.begin(), v.end());
  if (!(m > 0.0)) m = 1.0;
  return {-m, m};
}

ScalarRange percentile_range(const Eigen::VectorXd& values, double lo, double hi) {
  std::vector<double> v = finite_values(values, false);
  if (v.empty()) return {0.0, 1.0};
  ScalarRange r{quantile(v, lo), quantile(v, hi)};
  if (!(r.max > r.min)) {
    const double pad = std::max(1e-12, 1e-6 * std::abs(r.min));
    r.min -= pad;
    r.max += pad;
  }
  return r;
}

std::vector<QualityMap> curvature_maps(const SurfaceMesh& mesh) {
  const VertexCurvature c = vertex_curvature(mesh);
  QualityMap h{"mean_curvature", "Mean curvature H", Association::Vertex, c.mean,
               RangeKind::Symmetric, symmetric_range(c.mean, 0.9), "cool_warm"};
  QualityMap k{"gaussian_curvature", "Gaussian curvature K", Association::Vertex, c.gaussian,
               RangeKind::Symmetric, symmetric_range(c.gaussian, 0.9), "cool_warm"};
  return {h, k};
}

std::vector<QualityMap> distortion_maps(const SurfaceMesh& rest, const SurfaceMesh& deformed) {
  std::vector<QualityMap> maps;
  const Eigen::VectorXd area = face_area_log2_ratio(rest, deformed);
  maps.push_back({"area_log2_ratio", "Area change log2(A/A0)", Association::Face, area,
                  RangeKind::Symmetric, symmetric_range(area), "cool_warm"});
  const Eigen::VectorXd conf = conformal_distortion(rest, deformed);
  ScalarRange cr = percentile_range(conf, 0.0, 0.98);
  cr.min = 1.0;
  if (!(cr.max > 1.0 + 1e-9)) cr.max = 1.0 + 1e-3;
  maps.push_back({"conformal_distortion", "Conformal distortion s1/s2", Association::Face, conf,
                  RangeKind::Percentile, cr, "viridis"});
  const EdgeLengthChange e = edge_length_change(rest, deformed);
  maps.push_back({"edge_length_change", "Edge length change l/l0 - 1", Association::Vertex,
                  e.per_vertex, RangeKind::Symmetric, symmetric_range(e.per_vertex), "cool_warm"});
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(rest.num_faces());
  for (int f : folded_faces(rest, deformed)) inv[f] = 1.0;
  maps.push_back({"inverted", "Inverted faces", Association::Face, inv, RangeKind::Percentile,
                  ScalarRange{0.0, 1.0}, "inverted"});
  return maps;
}

QualityMap magnitude_map(const std::string& name, const std::string& title,
                         const Eigen::VectorXd& values) {
  ScalarRange r = percentile_range(values, 0.0, 0.98);
  r.min = 0.0;
  if (!(r.max > 0.0)) r.max = 1.0;
  return {name, title, Association::Vertex, values, RangeKind::Percentile, r, "viridis"};
}

QualityMap reference_error_map(const Eigen::MatrixX3d& V, const Eigen::MatrixX3d& reference) {
  return magnitude_map("reference_error", "Error to reference / bbox diagonal",
                       vertex_reference_error(V, reference));
}

}  // namespace cagex
