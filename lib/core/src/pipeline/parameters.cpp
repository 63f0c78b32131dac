// The parameter table (parameters.h): one entry per stage parameter, with
// its checks. Defaults are read from a default-constructed PipelineParams.
#include "cagex/pipeline/parameters.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "cagex/mesh/error.h"

namespace cagex {

using nlohmann::json;

const char* to_string(ParameterStage stage) {
  switch (stage) {
    case ParameterStage::Align:
      return "align";
    case ParameterStage::Cage:
      return "cage";
    case ParameterStage::Coordinates:
      return "coordinates";
    case ParameterStage::Fit:
      return "fit";
    case ParameterStage::Refine:
      return "refine";
    case ParameterStage::Detail:
      return "detail";
    case ParameterStage::Interpolation:
      return "interpolation";
  }
  return "unknown";
}

namespace {

using Stage = ParameterStage;
using Type = ParameterType;

ParameterInfo info(Stage stage, const char* key, const char* cli, const char* label, Type type,
                   const char* help) {
  ParameterInfo p;
  p.stage = stage;
  p.key = key;
  p.cli = cli;
  p.label = label;
  p.type = type;
  p.help = help;
  return p;
}

// ref(params) returns a reference to the field (const or not).
template <class T, class Ref>
ParameterInfo value(ParameterInfo p, Ref ref) {
  p.get = [ref](const PipelineParams& params) { return json(ref(params)); };
  p.put = [ref](PipelineParams& params, const json& v) { ref(params) = v.get<T>(); };
  return p;
}

template <class T, class Ref>
ParameterInfo number(ParameterInfo p, double lo, double hi, Ref ref) {
  p.minimum = lo;
  p.maximum = hi;
  return value<T>(std::move(p), ref);
}

template <class E, std::size_t N, class Ref>
ParameterInfo choice(ParameterInfo p, const EnumNames<E, N>& names, Ref ref) {
  p.choices = enum_choices(names);
  const std::string what = p.key;
  p.get = [ref, &names](const PipelineParams& params) {
    return json(enum_name(names, ref(params)));
  };
  p.put = [ref, &names, what](PipelineParams& params, const json& v) {
    ref(params) = enum_from_name(names, v.get<std::string>(), what.c_str());
  };
  return p;
}

template <class Ref>
ParameterInfo path(ParameterInfo p, Ref ref) {
  p.get = [ref](const PipelineParams& params) { return json(ref(params).generic_string()); };
  p.put = [ref](PipelineParams& params, const json& v) { ref(params) = v.get<std::string>(); };
  return p;
}

// A parameter of the command line and the project file that the window's
// panels do not show (machine settings, solver tolerances).
ParameterInfo not_in_panel(ParameterInfo p) {
  p.in_panel = false;
  return p;
}

std::vector<ParameterInfo> make_table() {
  std::vector<ParameterInfo> t;
  // Alignment (paper Sec. 3.1).
  t.push_back(choice(
      info(Stage::Align, "align.mode", "--align", "Alignment", Type::Choice,
           "How the sources are moved onto the target (paper Sec. 3.1): auto takes the closest of "
           "the"
           " identity and the PCA sign variants"),
      kAlignModeNames, [](auto& p) -> auto& { return p.align.mode; }));
  const char* flip_labels[3] = {"Flip about axis 1 (largest spread)",
                                "Flip about axis 2 (middle spread)",
                                "Flip about axis 3 (smallest spread)"};
  for (int k = 0; k < 3; ++k) {
    const std::string key = "align.flip_axis_" + std::to_string(k + 1);
    ParameterInfo p =
        info(Stage::Align, "", "", flip_labels[k], Type::Bool,
             "pca-flips: turn the sources 180 degrees about this principal axis of T0 (--flip N)");
    p.key = key;
    p.get = [k](const PipelineParams& params) { return json(params.align.flips[k]); };
    p.put = [k](PipelineParams& params, const json& v) { params.align.flips[k] = v.get<bool>(); };
    t.push_back(std::move(p));
  }
  {
    ParameterInfo p =
        info(Stage::Align, "align.matrix", "", "Matrix", Type::Matrix,
             "matrix: the 4x4 (or 3x4) row-major transform applied to S0 and S1 (--align-matrix)");
    p.in_panel = false;
    p.get = [](const PipelineParams& params) {
      std::vector<double> m(16);
      for (int i = 0; i < 16; ++i) m[i] = params.align.matrix(i / 4, i % 4);
      return json(m);
    };
    p.put = [](PipelineParams& params, const json& v) {
      const auto m = v.get<std::vector<double>>();
      params.align.matrix.setIdentity();
      for (std::size_t i = 0; i < m.size(); ++i) params.align.matrix(int(i / 4), int(i % 4)) = m[i];
    };
    t.push_back(std::move(p));
  }
  t.push_back(value<bool>(
      info(Stage::Align, "align.scale_to_target", "--scale", "Scale to target", Type::Bool,
           "Scale the sources uniformly so that S0's RMS radius equals T0's"),
      [](auto& p) -> auto& { return p.align.scale_to_target; }));
  // Cage (paper Sec. 3.2).
  t.push_back(choice(
      info(
          Stage::Cage, "cage.kind", "", "Cage", Type::Choice,
          "The cage around the models (paper Sec. 3.2, Fig. 4-7): joint = simplified convex hull of"
          " aligned S0 and T0 together"),
      kCageKindNames, [](auto& p) -> auto& { return p.cage.kind; }));
  t.push_back(number<int>(
      info(Stage::Cage, "cage.vertices", "--cage-vertices", "Vertex budget", Type::Int,
           "Target number of vertices of custom and joint cages"),
      4, 100000, [](auto& p) -> auto& { return p.cage.vertex_budget; }));
  t.push_back(number<double>(
      info(Stage::Cage, "cage.margin", "--cage-margin", "Margin", Type::Double,
           "Relative enlargement of the cage about its centre"),
      0.0, 10.0, [](auto& p) -> auto& { return p.cage.margin; }));
  t.push_back(path(
      info(Stage::Cage, "cage.file", "", "Cage file", Type::Path,
           "Kind 'file': a closed cage mesh (polygons are triangulated)"),
      [](auto& p) -> auto& { return p.cage.file; }));
  // Cage coordinates.
  t.push_back(choice(
      info(Stage::Coordinates, "coordinates.kind", "--coords", "Coordinates", Type::Choice,
           "Mean Value (Ju et al. 2005), Green (Lipman et al. 2008) or Harmonic (Joshi et al. 2007)"
           " coordinates"),
      kCoordinateKindNames, [](auto& p) -> auto& { return p.coords; }));
  t.push_back(number<double>(
      info(Stage::Coordinates, "coordinates.harmonic_resolution", "--harmonic-resolution",
           "Harmonic resolution", Type::Double,
           "Harmonic coordinates: tetrahedron edge length relative to the cage's diagonal"),
      0.005, 0.5, [](auto& p) -> auto& { return p.coord_options.harmonic_resolution; }));
  t.push_back(not_in_panel(number<int>(
      info(Stage::Coordinates, "coordinates.threads", "--threads", "Threads", Type::Int,
           "Threads for the coordinates (0: all cores)"),
      0, 1024, [](auto& p) -> auto& { return p.coord_options.threads; })));
  // Cage fit (paper Eq. 4).
  t.push_back(choice(
      info(Stage::Fit, "fit.mode", "--fit", "Fit", Type::Choice,
           "Cage fit (paper Eq. 4): full = Gauss-Newton on the whole map, displacement = fit the"
           " pose change, paper = Eq. 4 with phi only (for GC not identity-preserving)"),
      kFitModeNames, [](auto& p) -> auto& { return p.fit.mode; }));
  t.push_back(choice(
      info(Stage::Fit, "fit.regularizer", "--regularizer", "Regulariser", Type::Choice,
           "Towards the rest cage under the source's best linear map (linear), the same without"
           " translation (affine), the rest cage (tikhonov), cage-edge smoothness, or none"),
      kRegularizerNames, [](auto& p) -> auto& { return p.fit.regularizer; }));
  t.push_back(number<double>(
      info(Stage::Fit, "fit.weight", "--regularize", "Weight", Type::Double,
           "Scale-free regularisation weight mu of the fit; 0 turns it off"),
      0.0, 1e6, [](auto& p) -> auto& { return p.fit.weight; }));
  t.push_back(number<int>(
      info(Stage::Fit, "fit.max_iterations", "--fit-iterations", "Fit iterations", Type::Int,
           "Gauss-Newton steps of the full fit at most"),
      1, 10000, [](auto& p) -> auto& { return p.fit.max_iterations; }));
  t.push_back(not_in_panel(number<double>(
      info(Stage::Fit, "fit.tolerance", "--fit-tolerance", "Fit tolerance", Type::Double,
           "Full fit: stop when the energy falls by less than this fraction"),
      0.0, 1.0, [](auto& p) -> auto& { return p.fit.tolerance; })));
  // Local cages (the window's Fit panel; its transfer filter makes them as
  // run_pipeline does).
  t.push_back((value<bool>(
      info(Stage::Fit, "fit.local_cages", "--local-cages", "Local cages", Type::Bool,
           "Beyond the paper (its future work): segment S0 into near-rigid parts of S0 -> S1, fit an"
           " oriented box cage to each part the global cage fits worse than the whole source, blend them on T0 with smooth"
           " partition-of-unity weights (global cage elsewhere); a source sequence keeps the parts of its"
           " frame furthest from S0"),
      [](auto& p) -> auto& { return p.local_cages.enabled; })));
  t.push_back((number<int>(
      info(Stage::Fit, "fit.local_parts", "--local-parts", "Local parts", Type::Int,
           "Local cages: rigid motions the source is segmented with (pieces of one motion that do not"
           " touch become separate parts)"),
      1, 64, [](auto& p) -> auto& { return p.local_cages.parts; })));
  t.push_back((number<double>(
      info(Stage::Fit, "fit.local_blend", "--local-blend", "Local blend", Type::Double,
           "Local cages: width of the blend between a local cage and the global one (heat diffusion of"
           " the part memberships on T0), relative to T0's bounding-box diagonal"),
      0.001, 1.0, [](auto& p) -> auto& { return p.local_cages.blend; })));
  t.push_back((number<double>(
      info(Stage::Fit, "fit.local_margin", "--local-margin", "Local fit margin", Type::Double,
           "Local cages: each local cage is also fitted to the source points within this many blend widths"
           " around its part (inside its box), so that where the blend mixes it with its neighbours it follows"
           " the source's motion; 0: the part's points only"),
      0.0, 10.0, [](auto& p) -> auto& { return p.local_cages.margin; })));
  t.push_back((number<double>(
      info(Stage::Fit, "fit.local_anchor", "--local-anchor", "Local anchor", Type::Double,
           "Local cages: blend the maps' face gradients (rotations as quaternions, stretches linearly) and"
           " integrate them, held to the linear blend over lengths beyond this fraction of T0's diagonal, so"
           " that a joint between two boxes does not collapse (it moves the parts a little from where their"
           " cages put them); 0: the linear blend"),
      0.0, 10.0, [](auto& p) -> auto& { return p.local_cages.anchor; })));
  t.push_back(not_in_panel(value<bool>(
      info(Stage::Fit, "sequence.check_frames", "--check-frames", "Check every frame", Type::Bool,
           "Source sequences: check every frame's output for inverted faces and the deformed cage for "
           "self-intersections (paper Fig. 18), which costs more than the frame's transfer; off: the first frame only"),
      [](auto& p) -> auto& { return p.sequence.check_frames; })));
  t.push_back(not_in_panel(number<int>(
      info(Stage::Interpolation, "sequence.inbetweens", "--inbetweens", "In-betweens", Type::Int,
           "Source sequences: frames interpolated between consecutive output frames with --interp (0: none)"),
      0, 1000, [](auto& p) -> auto& { return p.sequence.inbetweens; })));
  // Shape-preserving refinement (refinement.h; beyond the paper).
  t.push_back(value<bool>(
      info(Stage::Refine, "refine.enabled", "--refine", "Refine", Type::Bool,
           "As-rigid-as-possible refinement of the transferred target towards T0's local shape with a"
           " weak pull to T1 (Sorkine and Alexa 2007), then local repair of inverted faces: writes T_ref"),
      [](auto& p) -> auto& { return p.refine; }));
  t.push_back(number<double>(
      info(Stage::Refine, "refine.weight", "--refine-weight", "Pull weight", Type::Double,
           "Dimensionless weight of the area-weighted mean of |x - x_T1|^2: smaller keeps T0's local shape"
           " more and follows the cage less"),
      1e-8, 1e6, [](auto& p) -> auto& { return p.refinement.weight; }));
  t.push_back(number<int>(
      info(Stage::Refine, "refine.iterations", "--refine-iterations", "Iterations", Type::Int,
           "Local/global ARAP steps at most"),
      0, 100000, [](auto& p) -> auto& { return p.refinement.max_iterations; }));
  t.push_back(not_in_panel(number<double>(
      info(Stage::Refine, "refine.tolerance", "--refine-tolerance", "Tolerance", Type::Double,
           "Stop when one ARAP step lowers the energy by less than this fraction"),
      0.0, 1.0, [](auto& p) -> auto& { return p.refinement.relative_tolerance; })));
  t.push_back(not_in_panel(value<bool>(
      info(Stage::Refine, "sequence.refine_warm_start", "--refine-warm-start", "Warm start", Type::Bool,
           "Source sequences: refine each frame from the previous frame's refinement offset moved with this"
           " frame's T1 when that has the lower energy; off: every frame from its own T1, as a single pose"),
      [](auto& p) -> auto& { return p.sequence.refine_warm_start; })));
  t.push_back(value<bool>(
      info(Stage::Refine, "refine.repair", "--repair-folds", "Repair folds", Type::Bool,
           "Re-place the neighbourhood of each face still inverted by T0's and relax it locally"),
      [](auto& p) -> auto& { return p.refinement.repair_folds; }));
  t.push_back(number<int>(
      info(Stage::Refine, "refine.repair_rings", "--repair-rings", "Repair rings", Type::Int,
           "Fold repair: the neighbourhood grows up to this many vertex rings"),
      1, 100, [](auto& p) -> auto& { return p.refinement.repair_max_rings; }));
  t.push_back(not_in_panel(number<double>(
      info(Stage::Refine, "refine.area_band", "--refine-area-band", "Area band", Type::Double,
           "Area repair: re-place and relax the neighbourhood of each face whose log2(area / T0's area)"
           " is out of +-this band, kept where it lowers the faces out of the band and folds none (issue"
           " 15's limbs); 0: off"),
      0.0, 10.0, [](auto& p) -> auto& { return p.refinement.area_band; })));
  t.push_back(not_in_panel(number<int>(
      info(Stage::Refine, "refine.area_rings", "--area-repair-rings", "Area repair rings", Type::Int,
           "Area repair: the neighbourhood grows 1, 2, 4, ... vertex rings up to this many; 0: off"),
      0, 100, [](auto& p) -> auto& { return p.refinement.area_max_rings; })));
  // Detail optimisation (paper Eq. 5).
  t.push_back(value<bool>(
      info(Stage::Detail, "detail.enabled", "--optimize", "Optimise", Type::Bool,
           "Detail-preserving optimisation of the transferred target (paper Eq. 5): writes T_op"),
      [](auto& p) -> auto& { return p.optimize; }));
  t.push_back(number<double>(
      info(Stage::Detail, "detail.omega", "--omega", "Omega", Type::Double,
           "Weight omega of |x - x1|^2 in paper Eq. 5 (dimensionless): smaller restores more"
           " detail and lets the shape drift more"),
      1e-6, 1e6, [](auto& p) -> auto& { return p.detail.omega; }));
  t.push_back(number<int>(
      info(Stage::Detail, "detail.max_iterations", "--detail-iterations", "Iterations", Type::Int,
           "Alternation steps of the detail optimisation at most"),
      1, 100000, [](auto& p) -> auto& { return p.detail.max_iterations; }));
  t.push_back(not_in_panel(number<double>(
      info(Stage::Detail, "detail.relative_tolerance", "--detail-tolerance", "Tolerance",
           Type::Double, "Stop when the energy of Eq. 5 falls by less than this fraction"),
      0.0, 1.0, [](auto& p) -> auto& { return p.detail.relative_tolerance; })));
  t.push_back(not_in_panel(number<double>(
      info(Stage::Detail, "detail.area_guard", "--detail-area-guard", "Area guard", Type::Double,
           "Put the input's positions back around faces that Eq. 5 pushed out of +-this band of"
           " log2(area / T0's area) while its input had them inside (issue 15's limbs); 0: only"
           " around faces it folds"),
      0.0, 10.0, [](auto& p) -> auto& { return p.detail.area_guard; })));
  // Interpolation (paper Sec. 3.4, Eq. 6).
  t.push_back(number<int>(
      info(Stage::Interpolation, "interpolation.frames", "--frames", "Frames", Type::Int,
           "Intermediate frames of the path T0 -> result (both ends are written too); 0: no path"),
      0, 1000, [](auto& p) -> auto& { return p.interpolation.frames; }));
  t.push_back(choice(
      info(Stage::Interpolation, "interpolation.method", "--interp", "Method", Type::Choice,
           "Shape-space path: geodesic (paper Eq. 6, Kilian et al. 2007), as-rigid-as-possible, or"
           " linear"),
      kInterpolationMethodNames, [](auto& p) -> auto& { return p.interpolation.method; }));
  t.push_back(value<bool>(
      info(Stage::Interpolation, "interpolation.blend_rigid", "--blend-rigid", "Blend rigid",
           Type::Bool,
           "Take the best similarity T0 -> result out first and blend it back along the path"),
      [](auto& p) -> auto& { return p.interpolation.blend_rigid; }));
  t.push_back(not_in_panel(value<bool>(
      info(Stage::Interpolation, "interpolation.isotropic_preconditioner", "--isotropic-preconditioner",
           "Isotropic preconditioner", Type::Bool,
           "Geodesic: precondition with an isotropic stiffness per edge (a V by V factor); off: the"
           " metric's anisotropic one (3 V by 3 V)"),
      [](auto& p) -> auto& { return p.interpolation.isotropic_preconditioner; })));
  {
    // MiB in the table, bytes in the options.
    ParameterInfo p = info(Stage::Interpolation, "interpolation.memory_limit", "--memory-limit", "Memory limit",
                           Type::Int,
                           "Memory the path may take, in MiB; a path estimated to need more is refused before it "
                           "allocates (0: the memory available)");
    p.minimum = 0;
    p.maximum = 1 << 24;
    p.in_panel = false;
    p.get = [](const PipelineParams& params) {
      return json(static_cast<int>(params.interpolation.memory_limit >> 20));
    };
    p.put = [](PipelineParams& params, const json& v) {
      params.interpolation.memory_limit = static_cast<std::size_t>(v.get<int>()) << 20;
    };
    t.push_back(std::move(p));
  }
  return t;
}

std::string describe(const json& v) {
  if (v.is_string()) return "'" + v.get<std::string>() + "'";
  return v.dump();
}

[[noreturn]] void fail(const std::string& origin, const ParameterInfo& p, const std::string& why) {
  throw Error(ErrorKind::InvalidArgument, origin + ": " + p.key + ": " + why);
}

std::string range_text(const ParameterInfo& p) {
  std::ostringstream os;
  os.precision(12);
  os << "[" << p.minimum << ", " << p.maximum << "]";
  return os.str();
}

// The checked, normalised value (integers as integers).
json checked(const ParameterInfo& p, const json& v, const std::string& origin) {
  switch (p.type) {
    case Type::Bool:
      if (!v.is_boolean()) fail(origin, p, describe(v) + " is not true or false");
      return v;
    case Type::Int: {
      if (!v.is_number()) fail(origin, p, describe(v) + " is not a number");
      const double d = v.get<double>();
      if (!std::isfinite(d) || d != std::floor(d))
        fail(origin, p, describe(v) + " is not a whole number");
      if (d < p.minimum || d > p.maximum)
        fail(origin, p, describe(v) + " is outside " + range_text(p));
      return json(static_cast<int>(d));
    }
    case Type::Double: {
      if (!v.is_number()) fail(origin, p, describe(v) + " is not a number");
      const double d = v.get<double>();
      if (!std::isfinite(d)) fail(origin, p, describe(v) + " is not a finite number");
      if (d < p.minimum || d > p.maximum)
        fail(origin, p, describe(v) + " is outside " + range_text(p));
      return json(d);
    }
    case Type::Choice: {
      if (!v.is_string()) fail(origin, p, describe(v) + " is not a name");
      const std::string s = v.get<std::string>();
      for (const auto& c : p.choices)
        if (c == s) return v;
      std::string list;
      for (std::size_t i = 0; i < p.choices.size(); ++i)
        list += (i ? (i + 1 == p.choices.size() ? " or " : ", ") : "") + p.choices[i];
      fail(origin, p, describe(v) + " is not one of " + list);
    }
    case Type::Path:
      if (!v.is_string()) fail(origin, p, describe(v) + " is not a path");
      return v;
    case Type::Matrix: {
      if (!v.is_array() || (v.size() != 12 && v.size() != 16))
        fail(origin, p, "12 or 16 numbers (row-major) expected");
      for (const auto& x : v)
        if (!x.is_number() || !std::isfinite(x.get<double>()))
          fail(origin, p, describe(x) + " is not a finite number");
      return v;
    }
  }
  return v;
}

}  // namespace

const std::vector<ParameterInfo>& parameter_table() {
  static const std::vector<ParameterInfo> table = make_table();
  return table;
}

const ParameterInfo& parameter_info(const std::string& key) {
  for (const ParameterInfo& p : parameter_table())
    if (p.key == key) return p;
  throw Error(ErrorKind::InvalidArgument, "unknown parameter '" + key + "'");
}

json parameter_default(const ParameterInfo& info) { return info.get(PipelineParams{}); }

json get_parameter(const PipelineParams& params, const std::string& key) {
  return parameter_info(key).get(params);
}

void set_parameter(PipelineParams& params, const std::string& key, const json& value,
                   const std::string& origin) {
  const ParameterInfo& p = parameter_info(key);
  p.put(params, checked(p, value, origin));
}

void set_parameter_text(PipelineParams& params, const std::string& key, const std::string& text,
                        const std::string& origin) {
  const ParameterInfo& p = parameter_info(key);
  auto number = [&](const std::string& s) {
    errno = 0;
    char* end = nullptr;
    const double d = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size()) fail(origin, p, "'" + s + "' is not a number");
    if (!std::isfinite(d)) fail(origin, p, "'" + s + "' is not a finite number");
    return d;
  };
  json v;
  switch (p.type) {
    case Type::Bool:
      if (text == "true" || text == "1" || text == "yes" || text == "on")
        v = true;
      else if (text == "false" || text == "0" || text == "no" || text == "off")
        v = false;
      else
        fail(origin, p, "'" + text + "' is not true or false");
      break;
    case Type::Int:
    case Type::Double:
      v = number(text);
      break;
    case Type::Choice:
    case Type::Path:
      v = text;
      break;
    case Type::Matrix: {
      v = json::array();
      std::string s = text;
      for (char& c : s)
        if (c == ',') c = ' ';
      std::istringstream in(s);
      for (std::string tok; in >> tok;) v.push_back(number(tok));
      break;
    }
  }
  set_parameter(params, key, v, origin);
}

void validate_parameters(const PipelineParams& params, const std::string& origin) {
  for (const ParameterInfo& p : parameter_table()) (void)checked(p, p.get(params), origin);
}

std::string parameter_help(const ParameterInfo& p) {
  std::string h = p.help + " (default: ";
  const json d = parameter_default(p);
  h += d.is_string() ? d.get<std::string>() : d.dump();
  if (p.type == Type::Choice) {
    h += "; ";
    for (std::size_t i = 0; i < p.choices.size(); ++i) h += (i ? "|" : "") + p.choices[i];
  } else if (p.type == Type::Int || p.type == Type::Double) {
    h += "; " + range_text(p);
  }
  return h + ")";
}

}  // namespace cagex
