// run_transfer: the stages of paper Sec. 3.1-3.2 and Eq. 4 chained on meshes
// in memory, with per-stage timing, checks and warnings.
#include "cagex/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cagex/error.h"

namespace cagex {

ReferenceError reference_error(const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& R) {
  if (X.rows() != R.rows())
    throw Error(ErrorKind::Mismatch, "reference: " + std::to_string(X.rows()) + " vertices against an answer of " +
                                         std::to_string(R.rows()));
  ReferenceError e;
  if (X.rows() == 0) return e;
  const double diag = std::max(1e-300, bounding_box_diagonal(R));
  const Eigen::MatrixX3d D = X - R;
  const Eigen::VectorXd d2 = D.rowwise().squaredNorm();
  e.rms = std::sqrt(d2.mean()) / diag;
  e.max = std::sqrt(d2.maxCoeff()) / diag;
  const Eigen::MatrixX3d Dc = D.rowwise() - D.colwise().mean();
  e.rms_offset_removed = std::sqrt(Dc.rowwise().squaredNorm().mean()) / diag;
  return e;
}

namespace {

class StageTimer {
 public:
  explicit StageTimer(std::vector<std::pair<std::string, double>>& out) : out_(out) {}
  void start() { t0_ = std::chrono::steady_clock::now(); }
  void stop(const std::string& name) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    for (auto& [n, v] : out_)
      if (n == name) {
        v += s;
        return;
      }
    out_.emplace_back(name, s);
  }

 private:
  std::vector<std::pair<std::string, double>>& out_;
  std::chrono::steady_clock::time_point t0_;
};

SurfaceMesh with_positions(const SurfaceMesh& mesh, const Eigen::MatrixX3d& V) {
  SurfaceMesh m = mesh;
  m.V = V;
  return m;
}

}  // namespace

PipelineResult run_transfer(const PipelineInputs& in, const PipelineParams& params, Progress* progress) {
  if (in.t0.empty()) throw Error(ErrorKind::InvalidArgument, "run: no target (T0) given");
  if (in.s0.num_vertices() == 0) throw Error(ErrorKind::InvalidArgument, "run: S0 has no vertices");
  if (in.s1.num_vertices() != in.s0.num_vertices())
    throw Error(ErrorKind::Mismatch, "run: S0 has " + std::to_string(in.s0.num_vertices()) + " vertices but S1 has " +
                                         std::to_string(in.s1.num_vertices()) + ": the poses must be isomorphic");
  if (!in.references.empty() && in.references.size() != in.t0.size())
    throw Error(ErrorKind::InvalidArgument, "run: " + std::to_string(in.references.size()) + " references for " +
                                                std::to_string(in.t0.size()) + " targets");
  for (std::size_t k = 0; k < in.t0.size(); ++k)
    if (in.t0[k].num_vertices() == 0)
      throw Error(ErrorKind::InvalidArgument, "run: target " + std::to_string(k) + " has no vertices");

  PipelineResult res;
  StageTimer timer(res.stage_seconds);
  res.num_source_points = in.s0.num_vertices();
  // The cage is built on the target with the most vertices (paper Fig. 17).
  std::size_t main_target = 0;
  for (std::size_t k = 1; k < in.t0.size(); ++k)
    if (in.t0[k].num_vertices() > in.t0[main_target].num_vertices()) main_target = k;

  // 1. Alignment (paper Sec. 3.1): the sources move onto the target.
  timer.start();
  res.alignment = compute_alignment(in.s0.V, in.t0[main_target].V, params.align, progress);
  res.S0_aligned = with_positions(in.s0, apply_transform(res.alignment.transform, in.s0.V));
  res.S1_aligned = with_positions(in.s1, apply_transform(res.alignment.transform, in.s1.V));
  timer.stop("align");
  check_cancelled(progress, "align");

  // 2. Cage (paper Sec. 3.2), enclosing aligned S0 and the targets.
  timer.start();
  std::vector<Eigen::MatrixX3d> models{res.S0_aligned.V, in.t0[main_target].V};
  res.cage = build_cage(models, params.cage, &res.cage_report, progress);
  // Report the outside counts for every target, in input order, after S0.
  {
    std::vector<int> outside{res.cage_report.outside.at(0)};
    for (std::size_t k = 0; k < in.t0.size(); ++k)
      outside.push_back(k == main_target ? res.cage_report.outside.at(1)
                                         : static_cast<int>(points_outside(res.cage.V, res.cage.F, in.t0[k].V).size()));
    res.cage_report.outside = outside;
  }
  for (const auto& w : res.cage_report.warnings) res.warnings.push_back(w);
  timer.stop("cage");
  if (params.coords == CoordinateKind::Green && res.cage_report.outside[0] > 0)
    res.warnings.push_back("coordinates: Green coordinates are not valid at the " +
                           std::to_string(res.cage_report.outside[0]) + " source points outside the cage");

  // 3. Coordinates of the source.
  timer.start();
  const CageCoordinates cs = compute_coordinates(params.coords, res.S0_aligned.V, res.cage, params.coord_options, progress);
  timer.stop("coordinates_source");

  // 4. Fit (paper Eq. 4).
  timer.start();
  res.fit = fit_cage(cs, res.cage, res.S0_aligned.V, res.S1_aligned.V, params.fit, progress);
  res.deformed_cage_V = res.fit.deformed_cage_V;
  for (const auto& w : res.fit.warnings) res.warnings.push_back(w);
  timer.stop("fit");

  // 5. Transfer to every target, 6. checks (paper Fig. 18).
  for (std::size_t k = 0; k < in.t0.size(); ++k) {
    const std::string tag = in.t0.size() > 1 ? "target " + std::to_string(k) + ": " : std::string();
    timer.start();
    const CageCoordinates ct = compute_coordinates(params.coords, in.t0[k].V, res.cage, params.coord_options, progress);
    timer.stop("coordinates_target");
    timer.start();
    TargetResult tr;
    tr.T1 = with_positions(in.t0[k], transfer(ct, res.cage, res.deformed_cage_V));
    timer.stop("transfer");
    check_cancelled(progress, "transfer");
    timer.start();
    tr.check.inverted = inverted_faces(in.t0[k], tr.T1.V);
    tr.check.inverted_faces = static_cast<int>(tr.check.inverted.size());
    tr.check.outside_points = res.cage_report.outside[k + 1];
    if (k == 0) {
      tr.check.deformed_cage_self_intersections = count_self_intersections(res.deformed_cage_V, res.cage.F);
      if (tr.check.deformed_cage_self_intersections > 0)
        res.warnings.push_back("fit: the deformed cage intersects itself (" +
                               std::to_string(tr.check.deformed_cage_self_intersections) +
                               " triangle pairs, paper Fig. 18); regularise the fit more strongly");
    } else {
      tr.check.deformed_cage_self_intersections = res.targets[0].check.deformed_cage_self_intersections;
    }
    if (tr.check.inverted_faces > 0)
      res.warnings.push_back(tag + "transfer: " + std::to_string(tr.check.inverted_faces) + " of " +
                             std::to_string(in.t0[k].num_faces()) + " faces of T1 are inverted relative to T0");
    if (tr.check.outside_points > 0 && params.coords != CoordinateKind::MeanValue)
      res.warnings.push_back(tag + "transfer: " + std::to_string(tr.check.outside_points) +
                             " target points are outside the cage, where " + to_string(params.coords) +
                             " coordinates are not valid");
    if (!in.references.empty() && in.references[k].num_vertices() > 0) {
      tr.error = reference_error(tr.T1.V, in.references[k].V);
      tr.do_nothing_error = reference_error(in.t0[k].V, in.references[k].V);
    }
    timer.stop("checks");
    res.targets.push_back(std::move(tr));
  }
  report(progress, "done", 1.0);
  return res;
}

}  // namespace cagex
