// The stages of lib/core one by one: alignment, cages, coordinates, fit,
// transfer, shape-preserving refinement, detail optimisation, interpolation, quality measures. Long stages
// run without the GIL, report to an optional progress callback and stop on
// Ctrl-C. Every default is the stage option struct's own.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "cagex/fit/alignment.h"
#include "cagex/cage/cage_builder.h"
#include "cagex/fit/cage_fit.h"
#include "cagex/coordinates/coordinates.h"
#include "cagex/quality/curvature.h"
#include "cagex/shape/detail_optimization.h"
#include "cagex/quality/distortion.h"
#include "cagex/quality/folds.h"
#include "cagex/shape/interpolation.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/quality/quality.h"
#include "cagex/shape/refinement.h"
#include "cagex/fit/transfer.h"
#include "convert.h"

namespace cagex::python {

using namespace pybind11::literals;

namespace {

constexpr EnumNames<PathMetric, 2> kPathMetricNames{
    {{PathMetric::Midpoint, "midpoint"}, {PathMetric::Endpoints, "endpoints"}}};

py::dict cage_report_dict(const CageReport& r) {
  py::dict d;
  d["num_vertices"] = r.num_vertices;
  d["num_faces"] = r.num_faces;
  d["outside"] = r.outside;
  d["self_intersecting_pairs"] = r.self_intersecting_pairs;
  d["flipped_orientation"] = r.flipped_orientation;
  d["scale"] = r.scale;
  d["warnings"] = r.warnings;
  return d;
}

py::dict transfer_check_dict(const TransferCheck& c) {
  py::dict d;
  d["deformed_cage_self_intersections"] = c.deformed_cage_self_intersections;
  d["inverted_faces"] = c.inverted_faces;
  d["outside_points"] = c.outside_points;
  d["inverted"] = c.inverted;
  return d;
}

py::dict reference_error_dict(const ReferenceError& e) {
  py::dict d;
  d["rms"] = e.rms;
  d["max"] = e.max;
  d["rms_offset_removed"] = e.rms_offset_removed;
  return d;
}

}  // namespace

void bind_stages(py::module_& m) {
  // ---- Alignment (paper Sec. 3.1)
  py::class_<Alignment>(m, "Alignment", "The similarity moving S0 (and S1) into T0's frame (paper Sec. 3.1)")
      .def_readonly("transform", &Alignment::transform, "(4, 4) homogeneous p' = R s p + t")
      .def_readonly("rotation", &Alignment::rotation, "(3, 3)")
      .def_readonly("scale", &Alignment::scale)
      .def_readonly("translation", &Alignment::translation, "(3,) model units")
      .def_property_readonly("mode_used", [](const Alignment& a) { return std::string(to_string(a.mode_used)); })
      .def_readonly("mismatch", &Alignment::mismatch, "auto: relative closest-point distance (-1 otherwise)")
      .def_readonly("runner_up_mismatch", &Alignment::runner_up_mismatch)
      .def_readonly("ambiguous", &Alignment::ambiguous)
      .def_readonly("warnings", &Alignment::warnings)
      .def_readonly("description", &Alignment::description);
  {
    const AlignOptions d;
    m.def(
        "compute_alignment",
        [](const Eigen::MatrixX3d& S0, const Eigen::MatrixX3d& T0, const std::string& mode,
           const std::array<bool, 3>& flips, const Eigen::Matrix4d& matrix, bool scale_to_target,
           py::object progress) {
          AlignOptions o;
          o.mode = align_mode_from_string(mode);
          o.flips = flips;
          o.matrix = matrix;
          o.scale_to_target = scale_to_target;
          return call_long(progress, [&](Progress* p) { return compute_alignment(S0, T0, o, p); });
        },
        "S0"_a, "T0"_a, "mode"_a = to_string(d.mode), "flips"_a = d.flips, "matrix"_a = d.matrix,
        "scale_to_target"_a = d.scale_to_target, "progress"_a = py::none(), R"doc(
Alignment of the source rest pose S0 (N, 3) onto the target T0 (M, 3):
mode auto, pca, pca-flips (flips: 180-degree turns about T0's principal axes
1-3), matrix (4, 4) or none; scale_to_target matches the RMS radius.)doc");
  }
  m.def("apply_transform", &apply_transform, "T"_a, "P"_a, "Rows of P (N, 3) mapped by the (4, 4) transform T");
  m.def("best_fit_affine", &best_fit_affine, "from_"_a, "to"_a,
        "(4, 4) affine map minimising sum |A from_i + t - to_i|^2 over the rows (N, 3 each)");

  // ---- Cages (paper Sec. 3.2)
  py::class_<Cage>(m, "Cage", R"doc(
A closed, outward-oriented triangle cage: V (Nc, 3) float64 positions,
F (Fc, 3) int32 triangles counter-clockwise seen from outside (views).)doc")
      .def(py::init([](const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
             Cage c;
             c.V = V;
             c.F = F;
             return c;
           }),
           "V"_a, "F"_a)
      .def_readwrite("V", &Cage::V)
      .def_readwrite("F", &Cage::F)
      .def_property_readonly("num_vertices", &Cage::num_vertices)
      .def_property_readonly("num_faces", &Cage::num_faces)
      .def("__repr__", [](const Cage& c) {
        return "<cagex.Cage: " + std::to_string(c.num_vertices()) + " vertices, " + std::to_string(c.num_faces()) +
               " triangles>";
      });
  m.def("check_cage", &check_cage, "cage"_a, "name"_a = "cage",
        "Raises InvalidCage when the cage is open, non-manifold, inconsistently or inward oriented or degenerate");
  {
    const CageOptions d;
    m.def(
        "build_cage",
        [](const std::vector<Eigen::MatrixX3d>& models, const std::string& kind, int vertices, double margin,
           const std::filesystem::path& file, py::object progress) {
          CageOptions o;
          o.kind = cage_kind_from_string(kind);
          o.vertex_budget = vertices;
          o.margin = margin;
          o.file = file;
          CageReport report;
          Cage cage = call_long(progress, [&](Progress* p) { return build_cage(models, o, &report, p); });
          return py::make_tuple(std::move(cage), cage_report_dict(report));
        },
        "models"_a, "kind"_a = to_string(d.kind), "vertices"_a = d.vertex_budget, "margin"_a = d.margin,
        "file"_a = d.file, "progress"_a = py::none(), R"doc(
A cage around the point sets models (list of (N_k, 3)): kind joint (the
simplified convex hull of all together, paper Fig. 7), custom (of models[0]),
box, icosahedron, sphere42, sphere162, or file (file: a cage mesh).
vertices: the vertex budget of custom/joint; margin: relative enlargement.
Returns (Cage, report dict: num_vertices, num_faces, outside (per model: points
not strictly inside), self_intersecting_pairs, flipped_orientation, scale,
warnings). Raises InvalidCage when no valid cage results.)doc");
  }
  m.def(
      "read_cage_file",
      [](const std::filesystem::path& path) {
        bool flipped = false;
        Cage c = read_cage_file(path, &flipped);
        return py::make_tuple(std::move(c), flipped);
      },
      "path"_a, "A cage from a mesh file (polygons fan-triangulated, reoriented outward): (Cage, flipped)");
  m.def("points_outside", &points_outside, "V"_a, "F"_a, "P"_a,
        "Indices of the points P (N, 3) not strictly inside the closed mesh (V, F) (exact predicates)");
  m.def("count_self_intersections", &count_self_intersections, "V"_a, "F"_a,
        "Pairs of triangles of (V, F) that intersect other than in shared vertices or edges");
  m.def("signed_volume", &signed_volume, "V"_a, "F"_a, "Enclosed volume (model units^3), positive when outward");

  // ---- Coordinates (paper Eq. 1-3)
  py::class_<CageCoordinates>(m, "Coordinates", R"doc(
Cage coordinates of N points: p = sum_i phi_i v_i + sum_j psi_j s_j n_j.
phi (N, Nc) and psi (N, Fc; Green only, else (N, 0)) float64 views, no copy;
outside: indices of points found outside the cage; rest_face_normals (Fc, 3).)doc")
      .def_property_readonly("kind", [](const CageCoordinates& c) { return std::string(to_string(c.kind)); })
      .def_readonly("phi", &CageCoordinates::phi)
      .def_readonly("psi", &CageCoordinates::psi)
      .def_readonly("outside", &CageCoordinates::outside)
      .def_readonly("rest_face_normals", &CageCoordinates::rest_face_normals)
      .def_readonly("harmonic_tetrahedra", &CageCoordinates::harmonic_tetrahedra)
      .def_readonly("harmonic_mesh_vertices", &CageCoordinates::harmonic_mesh_vertices)
      .def_readonly("harmonic_seconds", &CageCoordinates::harmonic_seconds)
      .def_readonly("harmonic_cache_hit", &CageCoordinates::harmonic_cache_hit);
  {
    const CoordinateOptions d;
    m.def(
        "compute_coordinates",
        [](const std::string& kind, const Eigen::MatrixX3d& P, const Cage& cage, int threads,
           double harmonic_resolution, py::object progress) {
          CoordinateOptions o;
          o.threads = threads;
          o.harmonic_resolution = harmonic_resolution;
          const CoordinateKind k = coordinate_kind_from_string(kind);
          return call_long(progress, [&](Progress* p) { return compute_coordinates(k, P, cage, o, p); });
        },
        "kind"_a, "P"_a, "cage"_a, "threads"_a = d.threads, "harmonic_resolution"_a = d.harmonic_resolution,
        "progress"_a = py::none(), R"doc(
Coordinates of the points P (N, 3) for the cage: kind mvc (Ju et al. 2005),
gc (Lipman et al. 2008) or hc (Joshi et al. 2007; harmonic_resolution: the
tetrahedron edge length relative to the cage's diagonal). threads 0: all
cores. Returns Coordinates (phi (N, Nc), psi (N, Fc)).)doc");
  }
  m.def("clear_harmonic_cache", &clear_harmonic_cache, "Forget the harmonic meshes kept between calls");
  m.def("deform", &deform, "coords"_a, "rest_cage"_a, "deformed_V"_a,
        "(N, 3) positions of the points for the moved cage vertices deformed_V (Nc, 3)");
  m.def("winding_numbers", &winding_numbers, "P"_a, "cage"_a, "threads"_a = 0,
        "(N,) generalised winding numbers of P (N, 3): 1 inside the cage, 0 outside");

  // ---- Fit (paper Eq. 4)
  py::class_<FitResult>(m, "FitResult", "The fitted cage V_C1 (paper Eq. 4) and its report")
      .def_readonly("deformed_cage_V", &FitResult::deformed_cage_V, "(Nc, 3) V_C1")
      .def_readonly("lambda2", &FitResult::lambda2)
      .def_readonly("residual_rms", &FitResult::residual_rms, "model units")
      .def_readonly("residual_relative", &FitResult::residual_relative, "over S1's bounding-box diagonal")
      .def_readonly("full_map_residual_relative", &FitResult::full_map_residual_relative)
      .def_readonly("displacement_norm", &FitResult::displacement_norm)
      .def_readonly("rank_deficient", &FitResult::rank_deficient)
      .def_readonly("rank", &FitResult::rank)
      .def_readonly("num_cage_vertices", &FitResult::num_cage_vertices)
      .def_readonly("rcond", &FitResult::rcond)
      .def_readonly("iterations", &FitResult::iterations)
      .def_readonly("energy", &FitResult::energy)
      .def_readonly("warnings", &FitResult::warnings);
  {
    const FitOptions d;
    m.def(
        "fit_cage",
        [](const CageCoordinates& coords_s0, const Cage& cage, const Eigen::MatrixX3d& S0, const Eigen::MatrixX3d& S1,
           const std::string& mode, const std::string& regularizer, double weight, int max_iterations,
           double tolerance, py::object progress) {
          FitOptions o;
          o.mode = fit_mode_from_string(mode);
          o.regularizer = regularizer_from_string(regularizer);
          o.weight = weight;
          o.max_iterations = max_iterations;
          o.tolerance = tolerance;
          return call_long(progress, [&](Progress* p) { return fit_cage(coords_s0, cage, S0, S1, o, p); });
        },
        "coords_s0"_a, "cage"_a, "S0"_a, "S1"_a, "mode"_a = to_string(d.mode),
        "regularizer"_a = to_string(d.regularizer), "weight"_a = d.weight, "max_iterations"_a = d.max_iterations,
        "tolerance"_a = d.tolerance, "progress"_a = py::none(), R"doc(
The deformed cage that best explains S0 -> S1 (both (N, 3), same order;
coords_s0: the coordinates of S0 for the rest cage), paper Eq. 4: mode full,
displacement or paper; regularizer linear, affine, tikhonov, smoothness or
none with the scale-free weight mu (0: off). Returns FitResult.)doc");
  }

  // ---- Transfer
  m.def("transfer", &transfer, "coords_t0"_a, "rest_cage"_a, "deformed_V"_a,
        "T1 (M, 3) = A_t V_C1 (+ the Green face term), in T0's vertex order");
  m.def(
      "transfer_target",
      [](const CageCoordinates& coords_t0, const Cage& cage, const Eigen::MatrixX3d& deformed_V,
         const SurfaceMesh& T0) {
        TransferStage s = call_long(py::none(), [&](Progress*) { return transfer_target(coords_t0, cage, deformed_V, T0); });
        return py::make_tuple(std::move(s.T1), transfer_check_dict(s.check), s.warnings);
      },
      "coords_t0"_a, "cage"_a, "deformed_V"_a, "T0"_a, R"doc(
The transfer stage of the run: (T1 Mesh with T0's faces, check dict
(deformed_cage_self_intersections, inverted_faces, outside_points,
inverted), warnings) (paper Fig. 18's checks).)doc");

  // ---- Shape-preserving refinement (refinement.h; beyond the paper)
  py::class_<RefineResult>(m, "RefineResult", "Shape-preserving refinement of a transferred target (ARAP to T0, pull to T1)")
      .def_readonly("X", &RefineResult::X, "(M, 3) T_ref positions (a view)")
      .def_readonly("energy", &RefineResult::energy, "at T1, then after each local/global step (non-increasing)")
      .def_readonly("iterations", &RefineResult::iterations)
      .def_readonly("converged", &RefineResult::converged, "stopped by relative_tolerance")
      .def_readonly("inverted_before", &RefineResult::inverted_before, "inverted faces of T1")
      .def_readonly("inverted_after_arap", &RefineResult::inverted_after_arap, "after the alternation, before the repair")
      .def_readonly("inverted_after", &RefineResult::inverted_after, "after the fold repair (the result)")
      .def_readonly("repaired_regions", &RefineResult::repaired_regions)
      .def_readonly("repair_note", &RefineResult::repair_note, "why folds remain (empty when none remain)")
      .def_readonly("outside_band_before", &RefineResult::outside_band_before,
                    "faces out of +-area_band (log2 area change) before the area repair")
      .def_readonly("outside_band_after", &RefineResult::outside_band_after, "and after it")
      .def_readonly("area_repaired_regions", &RefineResult::area_repaired_regions)
      .def_readonly("seconds_factorize", &RefineResult::seconds_factorize)
      .def_readonly("seconds_solve", &RefineResult::seconds_solve)
      .def_readonly("seconds_repair", &RefineResult::seconds_repair);
  {
    const RefineOptions d;
    m.def(
        "refine_shape",
        [](const SurfaceMesh& T0, const Eigen::MatrixX3d& T1, double weight, int max_iterations,
           double relative_tolerance, bool repair_folds, int repair_max_rings, int repair_iterations,
           double area_band, int area_max_rings, int T1_inverted, py::object progress) {
          RefineOptions o;
          o.weight = weight;
          o.max_iterations = max_iterations;
          o.relative_tolerance = relative_tolerance;
          o.repair_folds = repair_folds;
          o.repair_max_rings = repair_max_rings;
          o.repair_iterations = repair_iterations;
          o.area_band = area_band;
          o.area_max_rings = area_max_rings;
          return call_long(progress, [&](Progress* p) { return refine_shape(T0, T1, o, p, T1_inverted); });
        },
        "T0"_a, "T1"_a, "weight"_a = d.weight, "max_iterations"_a = d.max_iterations,
        "relative_tolerance"_a = d.relative_tolerance, "repair_folds"_a = d.repair_folds,
        "repair_max_rings"_a = d.repair_max_rings, "repair_iterations"_a = d.repair_iterations,
        "area_band"_a = d.area_band, "area_max_rings"_a = d.area_max_rings,
        "T1_inverted"_a = -1, "progress"_a = py::none(), R"doc(
min_x sum_i sum_j w_ij |(x_i - x_j) - R_i (p_i - p_j)|^2 + sum_i lambda_i |x_i - x1_i|^2
with p = T0 (Mesh: the cotangent weights and the rest shape), x1 = T1 (M, 3)
and lambda_i = weight * A_i / A (weight dimensionless), then a local repair of
the faces still inverted and of those whose log2 area change is out of
+-area_band (0: off) on up to area_max_rings rings. T1_inverted: T1's inverted-face count when known
(the transfer's check), else -1. Returns RefineResult.)doc");
  }
  m.def(
      "refine_target",
      [](const SurfaceMesh& T0, const SurfaceMesh& T1, int T1_inverted, py::object progress) {
        const RefineOptions o;
        RefineStage s = call_long(progress, [&](Progress* p) { return refine_target(T0, T1, o, p, T1_inverted); });
        return py::make_tuple(std::move(s.T_ref), std::move(s.refine), s.warnings);
      },
      "T0"_a, "T1"_a, "T1_inverted"_a = -1, "progress"_a = py::none(), R"doc(
The refinement stage of the run with its default options: (T_ref Mesh with
T0's faces, RefineResult (its X moved into T_ref: empty), warnings).)doc");
  m.def(
      "refinement_energy",
      [](const SurfaceMesh& T0, const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& T1, double weight) {
        return refinement_energy(T0, X, T1, weight);
      },
      "T0"_a, "X"_a, "T1"_a, "weight"_a = RefineOptions{}.weight,
      "E(X, R(X)) of the refinement energy with the best rotations for X (model units^2)");

  // ---- Detail optimisation (paper Eq. 5)
  py::class_<DetailResult>(m, "DetailResult", "Detail-preserving optimisation (paper Eq. 5)")
      .def_readonly("X", &DetailResult::X, "(M, 3) T_op positions (a view)")
      .def_readonly("energy", &DetailResult::energy, "at T1, then after each iteration (non-increasing)")
      .def_readonly("iterations", &DetailResult::iterations)
      .def_readonly("converged", &DetailResult::converged)
      .def_readonly("detail_loss_mean_before", &DetailResult::detail_loss_mean_before, "model units")
      .def_readonly("detail_loss_max_before", &DetailResult::detail_loss_max_before)
      .def_readonly("detail_loss_mean_after", &DetailResult::detail_loss_mean_after)
      .def_readonly("detail_loss_max_after", &DetailResult::detail_loss_max_after)
      .def_readonly("seconds_factorize", &DetailResult::seconds_factorize)
      .def_readonly("seconds_solve", &DetailResult::seconds_solve)
      .def_readonly("reverted_vertices", &DetailResult::reverted_vertices,
                    "optimize_target: vertices given back (some of) the input's positions")
      .def_readonly("guarded_faces", &DetailResult::guarded_faces,
                    "optimize_target: faces Eq. 5 pushed out of the area guard's band");
  {
    const DetailOptions d;
    m.def(
        "optimize_detail",
        [](const SurfaceMesh& T0, const Eigen::MatrixX3d& T1, double omega, int max_iterations,
           double relative_tolerance, py::object progress) {
          DetailOptions o;
          o.omega = omega;
          o.max_iterations = max_iterations;
          o.relative_tolerance = relative_tolerance;
          return call_long(progress, [&](Progress* p) { return optimize_detail(T0, T1, o, p); });
        },
        "T0"_a, "T1"_a, "omega"_a = d.omega, "max_iterations"_a = d.max_iterations,
        "relative_tolerance"_a = d.relative_tolerance, "progress"_a = py::none(), R"doc(
min_x sum_v (||(L x)_v|| - ||delta_v(x0)||)^2 + omega^2 ||x - x1||^2 with
x0 = T0 (Mesh, gives L), x1 = T1 (M, 3); omega dimensionless. DetailResult.)doc");
  }
  m.def(
      "optimize_target",
      [](const SurfaceMesh& T0, const SurfaceMesh& T1, double area_guard, py::object progress) {
        DetailOptions o;
        o.area_guard = area_guard;
        DetailStage s = call_long(progress, [&](Progress* p) { return optimize_target(T0, T1, o, p); });
        return py::make_tuple(std::move(s.T_op), std::move(s.detail), s.warnings);
      },
      "T0"_a, "T1"_a, "area_guard"_a = DetailOptions{}.area_guard, "progress"_a = py::none(), R"doc(
The detail stage of the run with its default options: Eq. 5 from T1 (Mesh:
T_ref or T1), then the input's positions put back around the faces Eq. 5
folded or pushed out of +-area_guard in log2 area change (0: folds only).
(T_op Mesh with T1's faces, DetailResult (its X moved into T_op: empty),
warnings).)doc");
  m.def(
      "detail_loss", [](const SurfaceMesh& T0, const Eigen::MatrixX3d& X) { return detail_loss(T0, X); }, "T0"_a,
      "X"_a, "(M,) | ||(L X)_v|| - ||(L T0)_v|| | per vertex, model units");

  // ---- Interpolation (paper Sec. 3.4, Eq. 6)
  py::class_<InterpolationResult>(m, "InterpolationResult", "A shape-space path P0 -> P1 (paper Eq. 6)")
      .def_property_readonly(
          "frames",
          [](py::object self) {
            const auto& r = self.cast<const InterpolationResult&>();
            py::list out;
            for (const auto& f : r.frames) out.append(py::cast(f, py::return_value_policy::reference_internal, self));
            return out;
          },
          "n + 2 arrays (M, 3), the first P0, the last P1 (views)")
      .def_readonly("energy", &InterpolationResult::energy)
      .def_readonly("iterations", &InterpolationResult::iterations)
      .def_readonly("factorizations", &InterpolationResult::factorizations)
      .def_readonly("cg_iterations", &InterpolationResult::cg_iterations)
      .def_readonly("edge_length_deviation_max", &InterpolationResult::edge_length_deviation_max)
      .def_readonly("edge_length_deviation_mean", &InterpolationResult::edge_length_deviation_mean)
      .def_readonly("seconds", &InterpolationResult::seconds);
  {
    const InterpolationOptions d;
    m.def(
        "interpolate",
        [](const SurfaceMesh& P0, const Eigen::MatrixX3d& P1, const std::string& method, int frames,
           bool blend_rigid, double l2_weight, const std::string& metric_at, int max_iterations,
           double relative_tolerance, double cg_tolerance, int cg_max_iterations, double preconditioner_damping,
           std::size_t memory_limit_mib, py::object progress) {
          InterpolationOptions o;
          o.method = interpolation_method_from_string(method);
          o.frames = frames;
          o.blend_rigid = blend_rigid;
          o.l2_weight = l2_weight;
          o.metric_at = enum_from_name(kPathMetricNames, metric_at, "metric_at");
          o.max_iterations = max_iterations;
          o.relative_tolerance = relative_tolerance;
          o.cg_tolerance = cg_tolerance;
          o.cg_max_iterations = cg_max_iterations;
          o.preconditioner_damping = preconditioner_damping;
          o.memory_limit = memory_limit_mib << 20;
          return call_long(progress, [&](Progress* p) { return interpolate(P0, P1, o, p); });
        },
        "P0"_a, "P1"_a, "method"_a = to_string(d.method), "frames"_a = d.frames, "blend_rigid"_a = d.blend_rigid,
        "l2_weight"_a = d.l2_weight, "metric_at"_a = enum_name(kPathMetricNames, d.metric_at),
        "max_iterations"_a = d.max_iterations, "relative_tolerance"_a = d.relative_tolerance,
        "cg_tolerance"_a = d.cg_tolerance, "cg_max_iterations"_a = d.cg_max_iterations,
        "preconditioner_damping"_a = d.preconditioner_damping, "memory_limit_mib"_a = d.memory_limit >> 20,
        "progress"_a = py::none(), R"doc(
Frames between the pose P0 (Mesh) and the positions P1 (M, 3): method
geodesic (Kilian et al. 2007), arap or linear; frames: n intermediate frames;
memory_limit_mib 0: the memory available. Returns InterpolationResult with
n + 2 frames.)doc");
  }
  m.def(
      "path_energy",
      [](const SurfaceMesh& mesh, const std::vector<Eigen::MatrixX3d>& frames, double l2_weight,
         const std::string& metric_at) {
        return path_energy(mesh, frames, l2_weight, enum_from_name(kPathMetricNames, metric_at, "metric_at"));
      },
      "mesh"_a, "frames"_a, "l2_weight"_a = InterpolationOptions{}.l2_weight,
      "metric_at"_a = enum_name(kPathMetricNames, InterpolationOptions{}.metric_at),
      "Path energy of frames (list of (M, 3)), isometric metric plus the L2 term");
  m.def(
      "edge_length_deviation",
      [](const SurfaceMesh& mesh, const std::vector<Eigen::MatrixX3d>& frames) {
        const EdgeLengthDeviation d = edge_length_deviation(mesh, frames);
        return py::dict("max"_a = d.max, "mean"_a = d.mean);
      },
      "mesh"_a, "frames"_a, "Relative deviation of edge lengths from a uniform change along the path: {max, mean}");

  // ---- Quality measures
  py::class_<VertexCurvature>(m, "VertexCurvature", "Meyer et al. 2003: per vertex (M,) arrays (views)")
      .def_readonly("mean", &VertexCurvature::mean, "signed mean curvature H, 1 / model units")
      .def_readonly("gaussian", &VertexCurvature::gaussian, "Gaussian curvature K, 1 / model units^2")
      .def_readonly("area", &VertexCurvature::area, "mixed Voronoi area, model units^2")
      .def_readonly("boundary", &VertexCurvature::boundary);
  m.def("vertex_curvature", &vertex_curvature, "mesh"_a, "Mean and Gaussian curvature of every vertex");
  m.def("face_area_log2_ratio", &face_area_log2_ratio, "rest"_a, "deformed"_a, "(F,) log2(area / rest area)");
  m.def("conformal_distortion", &conformal_distortion, "rest"_a, "deformed"_a,
        "(F,) sigma1 / sigma2 >= 1 of the deformation gradient (1: angles kept)");
  m.def(
      "edge_length_change",
      [](const SurfaceMesh& rest, const SurfaceMesh& deformed) {
        EdgeLengthChange c = edge_length_change(rest, deformed);
        return py::dict("edges"_a = std::move(c.edges), "per_edge"_a = std::move(c.per_edge),
                        "per_vertex"_a = std::move(c.per_vertex));
      },
      "rest"_a, "deformed"_a,
      "{edges (E, 2), per_edge (E,) l / l0 - 1, per_vertex (M,) the incident change of largest magnitude}");
  m.def("folded_faces", &folded_faces, "rest"_a, "deformed"_a, "Sorted indices of the faces turned over");
  m.def("inverted_faces", &inverted_faces, "mesh"_a, "V1"_a,
        "Sorted indices of the faces of mesh turned over by moving its vertices to V1 (M, 3)");
  m.def("vertex_reference_error", &vertex_reference_error, "V"_a, "reference"_a,
        "(M,) ||x_v - r_v|| / bounding-box diagonal of the reference");
  m.def(
      "reference_error",
      [](const Eigen::MatrixX3d& V, const Eigen::MatrixX3d& reference) {
        return reference_error_dict(reference_error(V, reference));
      },
      "V"_a, "reference"_a, "{rms, max, rms_offset_removed} of vertex_reference_error (relative to the diagonal)");
  py::class_<QualityMap>(m, "QualityMap", "A colour map: values per vertex or face, suggested range and colours")
      .def_readonly("name", &QualityMap::name)
      .def_readonly("title", &QualityMap::title)
      .def_property_readonly("association",
                             [](const QualityMap& q) { return q.association == Association::Vertex ? "vertex" : "face"; })
      .def_readonly("values", &QualityMap::values)
      .def_property_readonly("range", [](const QualityMap& q) { return py::make_tuple(q.range.min, q.range.max); })
      .def_readonly("colormap", &QualityMap::colormap);
  m.def("curvature_maps", &curvature_maps, "mesh"_a, "mean_curvature and gaussian_curvature maps");
  m.def("distortion_maps", &distortion_maps, "rest"_a, "deformed"_a,
        "area_log2_ratio, conformal_distortion, edge_length_change and inverted maps");
}

}  // namespace cagex::python
