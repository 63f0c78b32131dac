// Mesh sequences (one file per frame) and the animation of a run folder.
#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <system_error>

#include "cagex/export/animation_export.h"
#include "cagex/export/staged_files.h"
#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/pipeline.h"

namespace cagex {

namespace fs = std::filesystem;

std::vector<fs::path> write_mesh_sequence(const fs::path& folder, const Animation& anim, const std::string& extension,
                                          const std::string& stem, Progress* progress) {
  std::string ext = extension;
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".obj" && ext != ".ply" && ext != ".off")
    throw Error(ErrorKind::InvalidArgument,
                folder.string() + ": a mesh sequence is written as .obj, .ply or .off, not '" + extension + "'");
  if (anim.frames.empty()) throw Error(ErrorKind::InvalidArgument, folder.string() + ": the animation has no frames");
  for (std::size_t k = 0; k < anim.frames.size(); ++k)
    if (anim.frames[k].rows() != anim.rest.num_vertices())
      throw Error(ErrorKind::InvalidArgument, folder.string() + ": frame " + std::to_string(k) + " has " +
                                                  std::to_string(anim.frames[k].rows()) + " vertices, the rest mesh " +
                                                  std::to_string(anim.rest.num_vertices()));
  std::error_code ec;
  if (fs::exists(folder, ec) && !fs::is_directory(folder, ec))
    throw Error(ErrorKind::IoError, folder.string() + ": exists and is not a folder");
  std::size_t width = 4;
  for (std::size_t n = 10000; n < anim.frames.size(); n *= 10) ++width;
  // Every frame into a temporary folder beside folder, then moved in: a
  // failure or a cancel leaves none of them.
  StagedFiles staged(folder, StagedFiles::Where::Beside);
  std::vector<std::string> names;
  SurfaceMesh frame = anim.rest;  // the rest mesh's faces: quads stay quads
  for (std::size_t k = 0; k < anim.frames.size(); ++k) {
    check_cancelled(progress, "mesh sequence");
    report(progress, "mesh sequence", static_cast<double>(k) / static_cast<double>(anim.frames.size()));
    std::string digits = std::to_string(k);
    if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
    frame.V = anim.frames[k];
    names.push_back(stem + "_" + digits + ext);
    write_mesh(staged.path(names.back()), frame);
  }
  check_cancelled(progress, "mesh sequence");
  std::vector<fs::path> out = staged.commit(names);
  // The paths as the caller named the folder.
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = folder / names[k];
  report(progress, "mesh sequence", 1.0);
  return out;
}

Animation select_frames(const Animation& anim, int first, int last) {
  const int n = static_cast<int>(anim.frames.size());
  if (last < 0) last = n - 1;
  if (n == 0 || first < 0 || first > last || last >= n)
    throw Error(ErrorKind::InvalidArgument, "frames " + std::to_string(first) + " to " + std::to_string(last) +
                                                ": the animation has " + std::to_string(n) + " frames (0 to " +
                                                std::to_string(n - 1) + ")");
  Animation out;
  out.rest = anim.rest;
  out.frames.assign(anim.frames.begin() + first, anim.frames.begin() + last + 1);
  return out;
}

Animation result_animation(const PipelineResult& result, int target) {
  const int targets = static_cast<int>(result.targets.size());
  if (target < 0 || target >= targets)
    throw Error(ErrorKind::InvalidArgument, "target " + std::to_string(target) + " does not exist (the run has " +
                                                std::to_string(targets) + ")");
  const TargetResult& t = result.targets[static_cast<std::size_t>(target)];
  Animation anim;
  // As write_pipeline_outputs writes them (T1's faces) and
  // read_run_animation reads them back: the sequence first, else the path.
  if (static_cast<std::size_t>(target) < result.sequence.targets.size()) {
    const SequenceTarget& st = result.sequence.targets[static_cast<std::size_t>(target)];
    anim.rest = t.T1;
    anim.rest.V = st.rest;
    anim.frames = st.output_frames.empty() ? st.frames : st.output_frames;
    if (!anim.frames.empty()) return anim;
  }
  if (t.frames.empty())
    throw Error(ErrorKind::InvalidArgument,
                "the run has no animation (neither a source sequence, --s1 with several frames, nor interpolated "
                "frames, --frames)");
  anim.rest = t.T1;
  anim.rest.V = t.frames.front();  // the path's first frame is T0
  anim.frames = t.frames;
  return anim;
}

Animation read_run_animation(const fs::path& run_dir, int target) {
  const fs::path metrics_path = run_dir / "metrics.json";
  std::ifstream in(metrics_path);
  if (!fs::is_directory(run_dir) || !in)
    throw Error(ErrorKind::FileNotFound, run_dir.string() + ": not a run folder of cagex run (no metrics.json)");
  nlohmann::json m;
  try {
    m = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::ParseError, metrics_path.string() + ": " + e.what());
  }
  if (!m.contains("outputs") || !m["outputs"].is_array())
    throw Error(ErrorKind::ParseError, metrics_path.string() + ": no 'outputs' list");
  const int targets = m.contains("targets") && m["targets"].is_array() ? static_cast<int>(m["targets"].size()) : 1;
  if (target < 0 || target >= std::max(1, targets))
    throw Error(ErrorKind::InvalidArgument, run_dir.string() + ": target " + std::to_string(target) +
                                                " does not exist (the run has " + std::to_string(targets) + ")");
  // project.h's output_file_names: "_k" after the stem with several targets.
  const std::string tag = targets > 1 ? "_" + std::to_string(target) : std::string();
  std::vector<std::string> sequence, path;
  std::string rest;
  for (const auto& o : m["outputs"]) {
    if (!o.is_string()) continue;
    const std::string name = o.get<std::string>();
    const std::string stem = fs::path(name).stem().string();
    auto is_frame = [&](const std::string& prefix) {
      const std::string p = prefix + tag + "_";
      return stem.rfind(p, 0) == 0 && stem.size() > p.size() &&
             stem.find_first_not_of("0123456789", p.size()) == std::string::npos;
    };
    if (is_frame("sequence")) sequence.push_back(name);
    else if (is_frame("frame")) path.push_back(name);
    else if (stem == "T0" + tag) rest = name;
  }
  // The names sort in frame order (zero-padded); they are listed in order too.
  Animation anim;
  std::vector<std::string>* frames = nullptr;
  if (!sequence.empty()) {
    if (rest.empty()) throw Error(ErrorKind::ParseError, metrics_path.string() + ": a sequence run without its T0 file");
    anim.rest = read_mesh(run_dir / rest);
    frames = &sequence;
  } else if (!path.empty()) {
    anim.rest = read_mesh(run_dir / path.front());  // the path's first frame is T0
    frames = &path;
  } else {
    throw Error(ErrorKind::InvalidArgument,
                run_dir.string() + ": the run has no animation (neither a source sequence, --s1 with several frames, "
                                   "nor interpolated frames, --frames)");
  }
  for (const std::string& name : *frames) {
    const SurfaceMesh f = read_mesh(run_dir / name);
    if (f.num_vertices() != anim.rest.num_vertices())
      throw Error(ErrorKind::Mismatch, (run_dir / name).string() + ": has " + std::to_string(f.num_vertices()) +
                                           " vertices, the rest mesh " + std::to_string(anim.rest.num_vertices()));
    anim.frames.push_back(f.V);
  }
  return anim;
}

}  // namespace cagex
