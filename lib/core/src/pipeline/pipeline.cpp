// run_pipeline: the stages of paper Sec. 3 chained on meshes in memory, for
// every target, with per-stage timing, checks and warnings.
#include "cagex/pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "cagex/mesh/error.h"
#include "cagex/pipeline/parameters.h"
#include "cagex/pipeline/study.h"
#include "cagex/quality/distortion.h"
#include "cagex/quality/folds.h"
#include "sequence_stage.h"

namespace cagex {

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

void append(std::vector<std::string>& out, const std::string& prefix,
            const std::vector<std::string>& in) {
  for (const auto& w : in) out.push_back(prefix + w);
}

}  // namespace

std::vector<std::string> PipelineResult::warnings() const {
  std::vector<std::string> out;
  append(out, "align: ", alignment.warnings);
  append(out, "cage: ", cage_report.warnings);
  append(out, "coordinates: ", coordinate_warnings);
  append(out, "fit: ", fit.warnings);
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const std::string tag =
        targets.size() > 1 ? "target " + std::to_string(k) + ": " : std::string();
    const TargetResult& t = targets[k];
    append(out, tag + "transfer: ", t.transfer_warnings);
    if (t1_folds_are_warnings(t.refined, t.refine))
      append(out, tag + "transfer: ", t.check.fold_warnings);
    append(out, tag + "refine: ", targets[k].refine_warnings);
    append(out, tag + "optimise: ", targets[k].detail_warnings);
  }
  append(out, "sequence: ", sequence.warnings);
  return out;
}

std::size_t main_target(const std::vector<SurfaceMesh>& targets) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < targets.size(); ++k)
    if (targets[k].num_vertices() > targets[best].num_vertices()) best = k;
  return best;
}

std::vector<std::string> outside_warnings(CoordinateKind kind, int outside, int total,
                                          const std::string& what) {
  if (outside <= 0) return {};
  const std::string count =
      std::to_string(outside) + " of " + std::to_string(total) + " " + what + " points";
  switch (kind) {
    case CoordinateKind::MeanValue:
      return {
          count +
          " are outside the cage, where mean value coordinates extrapolate (the result there is "
          "not a cage deformation); enlarge the cage (--cage-margin) or use a cage that encloses "
          "them"};
    case CoordinateKind::Green:
      return {
          count +
          " are outside the cage, where Green coordinates are not valid (mean value coordinates are"
          " used there)"};
    case CoordinateKind::Harmonic:
      return {count + " are outside the cage, where harmonic coordinates are not defined"};
  }
  return {};
}

namespace {

// Folded faces of T1 with a vertex that the intersecting deformed-cage faces
// move (their vertices carry at least a fifth of its coordinate weight):
// the paper's failure case (Fig. 18) where it shows on the target.
int folds_where_the_cage_intersects(const CageCoordinates& coords, const Cage& cage,
                                    const std::vector<std::pair<int, int>>& pairs,
                                    const SurfaceMesh& T0, const std::vector<int>& folded) {
  std::vector<int> region;
  for (const auto& [a, b] : pairs)
    for (int k = 0; k < 3; ++k) region.push_back(cage.F(a, k)), region.push_back(cage.F(b, k));
  std::sort(region.begin(), region.end());
  region.erase(std::unique(region.begin(), region.end()), region.end());
  auto moved = [&](int v) {
    double w = 0;
    for (int j : region) w += std::abs(coords.phi(v, j));
    return w >= 0.2;
  };
  int count = 0;
  for (int f : folded) {
    const FaceRef face = T0.face(f);
    for (int i = 0; i < face.size; ++i)
      if (moved(face[i])) {
        ++count;
        break;
      }
  }
  return count;
}

// Eq. 5 restores detail magnitudes, and on the way it can fold a face that
// its input (T_ref or T1) had not folded (horse -> camel pose 01: one of
// 43814 after a fold-free T_ref) or thin one: it pushed 31-809 faces per
// Sumner pose out of log2 area change +-0.5 against T0 where its input had
// them inside, and on the bundled example it took 4 leg faces from about
// -0.4 to -0.6 (issue 15). Its moves are small (a few thousandths of the
// diagonal), so around the faces it made bad (a new fold, or a face pushed
// out of +-guard; guard 0: folds only) the input's positions are put back:
// ring by ring (1 to 3), on every connected piece of the region on its own,
// on the bad faces' corners and `rings` rings around them, blended out over
// kTaper more rings (a hard edge thins the faces across it). A piece is kept
// when that lowers the cost of the faces whose verdict it can change (a fold
// costs 1, a face out of the band its distance from it in log2, whether or
// not the input had them, so that putting the input back does not undo what
// Eq. 5 mended). Verdicts are judged locally (the fold test of folds.h
// depends on a face's vertex neighbourhood alone; its inside-out test of
// whole closed components does not apply to a piece). X: T_op's positions,
// folded: its inverted faces (both updated); d: reverted_vertices and
// guarded_faces.
void put_back_where_eq5_harms(const SurfaceMesh& T0, const Eigen::MatrixX3d& input, double guard,
                              Eigen::MatrixX3d& X, std::vector<int>& folded, DetailResult& d) {
  constexpr int kTaper = 2;
  const int nv = T0.num_vertices(), nf = T0.num_faces();
  const AreaBand band(T0, guard);
  auto log2_area = [&](const Eigen::MatrixX3d& Y, int f) { return band.log2_ratio(Y, f); };
  auto out_of_band = [&](double a) { return guard > 0 && std::abs(a) > guard; };
  auto cost_of = [&](bool inverted, double a) {
    return (inverted ? 1.0 : 0.0) + (guard > 0 ? std::max(0.0, std::abs(a) - guard) : 0.0);
  };
  std::vector<std::vector<int>> around(static_cast<std::size_t>(nv));
  for (int f = 0; f < nf; ++f)
    for (int v : T0.face(f)) around[static_cast<std::size_t>(v)].push_back(f);
  // The faces with a corner in `vertices` (sorted, unique).
  std::vector<char> mark(static_cast<std::size_t>(nf), 0);
  auto faces_at = [&](const std::vector<int>& vertices) {
    std::vector<int> out;
    for (int v : vertices)
      for (int f : around[static_cast<std::size_t>(v)])
        if (!mark[static_cast<std::size_t>(f)])
          mark[static_cast<std::size_t>(f)] = 1, out.push_back(f);
    for (int f : out) mark[static_cast<std::size_t>(f)] = 0;
    std::sort(out.begin(), out.end());
    return out;
  };
  auto corners_of = [&](const std::vector<int>& faces) {
    std::vector<char> in(static_cast<std::size_t>(nv), 0);
    std::vector<int> out;
    for (int f : faces)
      for (int v : T0.face(f))
        if (!in[static_cast<std::size_t>(v)]) in[static_cast<std::size_t>(v)] = 1, out.push_back(v);
    return out;
  };
  // The input's verdicts: its areas now, its folds where they are asked.
  std::vector<double> input_area(static_cast<std::size_t>(guard > 0 ? nf : 0));
  for (std::size_t f = 0; f < input_area.size(); ++f)
    input_area[f] = log2_area(input, static_cast<int>(f));
  std::vector<signed char> input_inverted(static_cast<std::size_t>(nf), -1);  // -1: not judged yet
  auto judge_input = [&](const std::vector<int>& faces) {
    std::vector<int> ask;
    for (int f : faces)
      if (input_inverted[static_cast<std::size_t>(f)] < 0) ask.push_back(f);
    const std::vector<char> v = inverted_among(T0, ask, input, &around);
    for (std::size_t i = 0; i < ask.size(); ++i)
      input_inverted[static_cast<std::size_t>(ask[i])] = v[i];
  };
  // The current state: T_op's folds and areas.
  std::vector<char> inverted(static_cast<std::size_t>(nf), 0);
  for (int f : folded) inverted[static_cast<std::size_t>(f)] = 1;
  std::vector<double> area(static_cast<std::size_t>(guard > 0 ? nf : 0));
  for (std::size_t f = 0; f < area.size(); ++f) area[f] = log2_area(X, static_cast<int>(f));
  judge_input(folded);
  // New: a fold the input has not, or a face out of the band the input has inside.
  auto is_new = [&](int f, bool inv, double a) {
    const std::size_t i = static_cast<std::size_t>(f);
    return (inv && input_inverted[i] == 0) || (out_of_band(a) && !out_of_band(input_area[i]));
  };
  auto added_now = [&] {
    std::vector<int> out;
    for (int f = 0; f < nf; ++f)
      if (is_new(f, inverted[static_cast<std::size_t>(f)],
                 guard > 0 ? area[static_cast<std::size_t>(f)] : 0.0))
        out.push_back(f);
    return out;
  };
  std::vector<int> added = added_now();
  if (guard > 0)  // (area and input_area are empty without the guard)
    for (int f : added)
      if (out_of_band(area[static_cast<std::size_t>(f)]) &&
          !out_of_band(input_area[static_cast<std::size_t>(f)]))
        ++d.guarded_faces;
  std::vector<char> reverted(static_cast<std::size_t>(nv), 0);
  bool moved = false;
  for (int rings = 1; rings <= 3 && !added.empty(); ++rings) {
    // Ring distance from the bad faces' corners, up to rings + kTaper.
    std::vector<int> ring(static_cast<std::size_t>(nv), -1);
    std::vector<int> frontier = corners_of(added), region;
    for (int v : frontier) ring[static_cast<std::size_t>(v)] = 0;
    region = frontier;
    for (int r = 1; r <= rings + kTaper; ++r) {
      std::vector<int> next;
      for (int v : frontier)
        for (int f : around[static_cast<std::size_t>(v)])
          for (int u : T0.face(f))
            if (ring[static_cast<std::size_t>(u)] < 0)
              ring[static_cast<std::size_t>(u)] = r, next.push_back(u);
      region.insert(region.end(), next.begin(), next.end());
      frontier = std::move(next);
    }
    auto share = [&](int v) {  // how much of the input's position v takes
      const int r = ring[static_cast<std::size_t>(v)];
      return r <= rings ? 1.0 : 1.0 - static_cast<double>(r - rings) / (kTaper + 1);
    };
    // The connected pieces of the vertices that move.
    std::vector<int> piece_of(static_cast<std::size_t>(nv), -1);
    std::vector<std::vector<int>> pieces;
    for (int seed : region) {
      if (piece_of[static_cast<std::size_t>(seed)] >= 0 || !(share(seed) > 0)) continue;
      const int id = static_cast<int>(pieces.size());
      pieces.emplace_back();
      std::vector<int> stack{seed};
      piece_of[static_cast<std::size_t>(seed)] = id;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        pieces.back().push_back(v);
        for (int f : around[static_cast<std::size_t>(v)])
          for (int u : T0.face(f))
            if (ring[static_cast<std::size_t>(u)] >= 0 &&
                piece_of[static_cast<std::size_t>(u)] < 0 && share(u) > 0)
              piece_of[static_cast<std::size_t>(u)] = id, stack.push_back(u);
      }
    }
    auto put_back = [&](Eigen::MatrixX3d& Y, const std::vector<int>& piece) {
      for (int v : piece) {
        const double t = share(v);
        Y.row(v) = (1.0 - t) * X.row(v) + t * input.row(v);
      }
    };
    // The faces whose verdict a piece can change: those with a corner within
    // one ring of it.
    auto judged_of = [&](const std::vector<int>& piece) {
      return faces_at(corners_of(faces_at(piece)));
    };
    Eigen::MatrixX3d trial = X;
    std::vector<std::vector<int>> judged(pieces.size());
    std::vector<int> all_judged;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      put_back(trial, pieces[k]);
      judged[k] = judged_of(pieces[k]);
      all_judged.insert(all_judged.end(), judged[k].begin(), judged[k].end());
    }
    std::sort(all_judged.begin(), all_judged.end());
    all_judged.erase(std::unique(all_judged.begin(), all_judged.end()), all_judged.end());
    const std::vector<char> trial_inv = inverted_among(T0, all_judged, trial, &around);
    auto position = [&](int f) {
      return static_cast<std::size_t>(std::lower_bound(all_judged.begin(), all_judged.end(), f) -
                                      all_judged.begin());
    };
    Eigen::MatrixX3d Y = X;
    std::vector<int> changed;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      double now = 0, then = 0;
      for (int f : judged[k]) {
        now += cost_of(inverted[static_cast<std::size_t>(f)],
                       guard > 0 ? area[static_cast<std::size_t>(f)] : 0.0);
        then += cost_of(trial_inv[position(f)], guard > 0 ? log2_area(trial, f) : 0.0);
      }
      if (!(then < now)) continue;
      put_back(Y, pieces[k]);
      for (int v : pieces[k]) reverted[static_cast<std::size_t>(v)] = 1;
      changed.insert(changed.end(), judged[k].begin(), judged[k].end());
    }
    if (changed.empty()) continue;
    X = std::move(Y);
    moved = true;
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    const std::vector<char> now_inv = inverted_among(T0, changed, X, &around);
    for (std::size_t i = 0; i < changed.size(); ++i) {
      const std::size_t f = static_cast<std::size_t>(changed[i]);
      inverted[f] = now_inv[i];
      if (guard > 0) area[f] = log2_area(X, changed[i]);
    }
    std::vector<int> now_folded;
    for (int f = 0; f < nf; ++f)
      if (inverted[static_cast<std::size_t>(f)]) now_folded.push_back(f);
    judge_input(now_folded);
    added = added_now();
  }
  d.reverted_vertices = static_cast<int>(std::count(reverted.begin(), reverted.end(), 1));
  if (moved) {
    folded.clear();
    for (int f = 0; f < nf; ++f)
      if (inverted[static_cast<std::size_t>(f)]) folded.push_back(f);
  }
}

}  // namespace

TransferStage transfer_target(const CageCoordinates& coords_t0, const Cage& cage,
                              const Eigen::MatrixX3d& deformed_V, const SurfaceMesh& T0,
                              const LocalCages* local, const Eigen::MatrixX3d* global) {
  TransferStage st;
  st.T1 = with_positions(T0, global ? *global : transfer(coords_t0, cage, deformed_V));
  if (local) st.T1.V = blend_local_cages(*local, st.T1.V);
  st.check.inverted = inverted_faces(T0, st.T1.V);
  st.check.inverted_faces = static_cast<int>(st.check.inverted.size());
  st.check.outside_points = static_cast<int>(coords_t0.outside.size());
  std::vector<std::pair<int, int>> pairs;
  try {
    pairs = self_intersecting_faces(deformed_V, cage.F);
    st.check.deformed_cage_self_intersections = static_cast<int>(pairs.size());
  } catch (const Error&) {
    st.check.deformed_cage_self_intersections = -1;  // not a manifold: the test does not apply
  }
  // Issue 12: a deformed cage that intersects itself is only worth a warning
  // where it folds the target; the count is in the metrics either way.
  const int folds =
      pairs.empty() || st.check.inverted.empty()
          ? 0
          : folds_where_the_cage_intersects(coords_t0, cage, pairs, T0, st.check.inverted);
  if (folds > 0)
    st.check.fold_warnings.push_back(
        "the deformed cage intersects itself (" + std::to_string(pairs.size()) +
        " triangle pairs, paper Fig. 18) where it moves " + std::to_string(folds) +
        " folded faces of T1: a smoother fit removes such folds at some cost in accuracy "
        "(--regularizer smoothness --regularize 3; horse -> camel pose 01: 26 pairs and 30 folds -> 0, "
        "error of T1 0.056 -> 0.062)");
  if (st.check.inverted_faces > 0)
    st.check.fold_warnings.push_back(std::to_string(st.check.inverted_faces) + " of " +
                                     std::to_string(T0.num_faces()) +
                                     " faces of T1 are inverted relative to T0");
  append(st.warnings, "",
         outside_warnings(coords_t0.kind, st.check.outside_points, T0.num_vertices(), "target"));
  return st;
}

namespace {

RefineStage refine_stage(RefineResult refine, const SurfaceMesh& T1) {
  RefineStage st;
  st.refine = std::move(refine);
  st.T_ref = with_positions(T1, st.refine.X);
  st.refine.X.resize(0, 3);
  if (!st.refine.repair_note.empty()) st.warnings.push_back(st.refine.repair_note);
  if (!st.refine.converged)
    st.warnings.push_back("refinement stopped after " + std::to_string(st.refine.iterations) +
                          " iterations without converging (refine.iterations)");
  return st;
}

}  // namespace

RefineStage refine_target(const SurfaceMesh& T0, const SurfaceMesh& T1, const RefineOptions& options,
                          Progress* progress, int T1_inverted) {
  return refine_stage(refine_shape(T0, T1.V, options, progress, T1_inverted), T1);
}

RefineStage refine_target(const SurfaceMesh& T1, const ShapeRefiner& refiner, const Eigen::MatrixX3d& warm_start,
                          Progress* progress, int T1_inverted) {
  return refine_stage(refiner.refine(T1.V, warm_start, progress, T1_inverted), T1);
}

DetailStage optimize_target(const SurfaceMesh& T0, const SurfaceMesh& T1,
                            const DetailOptions& options, Progress* progress) {
  return optimize_target(T0, T1, DetailOptimizer(T0, options, progress), {}, progress);
}

DetailStage optimize_target(const SurfaceMesh& T0, const SurfaceMesh& T1,
                            const DetailOptimizer& optimizer, const Eigen::MatrixX3d& warm_start,
                            Progress* progress) {
  DetailStage st;
  st.detail = optimizer.optimize(T1.V, warm_start, progress);
  st.T_op = with_positions(T1, st.detail.X);
  st.detail.X.resize(0, 3);
  std::vector<int> folded = inverted_faces(T0, st.T_op.V);
  put_back_where_eq5_harms(T0, T1.V, optimizer.options().area_guard, st.T_op.V, folded, st.detail);
  if (!folded.empty()) {
    const std::vector<int> before = inverted_faces(T0, T1.V);
    std::vector<char> was_inverted(static_cast<std::size_t>(T0.num_faces()), 0);
    for (int f : before) was_inverted[static_cast<std::size_t>(f)] = 1;
    const auto more = std::count_if(folded.begin(), folded.end(), [&](int f) {
      return !was_inverted[static_cast<std::size_t>(f)];
    });
    std::string w = std::to_string(folded.size()) + " of " + std::to_string(T0.num_faces()) +
                    " faces of T_op are inverted relative to T0";
    if (more > 0)
      w += ", " + std::to_string(more) + " more than in its input (" + std::to_string(before.size()) +
           "): --no-optimize keeps the input as the result";
    st.warnings.push_back(w);
  }
  st.inverted_faces = static_cast<int>(folded.size());
  if (!st.detail.converged) {
    const std::vector<double>& e = st.detail.energy;
    const double last = e.size() >= 2 ? (e[e.size() - 2] - e.back()) / e[e.size() - 2] : 0.0;
    char change[32];
    std::snprintf(change, sizeof change, "%.2g", 100.0 * last);
    st.warnings.push_back("detail optimisation stopped after " +
                          std::to_string(st.detail.iterations) +
                          " iterations without converging: its last step still lowered the energy by " +
                          change + " % (it stops when a step gains less than --detail-tolerance); "
                          "raise --detail-iterations for the converged result");
  }
  return st;
}

namespace {

// The detail optimiser's cache key: the detail parameters alone (the
// factorisation depends on T0 and them, not on the cage).
std::string detail_key(const PipelineParams& params) {
  nlohmann::json j = nlohmann::json::object();
  for (const ParameterInfo& p : parameter_table())
    if (p.stage == ParameterStage::Detail) j[p.key] = p.get(params);
  return j.dump();
}

// run_pipeline; with a cache, the alignment, the cage, the coordinates and
// the detail optimisers are looked up there (made and kept on a miss): the
// same functions on the same inputs, so the same numbers.
PipelineResult run_pipeline_impl(const PipelineInputs& in, const PipelineParams& params, StudyCache* cache,
                                 Progress* progress) {
  validate_parameters(params, "run");
  if (in.t0.empty()) throw Error(ErrorKind::InvalidArgument, "run: no target (T0) given");
  if (!params.cage_correction.empty() && in.s1_frames.size() > 1)
    throw Error(ErrorKind::InvalidArgument,
                "run: a cage correction (cage_correction) applies to a single pose; a source sequence refits "
                "the cage for every frame");
  if (in.s0.num_vertices() == 0) throw Error(ErrorKind::InvalidArgument, "run: S0 has no vertices");
  if (!in.sequence_references.empty()) {
    if (in.sequence_references.size() != in.s1_frames.size() || in.t0.size() != 1)
      throw Error(ErrorKind::InvalidArgument,
                  "run: " + std::to_string(in.sequence_references.size()) + " sequence references for " +
                      std::to_string(in.s1_frames.size()) + " source frames and " + std::to_string(in.t0.size()) +
                      " targets (one per frame, one target)");
    for (const auto& r : in.sequence_references)
      if (r.rows() != in.t0[0].num_vertices())
        throw Error(ErrorKind::Mismatch, "run: a sequence reference has " + std::to_string(r.rows()) +
                                             " vertices, the target " + std::to_string(in.t0[0].num_vertices()));
  }
  for (std::size_t k = 0; k < in.s1_frames.size(); ++k)
    if (in.s1_frames[k].rows() != in.s0.num_vertices())
      throw Error(ErrorKind::Mismatch, "run: S0 has " + std::to_string(in.s0.num_vertices()) +
                                           " vertices but frame " + std::to_string(k) + " of S1 has " +
                                           std::to_string(in.s1_frames[k].rows()) +
                                           ": the poses must be isomorphic");
  if (in.s1.num_vertices() != in.s0.num_vertices())
    throw Error(ErrorKind::Mismatch,
                "run: S0 has " + std::to_string(in.s0.num_vertices()) + " vertices but S1 has " +
                    std::to_string(in.s1.num_vertices()) + ": the poses must be isomorphic");
  if (!in.references.empty() && in.references.size() != in.t0.size())
    throw Error(ErrorKind::InvalidArgument, "run: " + std::to_string(in.references.size()) +
                                                " references for " + std::to_string(in.t0.size()) +
                                                " targets");
  for (std::size_t k = 0; k < in.t0.size(); ++k)
    if (in.t0[k].num_vertices() == 0)
      throw Error(ErrorKind::InvalidArgument,
                  "run: target " + std::to_string(k) + " has no vertices");

  PipelineResult res;
  StageTimer timer(res.stage_seconds);
  res.num_source_points = in.s0.num_vertices();
  const std::size_t main = main_target(in.t0);

  // 1. Alignment (paper Sec. 3.1): the sources move onto the target.
  timer.start();
  auto align = [&] { return compute_alignment(in.s0.V, in.t0[main].V, params.align, progress); };
  res.alignment = cache ? *cache->get<Alignment>("align", stage_key(params, ParameterStage::Align),
                                                 [&] { return std::make_shared<const Alignment>(align()); })
                        : align();
  res.S0_aligned = with_positions(in.s0, apply_transform(res.alignment.transform, in.s0.V));
  res.S1_aligned = with_positions(in.s1, apply_transform(res.alignment.transform, in.s1.V));
  timer.stop("align");
  check_cancelled(progress, "align");

  // 2. Cage (paper Sec. 3.2), enclosing aligned S0 and the main target.
  timer.start();
  if (cache) {
    using Built = std::pair<Cage, CageReport>;
    const auto built = cache->get<Built>("cage", stage_key(params, ParameterStage::Cage), [&] {
      auto b = std::make_shared<Built>();
      b->first = build_cage({res.S0_aligned.V, in.t0[main].V}, params.cage, &b->second, progress);
      return std::shared_ptr<const Built>(std::move(b));
    });
    res.cage = built->first;
    res.cage_report = built->second;
  } else {
    res.cage = build_cage({res.S0_aligned.V, in.t0[main].V}, params.cage, &res.cage_report, progress);
  }
  // Coordinates of `points` ("source", "target k"), from the cache when there is one.
  auto coordinates = [&](const Eigen::MatrixX3d& points, const std::string& which) {
    auto make = [&] {
      return std::make_shared<const CageCoordinates>(
          compute_coordinates(params.coords, points, res.cage, params.coord_options, progress));
    };
    return cache ? cache->get<CageCoordinates>(
                       "coordinates", stage_key(params, ParameterStage::Coordinates) + "\n" + which, make)
                 : make();
  };
  timer.stop("cage");

  // 3. Coordinates of the source.
  timer.start();
  const std::shared_ptr<const CageCoordinates> cs_kept = coordinates(res.S0_aligned.V, "source");
  const CageCoordinates& cs = *cs_kept;
  res.coordinate_warnings = outside_warnings(params.coords, static_cast<int>(cs.outside.size()),
                                             in.s0.num_vertices(), "source");
  timer.stop("coordinates_source");

  // 4. Fit (paper Eq. 4).
  timer.start();
  // The factorisation is kept for the frames of a sequence.
  const CageFitter fitter(cs, res.cage, res.S0_aligned.V, params.fit, progress);
  res.fit = fitter.fit(res.S1_aligned.V, {}, progress);
  res.deformed_cage_V = corrected_cage(res.fit.deformed_cage_V, params.cage_correction);
  timer.stop("fit");
  // Local cages: the source's rigid parts, once, decided on S1 or, for a
  // source sequence, on the frame that moves furthest from S0 (the rigid
  // parts show best where the motion is largest; every frame then keeps
  // them, so no part appears or drops between frames).
  const bool local = params.local_cages.enabled;
  RigidSegmentation segmentation;
  Eigen::MatrixX3d decide_S1, decide_V;  // the deciding pose and its global fit (before any correction)
  if (local) {
    timer.start();
    decide_S1 = res.S1_aligned.V;
    decide_V = res.fit.deformed_cage_V;
    if (in.s1_frames.size() > 1) {
      double furthest = (res.S1_aligned.V - res.S0_aligned.V).squaredNorm();
      for (std::size_t f = 1; f < in.s1_frames.size(); ++f) {
        Eigen::MatrixX3d A = apply_transform(res.alignment.transform, in.s1_frames[f]);
        const double d = (A - res.S0_aligned.V).squaredNorm();
        if (d > furthest) furthest = d, decide_S1 = std::move(A), res.local_cages_frame = static_cast<int>(f);
      }
      if (res.local_cages_frame > 0) decide_V = fitter.fit(decide_S1, {}, progress).deformed_cage_V;
    }
    segmentation = segment_rigid_parts(res.S0_aligned, decide_S1, params.local_cages.parts);
    timer.stop("local_cages");
  }

  // 5. Every target: transfer and checks (paper Fig. 18), detail (Eq. 5),
  // path (Eq. 6), errors against the reference.
  std::vector<int> outside{static_cast<int>(cs.outside.size())};
  const bool sequence = in.s1_frames.size() > 1;
  // A sequence keeps every target's coordinates and factorisation.
  std::vector<std::shared_ptr<const CageCoordinates>> target_coords;
  std::vector<std::shared_ptr<const ShapeRefiner>> refiners;
  std::vector<std::shared_ptr<const DetailOptimizer>> optimizers;
  std::vector<std::shared_ptr<const LocalCageRig>> rigs;
  for (std::size_t k = 0; k < in.t0.size(); ++k) {
    const SurfaceMesh& T0 = in.t0[k];
    timer.start();
    const std::shared_ptr<const CageCoordinates> ct_kept = coordinates(T0.V, "target " + std::to_string(k));
    const CageCoordinates& ct = *ct_kept;
    timer.stop("coordinates_target");
    TargetResult tr;
    Eigen::MatrixX3d T1_global;  // with local cages: the global cage's transfer (made once)
    if (local) {
      timer.start();
      tr.local = true;
      // Parts ranked by the fitted cage's residual (before a cage correction,
      // so that an edit does not change which parts are caged).
      auto rig = std::make_shared<const LocalCageRig>(res.S0_aligned, decide_S1, segmentation, cs, res.cage,
                                                      decide_V, T0, params.coords, params.coord_options,
                                                      params.fit, params.local_cages, progress);
      T1_global = transfer(ct, res.cage, res.deformed_cage_V);
      tr.local_cages = res.local_cages_frame == 0 ? rig->decided(T1_global)
                                                  : rig->pose(res.S1_aligned.V, T1_global, progress);
      if (sequence) rigs.push_back(std::move(rig));
      timer.stop("local_cages");
    }
    timer.start();
    TransferStage ts = transfer_target(ct, res.cage, res.deformed_cage_V, T0, local ? &tr.local_cages : nullptr,
                                       local ? &T1_global : nullptr);
    tr.local_cages.positions.clear();
    tr.local_cages.gradient.reset();
    tr.T1 = std::move(ts.T1);
    tr.check = std::move(ts.check);
    for (auto& w : ts.warnings) tr.transfer_warnings.push_back(std::move(w));
    outside.push_back(tr.check.outside_points);
    timer.stop("transfer");
    check_cancelled(progress, "transfer");
    if (params.refine) {
      timer.start();
      RefineStage rs;
      if (sequence) {
        // One factorisation for every frame; frame 0 refined with it is the
        // single pose's refinement to the bit.
        auto refiner = std::make_shared<const ShapeRefiner>(T0, params.refinement, progress);
        rs = refine_target(tr.T1, *refiner, {}, progress, tr.check.inverted_faces);
        refiners.push_back(std::move(refiner));
      } else {
        rs = refine_target(T0, tr.T1, params.refinement, progress, tr.check.inverted_faces);
      }
      tr.refined = true;
      tr.T_ref = std::move(rs.T_ref);
      tr.refine = std::move(rs.refine);
      tr.refine_warnings = std::move(rs.warnings);
      timer.stop("refine");
    }
    if (params.optimize) {
      timer.start();
      std::shared_ptr<const DetailOptimizer> optimizer;
      if (cache)
        optimizer = cache->get<DetailOptimizer>(
            "detail_factorisation", detail_key(params) + "\ntarget " + std::to_string(k),
            [&] { return std::make_shared<const DetailOptimizer>(T0, params.detail, progress); });
      else
        optimizer = std::make_shared<const DetailOptimizer>(T0, params.detail, progress);
      DetailStage ds = optimize_target(T0, tr.transferred(), *optimizer, {}, progress);
      if (sequence) optimizers.push_back(optimizer);
      tr.optimized = true;
      tr.T_op = std::move(ds.T_op);
      tr.detail = std::move(ds.detail);
      tr.T_op_inverted_faces = ds.inverted_faces;
      tr.detail_warnings = std::move(ds.warnings);
      timer.stop("optimize");
    }
    if (params.interpolation.frames > 0) {
      timer.start();
      tr.interpolation = interpolate(T0, tr.result().V, params.interpolation, progress);
      tr.frames = std::move(tr.interpolation.frames);
      tr.interpolation.frames.clear();
      timer.stop("interpolate");
    }
    if (!in.references.empty() && in.references[k].num_vertices() > 0) {
      tr.error = reference_error(tr.T1.V, in.references[k].V);
      if (tr.refined) tr.error_refined = reference_error(tr.T_ref.V, in.references[k].V);
      if (tr.optimized) tr.error_optimized = reference_error(tr.T_op.V, in.references[k].V);
      tr.do_nothing_error = reference_error(T0.V, in.references[k].V);
    }
    res.targets.push_back(std::move(tr));
    if (sequence) target_coords.push_back(ct_kept);
  }
  if (sequence) {
    timer.start();
    transfer_sequence(in, params, fitter, target_coords, rigs, refiners, optimizers, res, progress);
    timer.stop("sequence");
  }
  // The cage report counts outside points of the source and of every target,
  // in input order (the builder saw only the main target).
  res.cage_report.outside = outside;
  report(progress, "done", 1.0);
  return res;
}

}  // namespace

PipelineResult run_pipeline(const PipelineInputs& in, const PipelineParams& params, Progress* progress) {
  return run_pipeline_impl(in, params, nullptr, progress);
}

PipelineResult run_pipeline(const PipelineInputs& in, const PipelineParams& params, StudyCache& cache,
                            Progress* progress) {
  if (in.s1_frames.size() > 1)
    throw Error(ErrorKind::InvalidArgument,
                "study: a source sequence is not shared between configurations; give one pose (--s1)");
  return run_pipeline_impl(in, params, &cache, progress);
}

}  // namespace cagex
