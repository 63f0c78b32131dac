// Studies: many configurations of one transfer (coordinate kind x cage x
// regulariser x weight), run with what they share computed once, measured,
// ranked, and one configuration recommended (issue 13, `cagex study`).
//
// Every configuration is a PipelineParams: a base (the command line's or the
// study file's run options) with the axis values set through the parameter
// table (parameters.h), so an axis value means what the same option means for
// `cagex run`. StudyCache keeps the alignment, each cage, each coordinate
// matrix (per cage and kind, of S0 and of every T0) and the detail
// optimiser's factorisation of every T0; run_pipeline(inputs, params, cache)
// is run_pipeline with those looked up, so only the fit, the transfer and what
// follows it are computed per configuration, and its result equals
// run_pipeline(inputs, params) bit for bit.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cagex/pipeline/parameters.h"
#include "cagex/pipeline/pipeline.h"

namespace cagex {

// ---- What configurations share.

// Results of stages kept by key. The key is made from the parameter table:
// every parameter of the stage and of the stages before it (so two
// configurations share a cage exactly when their alignment and cage
// parameters agree), plus which mesh ("source", "target 0", ...). One cache
// serves one PipelineInputs only: it does not look at the meshes.
class StudyCache {
 public:
  // The value kept under (stage, key), made by make() the first time.
  template <class T>
  std::shared_ptr<const T> get(const std::string& stage, const std::string& key,
                               const std::function<std::shared_ptr<const T>()>& make) {
    const std::string full = stage + "\n" + key;
    auto it = entries_.find(full);
    Count& c = count(stage);
    if (it != entries_.end()) {
      ++c.reused;
      return std::static_pointer_cast<const T>(it->second);
    }
    std::shared_ptr<const T> value = make();
    ++c.computed;
    entries_.emplace(full, value);
    return value;
  }
  // The value kept under (stage, key), or null; not counted as a reuse.
  template <class T>
  std::shared_ptr<const T> find(const std::string& stage, const std::string& key) const {
    auto it = entries_.find(stage + "\n" + key);
    return it == entries_.end() ? nullptr : std::static_pointer_cast<const T>(it->second);
  }
  // How often each stage was computed and reused, in first-use order.
  struct Count {
    std::string stage;
    int computed = 0;
    int reused = 0;
  };
  const std::vector<Count>& counts() const { return counts_; }
  void clear() {
    entries_.clear();
    counts_.clear();
  }

 private:
  Count& count(const std::string& stage);
  std::map<std::string, std::shared_ptr<const void>> entries_;
  std::vector<Count> counts_;
};

// The cache key of a stage: every parameter of the stages up to and
// including `last` (parameter table order), as JSON text.
std::string stage_key(const PipelineParams& params, ParameterStage last);

// run_pipeline with the alignment ("align"), the cage ("cage"), the
// coordinates ("coordinates") and the detail optimiser ("detail_factorisation")
// taken from cache. Source sequences are not shared (Error(InvalidArgument)).
PipelineResult run_pipeline(const PipelineInputs& inputs, const PipelineParams& params, StudyCache& cache,
                            Progress* progress = nullptr);

// ---- Cross-validated fit residual (leave-some-out over source vertices).

// Spatial folds: the aligned S0's bounding box is cut into cells
// (cells_per_axis^3); the non-empty cells, in a fixed pseudo-random order,
// each go whole to the fold with the fewest vertices so far. A fold thus holds
// out whole regions (a hoof, an ear), which a cage with many vertices can
// follow only by overfitting the rest. Returns the fold of every vertex
// (0 .. folds-1). Throws Error(InvalidArgument) for folds < 2 or fewer
// non-empty cells than folds.
std::vector<int> spatial_folds(const Eigen::MatrixX3d& S0, int folds, int cells_per_axis = 4);

struct CrossValidation {
  int folds = 0;
  // RMS over every vertex, each predicted by the fit of the fold that held it
  // out, of |f(V_fold) - P_s1|, over S1's bounding-box diagonal (the same
  // normalisation as FitResult::residual_relative).
  double residual_relative = 0.0;
  std::vector<double> fold_residual_relative;  // per fold, over its held-out vertices
  std::vector<int> fold_size;                  // held-out vertices per fold
  std::vector<Eigen::MatrixX3d> fold_cages;    // per fold, the cage fitted without it
};

// k-fold cross-validation of the cage fit (paper Eq. 4 with options): for
// each fold, fit on the other folds' vertices (their rows of coords_s0) and
// predict the held-out ones through the transfer (transfer.h: the Green face
// term included). fold: spatial_folds(S0, k).
CrossValidation cross_validate_fit(const CageCoordinates& coords_s0, const Cage& rest_cage,
                                   const Eigen::MatrixX3d& S0, const Eigen::MatrixX3d& S1,
                                   const FitOptions& options, const std::vector<int>& fold,
                                   Progress* progress = nullptr);

// ---- The grid.

// Axis values as text, as on the command line (empty axis: the base's value).
//   coords:      mvc, gc, hc                        (--coords of cagex run)
//   cage:        box, icosahedron, sphere42, sphere162, joint, custom, and
//                joint:N / custom:N for a vertex budget N (--cage, --cage-vertices)
//   regularizer: linear, affine, tikhonov, smoothness, none (--regularizer)
//   regularize:  weights (--regularize; 0 turns regularisation off, as for cagex run)
struct StudyAxes {
  std::vector<std::string> coords, cage, regularizer, regularize;
};

struct StudyConfig {
  std::string name;  // "gc_joint40_smoothness_0.1": its run folder's name
  std::string label; // "gc, joint:40, smoothness 0.1"
  std::string coords, cage, regularizer, regularize;  // the axis values
  PipelineParams params;  // out: empty (the caller sets the run folder)
  // The base's cage correction (the window's cage editing) is kept only by a
  // configuration whose cage is the base's own (the same cage options): the
  // offsets were made on that cage's vertices and mean nothing on another.
  bool cage_corrected = false;
};

// Every combination, the cage varying slowest and the weight fastest (cage,
// coordinates, regulariser, weight), so that configurations sharing a cage
// and a coordinate matrix are neighbours. Throws Error(InvalidArgument) naming the
// option and the value: "--cage: 'ball' is not one of joint, custom, ...".
std::vector<StudyConfig> study_configurations(const PipelineParams& base, const StudyAxes& axes);

// A study file: a project file (project.h) with a "study" object holding the
// axes as lists ({"coords": ["mvc", "gc"], "cage": ["box", "joint:40"],
// "regularizer": ["linear"], "regularize": [0.03, 0.1]}) and optionally
// "folds". Paths relative to the file. A project file without "study" is
// read as a study of no axes (the command line gives them).
struct StudySpec {
  PipelineParams base;
  StudyAxes axes;
  int folds = 5;
};
StudySpec read_study_file(const std::filesystem::path& path);

// ---- Measures, ranking, recommendation.

struct StudyMeasures {
  double cv_residual_relative = 0.0;   // CrossValidation::residual_relative
  double fit_residual_relative = 0.0;  // in-sample (FitResult::residual_relative)
  // Mean over T1's faces (all targets) of the conformal distortion
  // sigma_1 / sigma_2 against T0 (distortion.h), 1 = angles kept.
  double conformal_distortion_mean = 1.0;
  int inverted_faces = 0;                   // of T1, summed over the targets
  int deformed_cage_self_intersections = 0; // pairs (-1: not a manifold, counted as a problem)
  int outside_points = 0;                   // source and every target
  int cage_vertices = 0;
  std::optional<double> error_rms;  // T1 against the reference (mean over the targets that have one)
  // The same with the mean offset of T1 to the reference removed (a
  // translation of the whole answer: ReferenceError::rms_offset_removed).
  std::optional<double> error_rms_offset_removed;
  // Problems: folded faces of T1, a self-intersecting deformed cage, points
  // outside the cage (0 .. 3).
  int problems() const;
};
StudyMeasures study_measures(const PipelineInputs& inputs, const PipelineResult& result,
                             const CrossValidation& cv);

struct StudyEntry {
  StudyConfig config;
  StudyMeasures measures;  // meaningless when failed()
  int rank = 0;  // 1 = recommended
  double seconds = 0.0;  // this configuration's own work (the shared stages counted where first made)
  // Why the configuration failed (one line: the error's message), empty when
  // it ran. A failed configuration is ranked after every one that ran.
  std::string error;
  bool failed() const { return !error.empty(); }
};

// The ranking rule (README, "cagex study"): configurations that ran before
// failed ones; fewer problems first; then, when every configuration that ran
// has a reference, the error to it with the mean offset removed (then the raw
// RMS error), else the cross-validated fit residual; then the conformal
// distortion; then fewer cage vertices; then the grid order. Sets rank and
// returns the entries sorted by it.
std::vector<StudyEntry> rank_study(std::vector<StudyEntry> entries);

// One sentence for the best-ranked entry of a ranked list:
// "Use gc with joint:40 and smoothness 0.1: lowest cross-validated fit
// residual (0.0123 of S1's diagonal), no folded faces, ...".
std::string study_recommendation(const std::vector<StudyEntry>& ranked);

struct StudyResult {
  std::vector<StudyEntry> ranked;  // rank order (failed configurations last)
  int failed = 0;                  // configurations that failed
  std::string recommendation;
  // With a reference: what the rule picks when the errors are not looked at
  // (what a user without the answer would be told), the configuration with
  // the lowest offset-removed error of the grid (problems or not), and the one
  // the raw RMS error would rank first (problems first, as the rule).
  std::optional<StudyEntry> without_reference, lowest_error, by_raw_error;
  std::string recommendation_without_reference;
  std::vector<StudyCache::Count> cache_counts;
  int folds = 0;
  bool with_reference = false;
  double seconds = 0.0;  // the whole study, reading excluded
};

struct StudyOptions {
  int folds = 5;
  // Called after each configuration (e.g. to write its run folder); the
  // result is released afterwards.
  std::function<void(const StudyEntry&, const PipelineResult&)> on_result;
  // Called for a configuration that failed (its error set).
  std::function<void(const StudyEntry&)> on_failure;
};

// Runs every configuration through run_pipeline(inputs, params, cache),
// cross-validates its fit, measures and ranks. A configuration that throws
// (run_pipeline, the cross-validation or on_result) is recorded as failed with
// the error's one line, and the others still run; only Error(Cancelled)
// stops the study.
StudyResult run_study(const PipelineInputs& inputs, const std::vector<StudyConfig>& configs,
                      const StudyOptions& options, StudyCache& cache, Progress* progress = nullptr);

// One configuration alone (what a job of a manifest runs): run_pipeline,
// the cross-validation and the measures, as run_study does for it (the same
// numbers: run_pipeline with and without a shared cache agree bit for bit).
// cache: the study's, or null for one of its own. Throws what they throw.
StudyEntry run_study_configuration(const PipelineInputs& inputs, const StudyConfig& config, int folds,
                                   StudyCache* cache, PipelineResult* result = nullptr,
                                   Progress* progress = nullptr);

// The ranking, the recommendations and the comparisons of a set of measured
// (or failed) entries: what run_study returns, without running anything
// (`cagex study --collect` ranks a manifest's finished jobs with it).
StudyResult rank_study_result(std::vector<StudyEntry> entries, int folds);

// A measured entry as JSON (study.json's configurations, a job's job.json) and
// back: the axis values, the measures, the seconds and the error.
nlohmann::json study_entry_json(const StudyEntry& entry);
StudyEntry study_entry_from_json(const nlohmann::json& j);

// Runs work() for one configuration: any error but cancelling (rethrown)
// becomes the configuration's failed entry, its message on one line (out of
// memory included), so that one configuration cannot stop a study.
StudyEntry guarded_study_entry(const StudyConfig& config, const std::function<StudyEntry()>& work);

// study.json: the axes, the rule, every entry's measures and rank (and its run
// folder's name), the recommendation, the cache counts.
nlohmann::json study_json(const StudyResult& result);

}  // namespace cagex
