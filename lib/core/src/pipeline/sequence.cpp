// Whole source sequences (sequence.h): the file list of a sequence, the
// per-frame transfer after run_pipeline's first frame, temporal coherence.
#include "cagex/pipeline/sequence.h"

#include <glob.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <map>
#include <regex>
#include <set>
#include <system_error>

#include "cagex/mesh/error.h"
#include "sequence_stage.h"

namespace cagex {

namespace fs = std::filesystem;

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && digit(a[ie])) ++ie;
      while (je < b.size() && digit(b[je])) ++je;
      // Compare the numbers without converting (no overflow): strip leading
      // zeros, then a longer run is larger, then the text decides.
      std::size_t ia = i, jb = j;
      while (ia + 1 < ie && a[ia] == '0') ++ia;
      while (jb + 1 < je && b[jb] == '0') ++jb;
      const std::string na = a.substr(ia, ie - ia), nb = b.substr(jb, je - jb);
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      if (ie - i != je - j) return ie - i < je - j;  // "01" before "001"
      i = ie, j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

namespace {

bool is_mesh_file(const fs::path& p) {
  static const std::set<std::string> kExtensions = {".obj", ".off", ".ply", ".stl", ".vtp", ".om"};
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return kExtensions.count(e) > 0;
}

void sort_natural(std::vector<fs::path>& files) {
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return natural_less(a.string(), b.string()); });
}

// "%d", "%4d" or "%04d" in the file name: its position, length and width.
struct PrintfField {
  std::size_t begin = std::string::npos, length = 0;
  int width = 0;
};

PrintfField printf_field(const std::string& spec, const std::string& name) {
  PrintfField field;
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (name[i] != '%') continue;
    if (i + 1 < name.size() && name[i + 1] == '%') {
      ++i;  // "%%" is a literal '%'
      continue;
    }
    std::size_t k = i + 1;
    while (k < name.size() && std::isdigit(static_cast<unsigned char>(name[k]))) ++k;
    if (k >= name.size() || name[k] != 'd')
      throw Error(ErrorKind::InvalidArgument,
                  spec + ": a frame pattern takes one %d, %4d or %04d (a number); '" + name.substr(i, k - i + 1) +
                      "' is not one");
    if (field.begin != std::string::npos)
      throw Error(ErrorKind::InvalidArgument, spec + ": a frame pattern takes one %d field, this one has more");
    field.begin = i;
    field.length = k + 1 - i;
    field.width = k > i + 1 ? std::stoi(name.substr(i + 1, k - i - 1)) : 0;
    i = k;
  }
  return field;
}

std::string regex_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::string("\\^$.|?*+()[]{}").find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

std::string unescape_percent(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    out += s[i];
    if (s[i] == '%' && i + 1 < s.size() && s[i + 1] == '%') ++i;
  }
  return out;
}

std::vector<fs::path> expand_printf(const std::string& spec, const PrintfField& field) {
  const fs::path p(spec);
  const std::string name = p.filename().string();
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  // %04d matches exactly four digits or more (printf pads, never cuts);
  // %d any number of digits.
  const std::string digits = field.width > 0 ? "(\\d{" + std::to_string(field.width) + ",})" : "(\\d+)";
  const std::regex re(regex_escape(unescape_percent(name.substr(0, field.begin))) + digits +
                      regex_escape(unescape_percent(name.substr(field.begin + field.length))));
  std::map<long long, fs::path> by_number;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    std::smatch m;
    if (!std::regex_match(n, m, re) || !it->is_regular_file(ec)) continue;
    // "%04d" writes 12345 as five digits but 7 as 0007: a longer run with a
    // leading zero was not written by this pattern.
    if (field.width > 0 && m[1].length() > field.width && m[1].str()[0] == '0') continue;
    const long long number = std::stoll(m[1].str());
    by_number.emplace(number, p.has_parent_path() ? dir / n : fs::path(n));
  }
  std::vector<fs::path> out;
  for (auto& [number, path] : by_number) out.push_back(path);
  return out;
}

std::vector<fs::path> expand_glob(const std::string& spec) {
  glob_t g{};
  const int rc = ::glob(spec.c_str(), 0, nullptr, &g);
  std::vector<fs::path> out;
  if (rc == 0)
    for (std::size_t i = 0; i < g.gl_pathc; ++i) {
      std::error_code ec;
      if (fs::is_regular_file(g.gl_pathv[i], ec)) out.emplace_back(g.gl_pathv[i]);
    }
  ::globfree(&g);
  sort_natural(out);
  return out;
}

}  // namespace

std::vector<fs::path> expand_sequence(const std::vector<std::string>& specs) {
  std::vector<fs::path> out;
  for (const std::string& spec : specs) {
    std::error_code ec;
    std::vector<fs::path> files;
    const std::string name = fs::path(spec).filename().string();
    if (fs::is_directory(spec, ec)) {
      for (fs::directory_iterator it(spec, ec), end; !ec && it != end; it.increment(ec))
        if (is_mesh_file(it->path()) && it->is_regular_file(ec)) files.push_back(it->path());
      sort_natural(files);
      if (files.empty())
        throw Error(ErrorKind::FileNotFound,
                    spec + ": the folder has no mesh files (.obj .off .ply .stl .vtp .om)");
    } else if (fs::exists(spec, ec)) {
      files.push_back(spec);  // a file whose name happens to hold % or *
    } else if (const PrintfField field = printf_field(spec, name); field.begin != std::string::npos) {
      if (fs::path(spec).parent_path().string().find('%') != std::string::npos)
        throw Error(ErrorKind::InvalidArgument, spec + ": the frame number (%d) must be in the file name");
      files = expand_printf(spec, field);
      if (files.empty()) throw Error(ErrorKind::FileNotFound, spec + ": no file matches the frame pattern");
    } else if (spec.find_first_of("*?[") != std::string::npos) {
      files = expand_glob(spec);
      if (files.empty()) throw Error(ErrorKind::FileNotFound, spec + ": no file matches the pattern");
    } else {
      files.push_back(spec);  // reading it names the missing file
    }
    out.insert(out.end(), files.begin(), files.end());
  }
  return out;
}

TemporalCoherence temporal_coherence(const std::vector<Eigen::MatrixX3d>& source, double source_diagonal,
                                     const std::vector<Eigen::MatrixX3d>& output, double output_diagonal) {
  if (source.size() != output.size())
    throw Error(ErrorKind::Mismatch, "temporal coherence: " + std::to_string(source.size()) + " source frames but " +
                                         std::to_string(output.size()) + " output frames");
  TemporalCoherence tc;
  if (source.size() < 3) return tc;
  const double ds = std::max(source_diagonal, 1e-300), dt = std::max(output_diagonal, 1e-300);
  auto mean_square = [](const std::vector<Eigen::MatrixX3d>& X, std::size_t k) {
    return (X[k + 1] - 2.0 * X[k] + X[k - 1]).rowwise().squaredNorm().mean();
  };
  double sum_s = 0, sum_t = 0;
  for (std::size_t k = 1; k + 1 < source.size(); ++k) {
    const double s = mean_square(source, k) / (ds * ds), t = mean_square(output, k) / (dt * dt);
    sum_s += s;
    sum_t += t;
    // A frame where the source does not accelerate (relative 1e-9) has no
    // ratio of its own; it still counts in the totals.
    if (s > 1e-18) {
      const double r = std::sqrt(t / s);
      if (r > tc.max_frame_ratio) tc.max_frame_ratio = r, tc.worst_frame = static_cast<int>(k);
    }
  }
  const double inner = static_cast<double>(source.size() - 2);
  tc.source_acceleration_rms = std::sqrt(sum_s / inner);
  tc.output_acceleration_rms = std::sqrt(sum_t / inner);
  tc.ratio = tc.source_acceleration_rms > 1e-9 ? tc.output_acceleration_rms / tc.source_acceleration_rms : 0.0;
  return tc;
}

void transfer_sequence(const PipelineInputs& in, const PipelineParams& params, const CageFitter& fitter,
                       const std::vector<std::shared_ptr<const CageCoordinates>>& target_coords,
                       const std::vector<std::shared_ptr<const LocalCageRig>>& rigs,
                       const std::vector<std::shared_ptr<const ShapeRefiner>>& refiners,
                       const std::vector<std::shared_ptr<const DetailOptimizer>>& optimizers, PipelineResult& res,
                       Progress* progress) {
  const auto start = std::chrono::steady_clock::now();
  const std::string stage = "sequence";
  SequenceResult& sq = res.sequence;
  const std::size_t n = in.s1_frames.size(), targets = in.t0.size();
  const bool refine = !refiners.empty();
  const bool optimize = !optimizers.empty();
  const bool check = params.sequence.check_frames;
  const bool warm_refine = params.sequence.refine_warm_start;
  sq.frames = static_cast<int>(n);
  for (const auto& f : params.s1_frames) sq.files.push_back(f.generic_string());
  sq.targets.resize(targets);
  // Per target and frame: the transfers T1 (when the output is not T1) and
  // the refined frames T_ref (when refined and then optimised).
  std::vector<std::vector<Eigen::MatrixX3d>> transfers(refine || optimize ? targets : 0);
  std::vector<std::vector<Eigen::MatrixX3d>> refined(refine && optimize ? targets : 0);
  // Frame 0 is run_pipeline's S1.
  sq.fit_residual_relative.push_back(res.fit.residual_relative);
  sq.fit_iterations.push_back(res.fit.iterations);
  for (std::size_t k = 0; k < targets; ++k) {
    const TargetResult& t = res.targets[k];
    SequenceTarget& st = sq.targets[k];
    st.rest = in.t0[k].V;
    st.frames.push_back(t.result().V);
    st.inverted_faces.push_back(t.optimized ? t.T_op_inverted_faces
                                            : t.refined ? t.refine.inverted_after : t.check.inverted_faces);
    if (refine || optimize) transfers[k].push_back(t.T1.V);
    if (refine) {
      st.transfer_inverted_faces.push_back(t.check.inverted_faces);
      st.refined_inverted_faces.push_back(t.refine.inverted_after);
      st.refine_iterations.push_back(t.refine.iterations);
      st.refine_warm_started.push_back(0);
      st.refine_seconds.push_back(t.refine.seconds_solve + t.refine.seconds_repair);
      if (optimize) refined[k].push_back(t.T_ref.V);
    }
    if (optimize) st.detail_iterations.push_back(t.detail.iterations);
  }
  // Warnings that frame 0 gave already (the run's own) are not repeated;
  // new ones are kept once, with the first frame that gave them.
  std::set<std::string> seen;
  for (const auto& w : res.warnings()) seen.insert(w);
  auto warn = [&](std::size_t frame, const std::string& prefix, const std::vector<std::string>& ws) {
    for (const auto& w : ws) {
      if (!seen.insert(prefix + w).second) continue;
      sq.warnings.push_back("frame " + std::to_string(frame) + ": " + prefix + w);
    }
  };
  std::vector<Eigen::MatrixX3d> aligned(n);
  aligned[0] = res.S1_aligned.V;
  Eigen::MatrixX3d previous_cage = res.deformed_cage_V;
  for (std::size_t f = 1; f < n; ++f) {
    check_cancelled(progress, stage);
    aligned[f] = apply_transform(res.alignment.transform, in.s1_frames[f]);
    const FitResult fit = fitter.fit(aligned[f], previous_cage);
    previous_cage = fit.deformed_cage_V;
    sq.fit_residual_relative.push_back(fit.residual_relative);
    sq.fit_iterations.push_back(fit.iterations);
    warn(f, "fit: ", fit.warnings);
    for (std::size_t k = 0; k < targets; ++k) {
      const std::string tag = targets > 1 ? "target " + std::to_string(k) + ": " : std::string();
      SequenceTarget& st = sq.targets[k];
      TransferStage ts;
      // The target's local cages fitted to this frame (the parts and weights
      // of the deciding frame).
      LocalCages local;
      Eigen::MatrixX3d global;
      if (!rigs.empty() || !check) global = transfer(*target_coords[k], res.cage, fit.deformed_cage_V);
      if (!rigs.empty()) local = rigs[k]->pose(aligned[f], global);
      const LocalCages* lc = rigs.empty() ? nullptr : &local;
      if (check) {
        ts = transfer_target(*target_coords[k], res.cage, fit.deformed_cage_V, in.t0[k], lc,
                             lc ? &global : nullptr);
        warn(f, tag + "transfer: ", ts.warnings);
      } else {  // the product alone (positions only: the faces are T0's)
        ts.T1.V = lc ? blend_local_cages(*lc, global) : std::move(global);
        ts.check.inverted_faces = -1;
      }
      // The shape-preserving refinement with the target's one factorisation
      // (T_ref takes T1's faces: T0's when checked, none otherwise, where
      // only the positions are used).
      RefineStage rs;
      if (refine) {
        // Warm start: the previous frame's refinement offset, moved with this frame's transfer.
        const Eigen::MatrixX3d warm =
            warm_refine ? Eigen::MatrixX3d(ts.T1.V + ((optimize ? refined[k].back() : st.frames.back()) -
                                                      transfers[k].back()))
                        : Eigen::MatrixX3d();
        rs = refine_target(ts.T1, *refiners[k], warm, nullptr, ts.check.inverted_faces);
        warn(f, tag + "refine: ", rs.warnings);
        st.transfer_inverted_faces.push_back(ts.check.inverted_faces >= 0 ? ts.check.inverted_faces
                                                                          : rs.refine.inverted_before);
        st.refined_inverted_faces.push_back(rs.refine.inverted_after);
        st.refine_iterations.push_back(rs.refine.iterations);
        st.refine_warm_started.push_back(rs.refine.warm_started ? 1 : 0);
        st.refine_seconds.push_back(rs.refine.seconds_solve + rs.refine.seconds_repair);
      }
      if (check && t1_folds_are_warnings(refine, rs.refine)) warn(f, tag + "transfer: ", ts.check.fold_warnings);
      if (!optimize) {
        st.inverted_faces.push_back(refine && check ? rs.refine.inverted_after : ts.check.inverted_faces);
        if (refine) {
          transfers[k].push_back(std::move(ts.T1.V));
          st.frames.push_back(std::move(rs.T_ref.V));
        } else {
          st.frames.push_back(std::move(ts.T1.V));
        }
        continue;
      }
      // Eq. 5 from the refined frame (as for a single pose), warm-started
      // from the previous frame's detail moved with this frame's input.
      const SurfaceMesh& x1 = refine ? rs.T_ref : ts.T1;
      const Eigen::MatrixX3d& previous_x1 = refine ? refined[k].back() : transfers[k].back();
      const Eigen::MatrixX3d warm = x1.V + (st.frames.back() - previous_x1);
      DetailStage ds;
      if (check) {
        ds = optimize_target(in.t0[k], x1, *optimizers[k], warm);  // x1 has T0's faces here
        warn(f, tag + "optimise: ", ds.warnings);
      } else {
        ds.detail = optimizers[k]->optimize(x1.V, warm);
        ds.T_op.V = std::move(ds.detail.X);
        ds.inverted_faces = -1;
      }
      st.inverted_faces.push_back(ds.inverted_faces);
      st.detail_iterations.push_back(ds.detail.iterations);
      transfers[k].push_back(std::move(ts.T1.V));
      if (refine) refined[k].push_back(std::move(rs.T_ref.V));
      st.frames.push_back(std::move(ds.T_op.V));
    }
    report(progress, stage, static_cast<double>(f) / static_cast<double>(n - 1));
  }
  sq.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sq.seconds_per_frame = sq.seconds / static_cast<double>(n - 1);
  // Every frame against its answer, after the timing.
  if (!in.sequence_references.empty())
    for (std::size_t f = 0; f < sq.targets[0].frames.size(); ++f)
      sq.targets[0].reference_error.push_back(reference_error(sq.targets[0].frames[f], in.sequence_references[f]));
  // Coherence: the time spent here is not the transfer's, so it is not in seconds.
  const double source_diagonal = bounding_box_diagonal(res.S0_aligned.V);
  for (std::size_t k = 0; k < targets; ++k) {
    const double target_diagonal = bounding_box_diagonal(in.t0[k].V);
    SequenceTarget& st = sq.targets[k];
    st.coherence = temporal_coherence(aligned, source_diagonal, st.frames, target_diagonal);
    if (refine || optimize)
      st.coherence_transfer = temporal_coherence(aligned, source_diagonal, transfers[k], target_diagonal);
    if (refine && optimize)
      st.coherence_refined = temporal_coherence(aligned, source_diagonal, refined[k], target_diagonal);
  }
  // In-betweens, after the timing (they are not the transfer's work).
  const int between = params.sequence.inbetweens;
  if (between <= 0) return;
  InterpolationOptions io = params.interpolation;
  io.frames = between;
  for (std::size_t k = 0; k < targets; ++k) {
    SequenceTarget& st = sq.targets[k];
    SurfaceMesh from = in.t0[k];
    for (std::size_t f = 0; f + 1 < st.frames.size(); ++f) {
      check_cancelled(progress, "in-betweens");
      from.V = st.frames[f];
      InterpolationResult ir = interpolate(from, st.frames[f + 1], io, progress);
      // Both ends are in the path: all but the last (the next pair's first).
      for (std::size_t i = 0; i + 1 < ir.frames.size(); ++i) st.output_frames.push_back(std::move(ir.frames[i]));
    }
    st.output_frames.push_back(st.frames.back());
  }
}

}  // namespace cagex
