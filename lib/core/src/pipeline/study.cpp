// Studies (study.h): the grid of configurations from the parameter table,
// the shared stages, the cross-validated fit residual, the measures, the
// ranking rule and its recommendation.
#include "cagex/pipeline/study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>

#include "cagex/mesh/error.h"
#include "cagex/pipeline/parameters.h"
#include "cagex/pipeline/project.h"
#include "cagex/quality/distortion.h"

namespace cagex {

namespace fs = std::filesystem;
using nlohmann::json;

StudyCache::Count& StudyCache::count(const std::string& stage) {
  for (Count& c : counts_)
    if (c.stage == stage) return c;
  counts_.push_back({stage, 0, 0});
  return counts_.back();
}

std::string stage_key(const PipelineParams& params, ParameterStage last) {
  json j = json::object();
  for (const ParameterInfo& p : parameter_table())
    if (static_cast<int>(p.stage) <= static_cast<int>(last)) j[p.key] = p.get(params);
  return j.dump();
}

// ---- Cross-validation.

std::vector<int> spatial_folds(const Eigen::MatrixX3d& S0, int folds, int cells_per_axis) {
  if (folds < 2) throw Error(ErrorKind::InvalidArgument, "cross-validation: " + std::to_string(folds) +
                                                              " folds; at least 2 are needed");
  if (cells_per_axis < 1) throw Error(ErrorKind::InvalidArgument, "cross-validation: no cells");
  const int n = static_cast<int>(S0.rows());
  const Eigen::RowVector3d lo = S0.colwise().minCoeff(), hi = S0.colwise().maxCoeff();
  const Eigen::RowVector3d extent = (hi - lo).cwiseMax(1e-300);
  std::vector<int> cell(n);
  for (int i = 0; i < n; ++i) {
    int c = 0;
    for (int a = 0; a < 3; ++a) {
      int k = static_cast<int>(std::floor((S0(i, a) - lo(a)) / extent(a) * cells_per_axis));
      k = std::clamp(k, 0, cells_per_axis - 1);
      c = c * cells_per_axis + k;
    }
    cell[i] = c;
  }
  const int num_cells = cells_per_axis * cells_per_axis * cells_per_axis;
  std::vector<int> cell_size(num_cells, 0);
  for (int c : cell) ++cell_size[c];
  std::vector<int> order;
  for (int c = 0; c < num_cells; ++c)
    if (cell_size[c] > 0) order.push_back(c);
  if (static_cast<int>(order.size()) < folds)
    throw Error(ErrorKind::InvalidArgument, "cross-validation: the source fills " + std::to_string(order.size()) +
                                                " of its " + std::to_string(num_cells) + " cells, fewer than the " +
                                                std::to_string(folds) + " folds");
  // A fixed pseudo-random order of the cells (the same on every machine:
  // a 64-bit LCG and Fisher-Yates, not std::shuffle, whose result is the
  // library's own).
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (std::size_t i = order.size(); i > 1; --i) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    std::swap(order[i - 1], order[(state >> 33) % i]);
  }
  std::vector<int> fold_of_cell(num_cells, -1), fold_size(folds, 0);
  for (int c : order) {
    const int f = static_cast<int>(std::min_element(fold_size.begin(), fold_size.end()) - fold_size.begin());
    fold_of_cell[c] = f;
    fold_size[f] += cell_size[c];
  }
  std::vector<int> fold(n);
  for (int i = 0; i < n; ++i) fold[i] = fold_of_cell[cell[i]];
  return fold;
}

namespace {

// The rows of c for the points `rows` (ascending).
CageCoordinates rows_of(const CageCoordinates& c, const std::vector<int>& rows) {
  CageCoordinates r;
  r.kind = c.kind;
  r.rest_face_normals = c.rest_face_normals;
  r.phi.resize(static_cast<Eigen::Index>(rows.size()), c.phi.cols());
  r.psi.resize(static_cast<Eigen::Index>(rows.size()), c.psi.cols());
  std::vector<int> position(static_cast<std::size_t>(c.phi.rows()), -1);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Eigen::Index i = static_cast<Eigen::Index>(k);
    r.phi.row(i) = c.phi.row(rows[k]);
    if (c.psi.cols() > 0) r.psi.row(i) = c.psi.row(rows[k]);
    position[static_cast<std::size_t>(rows[k])] = static_cast<int>(k);
  }
  for (int o : c.outside)
    if (position[static_cast<std::size_t>(o)] >= 0) r.outside.push_back(position[static_cast<std::size_t>(o)]);
  return r;
}

Eigen::MatrixX3d rows_of(const Eigen::MatrixX3d& P, const std::vector<int>& rows) {
  Eigen::MatrixX3d r(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t k = 0; k < rows.size(); ++k) r.row(static_cast<Eigen::Index>(k)) = P.row(rows[k]);
  return r;
}

double diagonal(const Eigen::MatrixX3d& P) {
  return P.rows() ? (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm() : 0.0;
}

}  // namespace

CrossValidation cross_validate_fit(const CageCoordinates& coords_s0, const Cage& rest_cage,
                                   const Eigen::MatrixX3d& S0, const Eigen::MatrixX3d& S1,
                                   const FitOptions& options, const std::vector<int>& fold, Progress* progress) {
  const int n = static_cast<int>(S0.rows());
  if (S1.rows() != n || static_cast<int>(fold.size()) != n || coords_s0.phi.rows() != n)
    throw Error(ErrorKind::Mismatch, "cross-validation: S0 has " + std::to_string(n) + " vertices, S1 " +
                                         std::to_string(S1.rows()) + ", the folds " + std::to_string(fold.size()) +
                                         ", the coordinates " + std::to_string(coords_s0.phi.rows()));
  CrossValidation cv;
  cv.folds = fold.empty() ? 0 : *std::max_element(fold.begin(), fold.end()) + 1;
  const double diag = diagonal(S1);
  double sum2 = 0.0;
  for (int f = 0; f < cv.folds; ++f) {
    check_cancelled(progress, "cross-validation");
    std::vector<int> train, held;
    for (int i = 0; i < n; ++i) (fold[i] == f ? held : train).push_back(i);
    if (held.empty() || train.empty())
      throw Error(ErrorKind::InvalidArgument, "cross-validation: fold " + std::to_string(f) + " holds out " +
                                                  std::to_string(held.size()) + " of " + std::to_string(n) +
                                                  " vertices");
    const CageCoordinates ct = rows_of(coords_s0, train);
    const Eigen::MatrixX3d S0t = rows_of(S0, train);
    const FitResult fit = fit_cage(ct, rest_cage, S0t, rows_of(S1, train), options);
    const Eigen::MatrixX3d predicted = transfer(rows_of(coords_s0, held), rest_cage, fit.deformed_cage_V);
    const double fold2 = (predicted - rows_of(S1, held)).rowwise().squaredNorm().sum();
    sum2 += fold2;
    cv.fold_size.push_back(static_cast<int>(held.size()));
    cv.fold_residual_relative.push_back(std::sqrt(fold2 / static_cast<double>(held.size())) / diag);
    cv.fold_cages.push_back(fit.deformed_cage_V);
  }
  cv.residual_relative = n ? std::sqrt(sum2 / n) / diag : 0.0;
  return cv;
}

// ---- The grid.

namespace {

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

void no_repeats(const std::vector<std::string>& values, const std::string& option) {
  std::set<std::string> seen;
  for (const std::string& v : values)
    if (!seen.insert(v).second)
      throw Error(ErrorKind::InvalidArgument, option + ": '" + v + "' is given twice");
}

}  // namespace

std::vector<StudyConfig> study_configurations(const PipelineParams& base, const StudyAxes& axes_in) {
  StudyAxes axes = axes_in;
  // An empty axis: the base's own value, spelled as the option would be.
  if (axes.coords.empty()) axes.coords = {to_string(base.coords)};
  if (axes.cage.empty()) {
    if (base.cage.kind == CageKind::File)
      throw Error(ErrorKind::InvalidArgument, "--cage: a study compares generated cages; a cage file is not an axis value");
    std::string c = to_string(base.cage.kind);
    if (base.cage.kind == CageKind::Joint || base.cage.kind == CageKind::Custom)
      c += ":" + std::to_string(base.cage.vertex_budget);
    axes.cage = {c};
  }
  if (axes.regularizer.empty()) axes.regularizer = {to_string(base.fit.regularizer)};
  if (axes.regularize.empty()) axes.regularize = {number_text(base.fit.weight)};
  no_repeats(axes.coords, "--coords");
  no_repeats(axes.cage, "--cage");
  no_repeats(axes.regularizer, "--regularizer");
  no_repeats(axes.regularize, "--regularize");

  // Each value is checked once, through the parameter table, before any
  // configuration is made: a bad value is one error naming it.
  PipelineParams probe = base;
  for (const std::string& v : axes.coords) set_parameter_text(probe, "coordinates.kind", v, "--coords");
  struct CageValue {
    std::string text, kind, budget;
  };
  std::vector<CageValue> cages;
  for (const std::string& v : axes.cage) {
    CageValue c{v, v, ""};
    const std::size_t colon = v.find(':');
    if (colon != std::string::npos) {
      c.kind = v.substr(0, colon);
      c.budget = v.substr(colon + 1);
    }
    if (c.kind == "file")
      throw Error(ErrorKind::InvalidArgument, "--cage: '" + v + "': a study compares generated cages, not files");
    try {
      set_parameter_text(probe, "cage.kind", c.kind, "--cage");
      if (!c.budget.empty()) {
        if (probe.cage.kind != CageKind::Joint && probe.cage.kind != CageKind::Custom)
          throw Error(ErrorKind::InvalidArgument,
                      "--cage: '" + v + "': only joint and custom cages take a vertex budget (KIND:N)");
        set_parameter_text(probe, "cage.vertices", c.budget, "--cage");
      }
    } catch (const Error& e) {
      const std::string what = e.what();
      // The table's message names the key; say which axis value it was.
      throw Error(e.kind(), what.find("'" + v + "'") != std::string::npos ? what : what + " (in '" + v + "')");
    }
    cages.push_back(c);
  }
  for (const std::string& v : axes.regularizer) set_parameter_text(probe, "fit.regularizer", v, "--regularizer");
  for (const std::string& v : axes.regularize) set_parameter_text(probe, "fit.weight", v, "--regularize");

  std::vector<StudyConfig> out;
  for (const CageValue& cage : cages)
    for (const std::string& coords : axes.coords)
      for (const std::string& reg : axes.regularizer)
        for (const std::string& weight : axes.regularize) {
          StudyConfig c;
          c.params = base;
          c.params.out.clear();
          set_parameter_text(c.params, "coordinates.kind", coords, "--coords");
          set_parameter_text(c.params, "cage.kind", cage.kind, "--cage");
          if (!cage.budget.empty()) set_parameter_text(c.params, "cage.vertices", cage.budget, "--cage");
          set_parameter_text(c.params, "fit.regularizer", reg, "--regularizer");
          set_parameter_text(c.params, "fit.weight", weight, "--regularize");
          // As for cagex run: --regularize 0 means no regulariser.
          if (c.params.fit.weight == 0.0) c.params.fit.regularizer = Regularizer::None;
          // The correction was made on the base's cage: another cage runs without it.
          const CageOptions& a = c.params.cage;
          const CageOptions& b = base.cage;
          if (a.kind != b.kind || a.vertex_budget != b.vertex_budget || a.margin != b.margin || a.file != b.file)
            c.params.cage_correction.clear();
          c.cage_corrected = !c.params.cage_correction.empty();
          c.coords = coords;
          c.cage = cage.text;
          c.regularizer = reg;
          c.regularize = number_text(c.params.fit.weight);
          std::string cage_name = cage.kind + cage.budget;
          c.name = coords + "_" + cage_name + "_" + reg + "_" + c.regularize;
          c.label = coords + ", " + cage.text + ", " + reg + " " + c.regularize;
          out.push_back(std::move(c));
        }
  return out;
}

StudySpec read_study_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw Error(ErrorKind::FileNotFound, path.string() + ": no such study file");
  std::ifstream in(path);
  if (!in) throw Error(ErrorKind::IoError, path.string() + ": cannot open");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw Error(ErrorKind::ParseError, path.string() + ": " + e.what());
  }
  if (!j.is_object()) throw Error(ErrorKind::ParseError, path.string() + ": a study file is a JSON object");
  if (j.contains("study") && !j.at("study").is_object())
    throw Error(ErrorKind::ParseError, path.string() + ": study: an object of axes expected");
  // Without "study": a plain project file (the axes come from elsewhere).
  const json axes = j.contains("study") ? j.at("study") : json::object();
  j.erase("study");
  StudySpec spec;
  spec.base = project_from_json(j, fs::absolute(path).parent_path(), path.string());
  for (auto it = axes.begin(); it != axes.end(); ++it) {
    const std::string& key = it.key();
    if (key == "folds") {
      if (!it->is_number_integer() || it->get<int>() < 2)
        throw Error(ErrorKind::ParseError, path.string() + ": study.folds: a whole number of at least 2 expected");
      spec.folds = it->get<int>();
      continue;
    }
    std::vector<std::string>* axis = key == "coords"        ? &spec.axes.coords
                                     : key == "cage"        ? &spec.axes.cage
                                     : key == "regularizer" ? &spec.axes.regularizer
                                     : key == "regularize"  ? &spec.axes.regularize
                                                            : nullptr;
    if (!axis)
      throw Error(ErrorKind::ParseError, path.string() + ": study." + key +
                                             ": unknown axis (coords, cage, regularizer, regularize, folds)");
    if (!it->is_array()) throw Error(ErrorKind::ParseError, path.string() + ": study." + key + ": a list expected");
    for (const json& v : *it) {
      if (v.is_string()) axis->push_back(v.get<std::string>());
      else if (v.is_number()) axis->push_back(number_text(v.get<double>()));
      else throw Error(ErrorKind::ParseError, path.string() + ": study." + key + ": " + v.dump() +
                                                  " is not a name or a number");
    }
  }
  return spec;
}

// ---- Measures and ranking.

int StudyMeasures::problems() const {
  return (inverted_faces > 0) + (deformed_cage_self_intersections != 0) + (outside_points > 0);
}

StudyMeasures study_measures(const PipelineInputs& in, const PipelineResult& r, const CrossValidation& cv) {
  StudyMeasures m;
  m.cv_residual_relative = cv.residual_relative;
  m.fit_residual_relative = r.fit.residual_relative;
  m.cage_vertices = r.cage.num_vertices();
  m.outside_points = 0;
  for (int o : r.cage_report.outside) m.outside_points += o;
  double distortion = 0.0, error = 0.0, error_offset = 0.0;
  long faces = 0;
  int with_reference = 0;
  for (std::size_t k = 0; k < r.targets.size(); ++k) {
    const TargetResult& t = r.targets[k];
    m.inverted_faces += t.check.inverted_faces;
    if (t.check.deformed_cage_self_intersections < 0) m.deformed_cage_self_intersections = -1;
    else if (m.deformed_cage_self_intersections >= 0)
      m.deformed_cage_self_intersections = std::max(m.deformed_cage_self_intersections,
                                                    t.check.deformed_cage_self_intersections);
    const Eigen::VectorXd d = conformal_distortion(in.t0[k], t.T1);
    distortion += d.sum();
    faces += d.size();
    if (t.error) {
      error += t.error->rms;
      error_offset += t.error->rms_offset_removed;
      ++with_reference;
    }
  }
  m.conformal_distortion_mean = faces ? distortion / static_cast<double>(faces) : 1.0;
  if (with_reference > 0) {
    m.error_rms = error / with_reference;
    m.error_rms_offset_removed = error_offset / with_reference;
  }
  return m;
}

namespace {

// Every configuration that ran has a reference error (failed ones have no measures).
bool all_have_reference(const std::vector<StudyEntry>& e) {
  bool any = false;
  for (const StudyEntry& x : e) {
    if (x.failed()) continue;
    if (!x.measures.error_rms || !x.measures.error_rms_offset_removed) return false;
    any = true;
  }
  return any;
}

int count_failed(const std::vector<StudyEntry>& e) {
  return static_cast<int>(std::count_if(e.begin(), e.end(), [](const StudyEntry& x) { return x.failed(); }));
}

std::vector<StudyEntry> rank_by(std::vector<StudyEntry> entries, bool by_error, bool offset_removed) {
  std::vector<std::size_t> order(entries.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (entries[a].failed() != entries[b].failed()) return entries[b].failed();
    if (entries[a].failed()) return false;  // failed ones keep the grid order
    const StudyMeasures& x = entries[a].measures;
    const StudyMeasures& y = entries[b].measures;
    if (x.problems() != y.problems()) return x.problems() < y.problems();
    if (by_error) {
      const double px = offset_removed ? *x.error_rms_offset_removed : *x.error_rms;
      const double py = offset_removed ? *y.error_rms_offset_removed : *y.error_rms;
      if (px != py) return px < py;
      if (*x.error_rms != *y.error_rms) return *x.error_rms < *y.error_rms;
    } else if (x.cv_residual_relative != y.cv_residual_relative) {
      return x.cv_residual_relative < y.cv_residual_relative;
    }
    if (x.conformal_distortion_mean != y.conformal_distortion_mean)
      return x.conformal_distortion_mean < y.conformal_distortion_mean;
    return x.cage_vertices < y.cage_vertices;
  });
  std::vector<StudyEntry> ranked;
  ranked.reserve(entries.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    ranked.push_back(std::move(entries[order[i]]));
    ranked.back().rank = static_cast<int>(i + 1);
  }
  return ranked;
}

}  // namespace

std::vector<StudyEntry> rank_study(std::vector<StudyEntry> entries) {
  const bool by_error = all_have_reference(entries);
  return rank_by(std::move(entries), by_error, true);
}

std::string study_recommendation(const std::vector<StudyEntry>& ranked) {
  if (ranked.empty()) return "No configuration ran.";
  const int failed = count_failed(ranked);
  const int total = static_cast<int>(ranked.size());
  if (failed == total)
    return "No configuration ran: all " + std::to_string(total) + " failed (" + ranked.front().config.label + ": " +
           ranked.front().error + ").";
  const StudyEntry& best = ranked.front();
  const StudyMeasures& m = best.measures;
  const bool by_error = all_have_reference(ranked);
  const StudyConfig& c = best.config;
  std::ostringstream os;
  os.precision(3);
  os << "Use " << c.coords << " with " << c.cage << " and " << c.regularizer << " " << c.regularize << ": ";
  const int ran = total - failed;
  const int clean = static_cast<int>(std::count_if(ranked.begin(), ranked.end(), [](const StudyEntry& e) {
    return !e.failed() && e.measures.problems() == 0;
  }));
  if (by_error)
    os << "lowest error to the reference with the mean offset removed (" << *m.error_rms_offset_removed
       << " of the reference's diagonal; " << *m.error_rms << " with the offset)";
  else
    os << "lowest cross-validated fit residual (" << m.cv_residual_relative << " of S1's diagonal)";
  const std::string of_ran = failed ? " that ran" : "";
  if (m.problems() == 0) {
    os << (ran == 1 ? " (the only configuration" + of_ran + ")"
           : clean == ran ? " of all " + std::to_string(ran) + " configurations" + of_ran
                          : " of the " + std::to_string(clean) + " of " + std::to_string(ran) +
                                " configurations" + of_ran + " without problems")
       << ", no folded faces, no deformed-cage self-intersection, no points outside";
  } else {
    os << " among the configurations with the fewest problems (every one has some): ";
    std::vector<std::string> p;
    p.push_back(m.inverted_faces > 0 ? std::to_string(m.inverted_faces) + " folded faces of T1" : "no folded faces");
    p.push_back(m.deformed_cage_self_intersections > 0
                    ? "the deformed cage intersects itself (" + std::to_string(m.deformed_cage_self_intersections) +
                          " pairs)"
                    : m.deformed_cage_self_intersections < 0 ? "the deformed cage is not a manifold"
                                                             : "no deformed-cage self-intersection");
    p.push_back(m.outside_points > 0 ? std::to_string(m.outside_points) + " points outside the cage"
                                     : "no points outside");
    for (std::size_t i = 0; i < p.size(); ++i) os << (i ? ", " : "") << p[i];
  }
  if (failed) os << "; " << failed << " of " << total << " configurations failed (listed last)";
  os << ".";
  return os.str();
}

// ---- The study.

StudyEntry run_study_configuration(const PipelineInputs& in, const StudyConfig& c, int folds, StudyCache* cache,
                                   PipelineResult* result_out, Progress* progress) {
  const auto t0 = std::chrono::steady_clock::now();
  StudyEntry e;
  e.config = c;
  // Without a cache (a job alone) one of its own, so that the
  // cross-validation takes the pipeline's coordinates of the source instead
  // of computing them again (the results are the same bit for bit).
  StudyCache own;
  StudyCache& used = cache ? *cache : own;
  const PipelineResult r = run_pipeline(in, c.params, used, nullptr);
  // The source's coordinates of this cage and kind: the pipeline's own (kept
  // in the cache under the same key).
  std::shared_ptr<const CageCoordinates> cs =
      used.find<CageCoordinates>("coordinates", stage_key(c.params, ParameterStage::Coordinates) + "\nsource");
  if (!cs)
    cs = std::make_shared<const CageCoordinates>(
        compute_coordinates(c.params.coords, r.S0_aligned.V, r.cage, c.params.coord_options));
  const std::vector<int> fold = spatial_folds(r.S0_aligned.V, folds);
  const CrossValidation cv =
      cross_validate_fit(*cs, r.cage, r.S0_aligned.V, r.S1_aligned.V, c.params.fit, fold, progress);
  e.measures = study_measures(in, r, cv);
  e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (result_out) *result_out = r;
  return e;
}

namespace {

// An error as one line (the messages are one line; a stray newline is not
// allowed to break a table row or the job file).
std::string one_line(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return s;
}

}  // namespace

StudyEntry guarded_study_entry(const StudyConfig& config, const std::function<StudyEntry()>& work) {
  StudyEntry e;
  try {
    return work();
  } catch (const Error& err) {
    if (err.kind() == ErrorKind::Cancelled) throw;
    e.error = one_line(err.what());
  } catch (const std::bad_alloc&) {
    e.error = "out of memory";
  } catch (const std::exception& err) {
    e.error = one_line(err.what());
  }
  e.config = config;
  return e;
}

StudyResult run_study(const PipelineInputs& in, const std::vector<StudyConfig>& configs, const StudyOptions& options,
                      StudyCache& cache, Progress* progress) {
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<StudyEntry> entries;
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const StudyConfig& c = configs[i];
    report(progress, "study", static_cast<double>(i) / static_cast<double>(configs.size()));
    check_cancelled(progress, "study");
    const auto t0 = std::chrono::steady_clock::now();
    StudyEntry e = guarded_study_entry(c, [&] {
      PipelineResult r;
      StudyEntry done = run_study_configuration(in, c, options.folds, &cache, &r, progress);
      if (options.on_result) options.on_result(done, r);
      return done;
    });
    if (e.failed()) {
      e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (options.on_failure) options.on_failure(e);
    }
    entries.push_back(std::move(e));
  }
  StudyResult res = rank_study_result(std::move(entries), options.folds);
  res.cache_counts = cache.counts();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  report(progress, "study", 1.0);
  return res;
}

StudyResult rank_study_result(std::vector<StudyEntry> entries, int folds) {
  StudyResult res;
  res.folds = folds;
  res.failed = count_failed(entries);
  res.with_reference = all_have_reference(entries);
  res.ranked = rank_study(entries);
  res.recommendation = study_recommendation(res.ranked);
  if (res.with_reference && res.failed < static_cast<int>(entries.size())) {
    std::vector<StudyEntry> blind = entries;
    for (StudyEntry& e : blind) {
      e.measures.error_rms.reset();
      e.measures.error_rms_offset_removed.reset();
    }
    blind = rank_study(std::move(blind));
    res.recommendation_without_reference = study_recommendation(blind);
    const std::vector<StudyEntry> raw = rank_by(entries, true, false);
    const StudyEntry* lowest = nullptr;
    for (const StudyEntry& e : res.ranked) {
      if (e.config.name == blind.front().config.name) res.without_reference = e;
      if (e.config.name == raw.front().config.name) res.by_raw_error = e;
      if (!e.failed() && (!lowest || *e.measures.error_rms_offset_removed < *lowest->measures.error_rms_offset_removed))
        lowest = &e;
    }
    if (lowest) res.lowest_error = *lowest;
  }
  return res;
}

json study_entry_json(const StudyEntry& e) {
  const StudyMeasures& m = e.measures;
  json c = {{"rank", e.rank},
            {"name", e.config.name},
            {"label", e.config.label},
            {"coords", e.config.coords},
            {"cage", e.config.cage},
            {"regularizer", e.config.regularizer},
            {"regularize", e.config.params.fit.weight},
            {"seconds", e.seconds},
            {"cage_correction", e.config.cage_corrected}};
  if (e.failed()) {
    c["status"] = "failed";
    c["error"] = e.error;
    return c;
  }
  c["status"] = "ok";
  c["cv_residual_relative"] = m.cv_residual_relative;
  c["fit_residual_relative"] = m.fit_residual_relative;
  c["conformal_distortion_mean"] = m.conformal_distortion_mean;
  c["inverted_faces"] = m.inverted_faces;
  c["deformed_cage_self_intersections"] = m.deformed_cage_self_intersections;
  c["outside_points"] = m.outside_points;
  c["cage_vertices"] = m.cage_vertices;
  c["problems"] = m.problems();
  c["error_rms"] = m.error_rms ? json(*m.error_rms) : json(nullptr);
  c["error_rms_offset_removed"] = m.error_rms_offset_removed ? json(*m.error_rms_offset_removed) : json(nullptr);
  return c;
}

StudyEntry study_entry_from_json(const json& j) {
  StudyEntry e;
  try {
    e.rank = j.value("rank", 0);
    e.config.name = j.at("name").get<std::string>();
    e.config.label = j.at("label").get<std::string>();
    e.config.coords = j.at("coords").get<std::string>();
    e.config.cage = j.at("cage").get<std::string>();
    e.config.regularizer = j.at("regularizer").get<std::string>();
    e.config.params.fit.weight = j.at("regularize").get<double>();
    e.config.regularize = number_text(e.config.params.fit.weight);
    e.seconds = j.value("seconds", 0.0);
    e.config.cage_corrected = j.value("cage_correction", false);
    if (j.value("status", std::string("ok")) == "failed") {
      e.error = j.at("error").get<std::string>();
      if (e.error.empty()) e.error = "failed";
      return e;
    }
    StudyMeasures& m = e.measures;
    m.cv_residual_relative = j.at("cv_residual_relative").get<double>();
    m.fit_residual_relative = j.at("fit_residual_relative").get<double>();
    m.conformal_distortion_mean = j.at("conformal_distortion_mean").get<double>();
    m.inverted_faces = j.at("inverted_faces").get<int>();
    m.deformed_cage_self_intersections = j.at("deformed_cage_self_intersections").get<int>();
    m.outside_points = j.at("outside_points").get<int>();
    m.cage_vertices = j.at("cage_vertices").get<int>();
    if (j.contains("error_rms") && !j.at("error_rms").is_null()) m.error_rms = j.at("error_rms").get<double>();
    if (j.contains("error_rms_offset_removed") && !j.at("error_rms_offset_removed").is_null())
      m.error_rms_offset_removed = j.at("error_rms_offset_removed").get<double>();
  } catch (const json::exception& x) {
    throw Error(ErrorKind::ParseError, std::string("a study configuration: ") + x.what());
  }
  return e;
}

json study_json(const StudyResult& r) {
  json j;
  j["recommendation"] = r.recommendation;
  j["rule"] =
      "configurations that ran before failed ones; fewer problems first (folded faces of T1, deformed-cage "
      "self-intersection, points outside); then " +
      std::string(r.with_reference ? "the RMS error of T1 to the reference with the mean offset removed (then the raw RMS error)"
                                   : "the cross-validated fit residual") +
      "; then the mean conformal distortion of T1; then fewer cage vertices";
  j["ranked_by"] = r.with_reference ? "error_rms_offset_removed" : "cv_residual_relative";
  j["folds"] = r.folds;
  j["seconds"] = r.seconds;
  j["failed"] = r.failed;
  j["configurations"] = json::array();
  for (const StudyEntry& e : r.ranked) j["configurations"].push_back(study_entry_json(e));
  auto brief = [](const StudyEntry& e) {
    return json{{"name", e.config.name},
                {"label", e.config.label},
                {"rank", e.rank},
                {"error_rms", *e.measures.error_rms},
                {"error_rms_offset_removed", *e.measures.error_rms_offset_removed},
                {"cv_residual_relative", e.measures.cv_residual_relative},
                {"problems", e.measures.problems()}};
  };
  if (r.without_reference) {
    j["without_reference"] = brief(*r.without_reference);
    j["without_reference"]["recommendation"] = r.recommendation_without_reference;
  }
  if (r.lowest_error) j["lowest_error"] = brief(*r.lowest_error);
  if (r.by_raw_error) j["by_raw_error"] = brief(*r.by_raw_error);
  j["shared"] = json::array();
  for (const StudyCache::Count& c : r.cache_counts)
    j["shared"].push_back({{"stage", c.stage}, {"computed", c.computed}, {"reused", c.reused}});
  return j;
}

}  // namespace cagex
