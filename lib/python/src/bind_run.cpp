// The parameter table (parameters.h) and the whole run (run_pipeline), with
// the command line's parameter description: one keyword per table key ('.'
// becomes '_': fit.weight -> fit_weight), checked by the table with its
// messages, origin the keyword.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "bindings.h"
#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/parameters.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/pipeline/project.h"
#include "cagex/pipeline/sequence.h"
#include "cagex/mesh/validate.h"
#include "convert.h"

namespace cagex::python {

using namespace pybind11::literals;

namespace {

std::string keyword_of(const std::string& key) {
  std::string k = key;
  std::replace(k.begin(), k.end(), '.', '_');
  return k;
}

const char* type_name(ParameterType t) {
  switch (t) {
    case ParameterType::Bool: return "bool";
    case ParameterType::Int: return "int";
    case ParameterType::Double: return "float";
    case ParameterType::Choice: return "choice";
    case ParameterType::Path: return "path";
    case ParameterType::Matrix: return "matrix";
  }
  return "unknown";
}

py::list table_list() {
  py::list out;
  for (const ParameterInfo& p : parameter_table()) {
    py::dict d;
    d["key"] = p.key;
    d["name"] = keyword_of(p.key);
    d["cli"] = p.cli;
    d["label"] = p.label;
    d["stage"] = to_string(p.stage);
    d["type"] = type_name(p.type);
    if (p.type == ParameterType::Int || p.type == ParameterType::Double) {
      d["minimum"] = p.type == ParameterType::Int ? py::object(py::int_(static_cast<long long>(p.minimum)))
                                                  : py::object(py::float_(p.minimum));
      d["maximum"] = p.type == ParameterType::Int ? py::object(py::int_(static_cast<long long>(p.maximum)))
                                                  : py::object(py::float_(p.maximum));
    } else {
      d["minimum"] = py::none();
      d["maximum"] = py::none();
    }
    d["choices"] = p.choices;
    d["help"] = p.help;
    d["cli_help"] = parameter_help(p);
    d["default"] = to_python(parameter_default(p));
    d["in_panel"] = p.in_panel;
    out.append(d);
  }
  return out;
}

// One keyword value into params, checked by the table. Text is parsed as the
// command line parses its options, so run(detail_omega="nan") and
// --omega nan say the same; a non-finite float goes the same way.
void set_keyword(PipelineParams& params, const std::string& name, py::handle value) {
  const ParameterInfo* info = nullptr;
  for (const ParameterInfo& p : parameter_table())
    if (p.key == name || keyword_of(p.key) == name) info = &p;
  if (!info) throw py::type_error("run() got an unexpected keyword argument '" + name + "'");
  if (py::isinstance<py::str>(value)) {
    set_parameter_text(params, info->key, value.cast<std::string>(), name);
    return;
  }
  if (py::isinstance<py::float_>(value) && !std::isfinite(value.cast<double>())) {
    const double d = value.cast<double>();
    set_parameter_text(params, info->key, std::isnan(d) ? "nan" : (d > 0 ? "inf" : "-inf"), name);
    return;
  }
  nlohmann::json v = to_json(value);
  // Numbers reach the table as doubles, as the command line's text does, so
  // that a refused 0 reads "0.0 is outside ..." from both.
  if ((info->type == ParameterType::Int || info->type == ParameterType::Double) && v.is_number())
    v = v.get<double>();
  set_parameter(params, info->key, v, name);
}

bool is_path(py::handle h) {
  return py::isinstance<py::str>(h) || py::isinstance(h, py::module_::import("os").attr("PathLike"));
}

std::filesystem::path as_path(py::handle h) {
  return py::module_::import("os").attr("fspath")(h).cast<std::string>();
}

std::vector<py::object> as_list(py::handle h) {
  std::vector<py::object> out;
  if (h.is_none()) return out;
  if (is_path(h) || py::isinstance<SurfaceMesh>(h)) {
    out.push_back(py::reinterpret_borrow<py::object>(h));
    return out;
  }
  for (py::handle x : h) out.push_back(py::reinterpret_borrow<py::object>(x));
  return out;
}

// The run and everything it was run with, kept together so that the result
// views (meshes, frames, the cage) stay valid.
struct RunOutput {
  PipelineParams params;
  PipelineResult result;
  double read_seconds = 0;
};

py::dict parameters_dict(const PipelineParams& params) {
  py::dict d;
  for (const ParameterInfo& p : parameter_table()) d[py::str(keyword_of(p.key))] = to_python(p.get(params));
  return d;
}

PipelineParams make_params(const py::dict& keywords) {
  PipelineParams params;
  for (auto [name, value] : keywords) set_keyword(params, name.cast<std::string>(), value);
  // As cagex run: more threads than cores buy nothing.
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  params.coord_options.threads = std::min(params.coord_options.threads, cores);
  return params;
}

// S0, S1, T0 (one or a list), references: paths (read as cagex run reads
// them, with its checks and messages) or Mesh objects.
// s1: one pose, or a whole source sequence (a list: its frames in order):
// paths are taken as `cagex run --s1` takes them (a file, a folder, a printf
// pattern or a glob, expanded by expand_sequence; several concatenated).
PipelineInputs gather_inputs(PipelineParams& params, py::handle s0, py::handle s1_arg, py::handle t0,
                             py::handle reference, py::handle sequence_reference) {
  const std::vector<py::object> targets = as_list(t0), references = as_list(reference), poses = as_list(s1_arg),
                                answers = as_list(sequence_reference);
  if (targets.empty()) throw Error(ErrorKind::InvalidArgument, "run: at least one target t0 is required");
  if (poses.empty()) throw Error(ErrorKind::InvalidArgument, "run: s1 (a pose, or a list of poses) is required");
  bool all_paths = is_path(s0);
  for (const auto& f : poses) all_paths = all_paths && is_path(f);
  for (const auto& t : targets) all_paths = all_paths && is_path(t);
  for (const auto& r : references) all_paths = all_paths && is_path(r);
  for (const auto& r : answers) all_paths = all_paths && is_path(r);
  params.t0.clear();
  params.reference.clear();
  params.sequence_reference.clear();
  params.s1_frames.clear();
  if (all_paths) {
    params.s0 = as_path(s0);
    std::vector<std::string> specs;
    for (const auto& f : poses) specs.push_back(as_path(f).string());
    const std::vector<std::filesystem::path> frames = expand_sequence(specs);
    params.s1 = frames.front();
    if (frames.size() > 1) params.s1_frames = frames;
    for (const auto& t : targets) params.t0.push_back(as_path(t));
    for (const auto& r : references) params.reference.push_back(as_path(r));
    if (!answers.empty()) {
      std::vector<std::string> answer_specs;
      for (const auto& r : answers) answer_specs.push_back(as_path(r).string());
      params.sequence_reference = expand_sequence(answer_specs);
    }
    py::gil_scoped_release release;
    return read_pipeline_inputs(params);
  }
  if (!references.empty() && references.size() != targets.size())
    throw Error(ErrorKind::InvalidArgument, "run: " + std::to_string(references.size()) + " references for " +
                                                std::to_string(targets.size()) +
                                                " targets (give one per target)");
  PipelineInputs in;
  auto take = [](py::handle h, std::filesystem::path& path_out) {
    if (is_path(h)) {
      path_out = as_path(h);
      return read_mesh(path_out);
    }
    path_out.clear();
    return h.cast<SurfaceMesh>();
  };
  in.s0 = take(s0, params.s0);
  const std::string s0_name = params.s0.empty() ? "S0" : params.s0.string();
  for (std::size_t f = 0; f < poses.size(); ++f) {
    std::filesystem::path path;
    SurfaceMesh pose = take(poses[f], path);
    std::string name = path.empty() ? "S1" : path.string();
    if (poses.size() > 1) name += " (frame " + std::to_string(f) + " of S1)";
    check_isomorphic(in.s0, s0_name, pose, name);
    if (f == 0) {
      params.s1 = path;
      in.s1 = pose;
    }
    if (poses.size() > 1) {
      params.s1_frames.push_back(path);
      in.s1_frames.push_back(std::move(pose.V));
    }
  }
  // The files of the sequence (metrics.json) only when every frame came from one.
  for (const auto& f : params.s1_frames)
    if (f.empty()) {
      params.s1_frames.clear();
      break;
    }
  for (const auto& t : targets) {
    params.t0.emplace_back();
    in.t0.push_back(take(t, params.t0.back()));
  }
  for (std::size_t k = 0; k < references.size(); ++k) {
    params.reference.emplace_back();
    in.references.push_back(take(references[k], params.reference.back()));
    if (in.references.back().num_vertices() != in.t0[k].num_vertices())
      throw Error(ErrorKind::Mismatch, "reference " + std::to_string(k) + ": has " +
                                           std::to_string(in.references.back().num_vertices()) +
                                           " vertices but its target has " + std::to_string(in.t0[k].num_vertices()));
  }
  // Per-frame answers (run_pipeline checks their count against the frames).
  for (const auto& r : answers) {
    std::filesystem::path path;
    in.sequence_references.push_back(take(r, path).V);
  }
  return in;
}

std::vector<std::string> write_outputs(RunOutput& r, const std::filesystem::path& out) {
  r.params.out = out;
  check_output_folder(out);
  py::gil_scoped_release release;
  return write_pipeline_outputs(r.params, r.result, nlohmann::json{{"read_seconds", r.read_seconds}});
}

py::object optional_error(const std::optional<ReferenceError>& e) {
  if (!e) return py::none();
  return py::dict("rms"_a = e->rms, "max"_a = e->max, "rms_offset_removed"_a = e->rms_offset_removed);
}

}  // namespace

void bind_run(py::module_& m) {
  m.def("parameter_table", &table_list, R"doc(
The parameter table of lib/core (cagex/pipeline/parameters.h), the one description
behind `cagex run`'s options, project files and the window's panels: a list
of dicts with key ("fit.weight"), name (the keyword of run(): "fit_weight"),
cli ("--regularize"), label, stage, type (bool, int, float, choice, path,
matrix), minimum, maximum, choices, help, cli_help, default, in_panel.)doc");

  py::class_<TargetResult>(m, "TargetResult", "One target's results, in its own frame and vertex order")
      .def_readonly("T1", &TargetResult::T1, "the transferred target (Mesh, T0's faces)")
      .def_property_readonly(
          "T_op",
          [](py::object self) -> py::object {
            const auto& t = self.cast<const TargetResult&>();
            if (!t.optimized) return py::none();
            return py::cast(t.T_op, py::return_value_policy::reference_internal, self);
          },
          "the detail-optimised target (Mesh, from T_ref when refined), None without detail optimisation")
      .def_property_readonly(
          "result",
          [](py::object self) {
            const auto& t = self.cast<const TargetResult&>();
            return py::cast(t.result(), py::return_value_policy::reference_internal, self);
          },
          "T_op when optimised, else T_ref when refined, else T1")
      .def_readonly("optimized", &TargetResult::optimized)
      .def_property_readonly("check", [](const TargetResult& t) {
        return py::dict("deformed_cage_self_intersections"_a = t.check.deformed_cage_self_intersections,
                        "inverted_faces"_a = t.check.inverted_faces, "outside_points"_a = t.check.outside_points,
                        "inverted"_a = t.check.inverted);
      })
      .def_readonly("transfer_warnings", &TargetResult::transfer_warnings)
      .def_readonly("refined", &TargetResult::refined)
      .def_property_readonly(
          "T_ref",
          [](py::object self) -> py::object {
            const auto& t = self.cast<const TargetResult&>();
            if (!t.refined) return py::none();
            return py::cast(t.T_ref, py::return_value_policy::reference_internal, self);
          },
          "the shape-preserving refinement of T1 (Mesh), None without refinement")
      .def_property_readonly(
          "refine",
          [](py::object self) -> py::object {
            const auto& t = self.cast<const TargetResult&>();
            if (!t.refined) return py::none();
            return py::cast(t.refine, py::return_value_policy::reference_internal, self);
          },
          "RefineResult (its X is moved into T_ref), None without refinement")
      .def_readonly("refine_warnings", &TargetResult::refine_warnings)
      .def_property_readonly(
          "detail",
          [](py::object self) -> py::object {
            const auto& t = self.cast<const TargetResult&>();
            if (!t.optimized) return py::none();
            return py::cast(t.detail, py::return_value_policy::reference_internal, self);
          },
          "DetailResult (its X is T_op.V), None without detail optimisation")
      .def_readonly("T_op_inverted_faces", &TargetResult::T_op_inverted_faces)
      .def_readonly("detail_warnings", &TargetResult::detail_warnings)
      .def_property_readonly(
          "frames",
          [](py::object self) {
            const auto& t = self.cast<const TargetResult&>();
            py::list out;
            for (const auto& f : t.frames) out.append(py::cast(f, py::return_value_policy::reference_internal, self));
            return out;
          },
          "interpolation.frames + 2 arrays (M, 3): T0, the frames, the result (views); empty with 0 frames")
      .def_readonly("interpolation", &TargetResult::interpolation, "InterpolationResult (its frames are moved to frames)")
      .def_property_readonly("error", [](const TargetResult& t) { return optional_error(t.error); },
                             "T1 against the reference: {rms, max, rms_offset_removed} or None")
      .def_property_readonly("error_refined", [](const TargetResult& t) { return optional_error(t.error_refined); },
                             "T_ref against the reference, or None")
      .def_property_readonly("error_optimized", [](const TargetResult& t) { return optional_error(t.error_optimized); },
                             "T_op against the reference, or None")
      .def_property_readonly("do_nothing_error",
                             [](const TargetResult& t) { return optional_error(t.do_nothing_error); });

  py::class_<TemporalCoherence>(m, "TemporalCoherence", R"doc(
How much a sequence's output jitters compared with its source: RMS per-vertex
acceleration (second differences over the inner frames), each over its own
bounding-box diagonal (aligned S0, T0); ratio = output / source.)doc")
      .def_readonly("source_acceleration_rms", &TemporalCoherence::source_acceleration_rms)
      .def_readonly("output_acceleration_rms", &TemporalCoherence::output_acceleration_rms)
      .def_readonly("ratio", &TemporalCoherence::ratio)
      .def_readonly("max_frame_ratio", &TemporalCoherence::max_frame_ratio)
      .def_readonly("worst_frame", &TemporalCoherence::worst_frame);

  py::class_<SequenceTarget>(m, "SequenceTarget", "One target's whole sequence (T0's vertex order)")
      .def_readonly("rest", &SequenceTarget::rest, "(M, 3) T0's positions, the animation's base")
      .def_property_readonly(
          "frames",
          [](py::object self) {
            const auto& t = self.cast<const SequenceTarget&>();
            py::list out;
            for (const auto& f : t.frames) out.append(py::cast(f, py::return_value_policy::reference_internal, self));
            return out;
          },
          "per source frame (M, 3): T_op when optimised, else T_ref when refined, else T1 (views)")
      .def_property_readonly(
          "output_frames",
          [](py::object self) {
            const auto& t = self.cast<const SequenceTarget&>();
            py::list out;
            for (const auto& f : t.output_frames)
              out.append(py::cast(f, py::return_value_policy::reference_internal, self));
            return out;
          },
          "with in-betweens: every output frame (frames[k] at k * (inbetweens + 1)); empty without")
      .def_readonly("inverted_faces", &SequenceTarget::inverted_faces, "per frame (-1: not checked)")
      .def_readonly("transfer_inverted_faces", &SequenceTarget::transfer_inverted_faces,
                    "per frame, of T1, when refined")
      .def_readonly("refined_inverted_faces", &SequenceTarget::refined_inverted_faces,
                    "per frame, of T_ref after the fold repair, when refined")
      .def_readonly("refine_iterations", &SequenceTarget::refine_iterations, "per frame, when refined")
      .def_readonly("refine_seconds", &SequenceTarget::refine_seconds,
                    "per frame, when refined: the alternation and the fold repair (wall seconds)")
      .def_readonly("refine_warm_started", &SequenceTarget::refine_warm_started,
                    "per frame, 1 when the refinement started warm (sequence.refine_warm_start)")
      .def_readonly("detail_iterations", &SequenceTarget::detail_iterations)
      .def_property_readonly(
          "reference_error",
          [](const SequenceTarget& t) {
            py::list out;
            for (const ReferenceError& e : t.reference_error) out.append(optional_error(e));
            return out;
          },
          "per frame {rms, max, rms_offset_removed} to its answer (sequence_reference); empty without")
      .def_readonly("coherence", &SequenceTarget::coherence)
      .def_readonly("coherence_transfer", &SequenceTarget::coherence_transfer,
                    "of the transfers T1, when refined or optimised")
      .def_readonly("coherence_refined", &SequenceTarget::coherence_refined,
                    "of the refined frames T_ref, when refined and optimised");

  py::class_<SequenceResult>(m, "SequenceResult", "A whole source sequence S0 -> S1_0, S1_1, ... (frames 0: none)")
      .def_readonly("frames", &SequenceResult::frames, "source frames (0: the single pose S1)")
      .def_readonly("files", &SequenceResult::files)
      .def_readonly("fit_residual_relative", &SequenceResult::fit_residual_relative, "per frame")
      .def_readonly("fit_iterations", &SequenceResult::fit_iterations, "per frame")
      .def_property_readonly(
          "targets",
          [](py::object self) {
            auto& r = self.cast<SequenceResult&>();
            py::list out;
            for (auto& t : r.targets) out.append(py::cast(t, py::return_value_policy::reference_internal, self));
            return out;
          },
          "one SequenceTarget per target")
      .def_readonly("seconds", &SequenceResult::seconds)
      .def_readonly("seconds_per_frame", &SequenceResult::seconds_per_frame)
      .def_readonly("warnings", &SequenceResult::warnings);

  py::class_<RunOutput>(m, "RunResult", R"doc(
The whole run (cagex.run): alignment, S0_aligned, S1_aligned, cage, cage_report,
deformed_cage_V (Nc, 3), fit, targets (one TargetResult each), sequence, stage_seconds,
warnings, parameters (every table keyword with the value used); metrics() is
metrics.json as a dict; write(out) writes the files `cagex run --out` writes.)doc")
      .def_property_readonly("alignment", [](RunOutput& r) -> Alignment& { return r.result.alignment; },
                             py::return_value_policy::reference_internal)
      .def_property_readonly("S0_aligned", [](RunOutput& r) -> SurfaceMesh& { return r.result.S0_aligned; },
                             py::return_value_policy::reference_internal)
      .def_property_readonly("S1_aligned", [](RunOutput& r) -> SurfaceMesh& { return r.result.S1_aligned; },
                             py::return_value_policy::reference_internal)
      .def_property_readonly("cage", [](RunOutput& r) -> Cage& { return r.result.cage; },
                             py::return_value_policy::reference_internal)
      .def_property_readonly("cage_report",
                             [](const RunOutput& r) {
                               const CageReport& c = r.result.cage_report;
                               return py::dict("num_vertices"_a = c.num_vertices, "num_faces"_a = c.num_faces,
                                               "outside"_a = c.outside,
                                               "self_intersecting_pairs"_a = c.self_intersecting_pairs,
                                               "flipped_orientation"_a = c.flipped_orientation, "scale"_a = c.scale,
                                               "warnings"_a = c.warnings);
                             })
      .def_property_readonly(
          "deformed_cage_V", [](RunOutput& r) -> Eigen::MatrixX3d& { return r.result.deformed_cage_V; },
          py::return_value_policy::reference_internal)
      .def_property_readonly("fit", [](RunOutput& r) -> FitResult& { return r.result.fit; },
                             py::return_value_policy::reference_internal)
      .def_property_readonly(
          "targets",
          [](py::object self) {
            auto& r = self.cast<RunOutput&>();
            py::list out;
            for (auto& t : r.result.targets) out.append(py::cast(t, py::return_value_policy::reference_internal, self));
            return out;
          })
      .def_property_readonly("sequence", [](RunOutput& r) -> SequenceResult& { return r.result.sequence; },
                             py::return_value_policy::reference_internal,
                             "the whole source sequence when s1 was several poses (SequenceResult)")
      .def_property_readonly("stage_seconds", [](const RunOutput& r) { return r.result.stage_seconds; })
      .def_property_readonly("warnings", [](const RunOutput& r) { return r.result.warnings(); },
                             "every warning of the run, in stage order")
      .def_property_readonly("parameters", [](const RunOutput& r) { return parameters_dict(r.params); })
      .def_readonly("read_seconds", &RunOutput::read_seconds)
      .def(
          "metrics",
          [](const RunOutput& r) {
            nlohmann::json j = metrics_json(r.params, r.result);
            j["read_seconds"] = r.read_seconds;
            j["outputs"] = output_file_names(r.params, r.result);
            return to_python(j);
          },
          "metrics.json of the run as a dict (params.out: the folder of the last write(), else empty)")
      .def("write", &write_outputs, "out"_a, R"doc(
Writes what `cagex run --out out` writes (T1, T_ref, T_op, frames, cage,
cage_deformed, S0_aligned, S1_aligned, metrics.json) into the folder out,
replaced as a whole; returns the file names. Raises InvalidArgument when out is not empty and not
an earlier run's.)doc");

  m.def(
      "_run",
      [](py::handle s0, py::handle s1, py::handle t0, py::handle reference, py::handle sequence_reference,
         py::object out, py::dict keywords, py::object progress) {
        auto r = std::make_unique<RunOutput>();
        r->params = make_params(keywords);
        if (!out.is_none()) check_output_folder(as_path(out));
        const auto t_read = std::chrono::steady_clock::now();
        const PipelineInputs inputs = gather_inputs(r->params, s0, s1, t0, reference, sequence_reference);
        r->read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_read).count();
        r->result = call_long(progress, [&](Progress* p) { return run_pipeline(inputs, r->params, p); });
        if (!out.is_none()) write_outputs(*r, as_path(out));
        return r;
      },
      "s0"_a, "s1"_a, "t0"_a, "reference"_a, "sequence_reference"_a, "out"_a, "keywords"_a, "progress"_a);
}

}  // namespace cagex::python
