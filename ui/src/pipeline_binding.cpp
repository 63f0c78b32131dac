// The pipeline's filters and their parameters.
//
// Every stage is lib/vtk's filter for it (issue 6); the parameters go through
// the filters' Set/Get methods and carry lib/core's names, choices and
// defaults, so the project file is the command line's.
#include "pipeline_binding.h"

#include <map>
#include <memory>

#include <vtkExecutive.h>
#include <vtkPolyData.h>

#include "cagex/alignment.h"
#include "cagex/cage_builder.h"
#include "cagex/cage_fit.h"
#include "cagex/coordinates.h"
#include "cagex/interpolation.h"
#include "cagex/vtk/vtkCageAlignmentFilter.h"
#include "cagex/vtk/vtkCageCoordinatesFilter.h"
#include "cagex/vtk/vtkCageFitFilter.h"
#include "cagex/vtk/vtkCageSource.h"
#include "cagex/vtk/vtkCageTransferFilter.h"
#include "cagex/vtk/vtkDetailOptimizationFilter.h"
#include "cagex/vtk/vtkShapeInterpolationFilter.h"

namespace cagex::ui {
namespace {

// lib/vtk's stage filters (issue 6), wired as the paper's pipeline.
void build_real_branch(StagePipeline& p, StageBranch& b) {
  auto s0 = p.producers[0]->GetOutputPort(), s1 = p.producers[1]->GetOutputPort(),
       t0 = p.producers[2]->GetOutputPort();
  auto align = vtkSmartPointer<vtkCageAlignmentFilter>::New();
  align->SetSourceRestConnection(s0);
  align->SetSourcePoseConnection(s1);
  align->SetTargetConnection(t0);
  auto cage = vtkSmartPointer<vtkCageSource>::New();  // models: aligned S0 and T0 (joint cage)
  cage->AddInputConnection(0, align->GetOutputPort(0));
  cage->AddInputConnection(0, t0);
  auto coords_source = vtkSmartPointer<vtkCageCoordinatesFilter>::New();
  coords_source->SetInputConnection(0, align->GetOutputPort(0));
  coords_source->SetCageConnection(cage->GetOutputPort());
  auto coords_target = vtkSmartPointer<vtkCageCoordinatesFilter>::New();
  coords_target->SetInputConnection(0, t0);
  coords_target->SetCageConnection(cage->GetOutputPort());
  auto fit = vtkSmartPointer<vtkCageFitFilter>::New();
  fit->SetInputConnection(0, coords_source->GetOutputPort());
  fit->SetSourcePoseConnection(align->GetOutputPort(1));
  fit->SetCageConnection(cage->GetOutputPort());
  auto transfer = vtkSmartPointer<vtkCageTransferFilter>::New();
  transfer->SetInputConnection(0, coords_target->GetOutputPort());
  transfer->SetCageConnection(cage->GetOutputPort());
  transfer->SetDeformedCageConnection(fit->GetOutputPort());
  auto optimise = vtkSmartPointer<vtkDetailOptimizationFilter>::New();
  optimise->SetInputConnection(0, t0);
  optimise->SetTransferredConnection(transfer->GetOutputPort());
  auto interpolate = vtkSmartPointer<vtkShapeInterpolationFilter>::New();
  interpolate->SetInputConnection(0, t0);
  interpolate->SetTargetConnection(optimise->GetOutputPort());

  b.algorithms[int(StageId::Align)] = {align};
  b.algorithms[int(StageId::Cage)] = {cage};
  b.algorithms[int(StageId::Coordinates)] = {coords_source, coords_target};
  b.algorithms[int(StageId::Fit)] = {fit};
  b.algorithms[int(StageId::Transfer)] = {transfer};
  b.algorithms[int(StageId::Optimise)] = {optimise};
  b.algorithms[int(StageId::Interpolate)] = {interpolate};
  b.interpolate = interpolate;
  vtkShapeInterpolationFilter* path = interpolate;
  // NumberOfFrames counts the intermediate frames; both ends are shown too.
  b.frame_count = [path] { return path->GetNumberOfFrames() + 2; };
  b.update_frame = [path](int i) {
    path->SetFrameIndex(i);
    return path->GetExecutive()->Update() != 0;
  };
  b.aligned_s0 = align->GetOutputPort(0);
  b.aligned_s1 = align->GetOutputPort(1);
  b.cage = cage->GetOutputPort();
  b.deformed_cage = fit->GetOutputPort();
  b.t1 = transfer->GetOutputPort();
  b.t_op = optimise->GetOutputPort();
}

struct RealAccess {
  std::function<QVariant(vtkAlgorithm*)> get;
  std::function<void(vtkAlgorithm*, const QVariant&)> set;
};

template <class F, class Get, class Set>
RealAccess access(Get get, Set set) {
  return {[get](vtkAlgorithm* a) { return QVariant(get(F::SafeDownCast(a))); },
          [set](vtkAlgorithm* a, const QVariant& v) { set(F::SafeDownCast(a), v); }};
}

QString qs(const char* s) { return QString::fromLatin1(s); }

// The filters take lib/core's enums as ints; names through lib/core's
// to_string / *_from_string, so that they match the command line.
const RealAccess* real_access(StageId stage, const QString& key) {
  using A = vtkCageAlignmentFilter;
  static const std::map<std::pair<int, QString>, RealAccess> table = {
      {{int(StageId::Align), "mode"},
       access<A>([](A* f) { return qs(to_string(AlignMode(f->GetMode()))); },
                 [](A* f, const QVariant& v) { f->SetMode(int(align_mode_from_string(v.toString().toStdString()))); })},
      {{int(StageId::Align), "flip_x"},
       access<A>([](A* f) { return f->GetFlips()[0] != 0; },
                 [](A* f, const QVariant& v) { f->SetFlips(v.toBool(), f->GetFlips()[1], f->GetFlips()[2]); })},
      {{int(StageId::Align), "flip_y"},
       access<A>([](A* f) { return f->GetFlips()[1] != 0; },
                 [](A* f, const QVariant& v) { f->SetFlips(f->GetFlips()[0], v.toBool(), f->GetFlips()[2]); })},
      {{int(StageId::Align), "flip_z"},
       access<A>([](A* f) { return f->GetFlips()[2] != 0; },
                 [](A* f, const QVariant& v) { f->SetFlips(f->GetFlips()[0], f->GetFlips()[1], v.toBool()); })},
      {{int(StageId::Align), "scale"},
       access<A>([](A* f) { return f->GetScaleToTarget() != 0; },
                 [](A* f, const QVariant& v) { f->SetScaleToTarget(v.toBool()); })},
      {{int(StageId::Cage), "kind"},
       access<vtkCageSource>([](vtkCageSource* f) { return qs(to_string(CageKind(f->GetCageKind()))); },
                             [](vtkCageSource* f, const QVariant& v) {
                               f->SetCageKind(int(cage_kind_from_string(v.toString().toStdString())));
                             })},
      {{int(StageId::Cage), "vertices"},
       access<vtkCageSource>([](vtkCageSource* f) { return f->GetVertexBudget(); },
                             [](vtkCageSource* f, const QVariant& v) { f->SetVertexBudget(v.toInt()); })},
      {{int(StageId::Cage), "margin"},
       access<vtkCageSource>([](vtkCageSource* f) { return f->GetMargin(); },
                             [](vtkCageSource* f, const QVariant& v) { f->SetMargin(v.toDouble()); })},
      {{int(StageId::Cage), "file"},
       access<vtkCageSource>([](vtkCageSource* f) { return QString::fromUtf8(f->GetFileName() ? f->GetFileName() : ""); },
                             [](vtkCageSource* f, const QVariant& v) {
                               const QByteArray s = v.toString().toUtf8();
                               f->SetFileName(s.isEmpty() ? nullptr : s.constData());
                             })},
      {{int(StageId::Coordinates), "kind"},
       access<vtkCageCoordinatesFilter>(
           [](vtkCageCoordinatesFilter* f) { return qs(to_string(CoordinateKind(f->GetCoordinateKind()))); },
           [](vtkCageCoordinatesFilter* f, const QVariant& v) {
             f->SetCoordinateKind(int(coordinate_kind_from_string(v.toString().toStdString())));
           })},
      {{int(StageId::Fit), "mode"},
       access<vtkCageFitFilter>([](vtkCageFitFilter* f) { return qs(to_string(FitMode(f->GetFitMode()))); },
                                [](vtkCageFitFilter* f, const QVariant& v) {
                                  f->SetFitMode(int(fit_mode_from_string(v.toString().toStdString())));
                                })},
      {{int(StageId::Fit), "regularizer"},
       access<vtkCageFitFilter>([](vtkCageFitFilter* f) { return qs(to_string(Regularizer(f->GetRegularizer()))); },
                                [](vtkCageFitFilter* f, const QVariant& v) {
                                  f->SetRegularizer(int(regularizer_from_string(v.toString().toStdString())));
                                })},
      {{int(StageId::Fit), "weight"},
       access<vtkCageFitFilter>([](vtkCageFitFilter* f) { return f->GetWeight(); },
                                [](vtkCageFitFilter* f, const QVariant& v) { f->SetWeight(v.toDouble()); })},
      {{int(StageId::Optimise), "omega"},
       access<vtkDetailOptimizationFilter>([](vtkDetailOptimizationFilter* f) { return f->GetOmega(); },
                                           [](vtkDetailOptimizationFilter* f, const QVariant& v) {
                                             f->SetOmega(v.toDouble());
                                           })},
      {{int(StageId::Optimise), "iterations"},
       access<vtkDetailOptimizationFilter>([](vtkDetailOptimizationFilter* f) { return f->GetMaxIterations(); },
                                           [](vtkDetailOptimizationFilter* f, const QVariant& v) {
                                             f->SetMaxIterations(v.toInt());
                                           })},
      {{int(StageId::Interpolate), "frames"},
       access<vtkShapeInterpolationFilter>(
           [](vtkShapeInterpolationFilter* f) { return f->GetNumberOfFrames() + 2; },
           [](vtkShapeInterpolationFilter* f, const QVariant& v) { f->SetNumberOfFrames(std::max(0, v.toInt() - 2)); })},
      {{int(StageId::Interpolate), "method"},
       access<vtkShapeInterpolationFilter>(
           [](vtkShapeInterpolationFilter* f) { return qs(to_string(InterpolationMethod(f->GetMethod()))); },
           [](vtkShapeInterpolationFilter* f, const QVariant& v) {
             f->SetMethod(int(interpolation_method_from_string(v.toString().toStdString())));
           })},
  };
  auto it = table.find({int(stage), key});
  return it == table.end() ? nullptr : &it->second;
}

QVariant get_value(const StagePipeline& p, int branch, StageId stage, const ParameterSpec& spec) {
  const RealAccess* a = real_access(stage, spec.key);
  return a ? a->get(p.branches[branch].algorithms[int(stage)][0]) : QVariant();
}

void set_value(StagePipeline& p, int branch, StageId stage, const ParameterSpec& spec,
               const QVariant& value) {
  const RealAccess* a = real_access(stage, spec.key);
  if (a)
    for (auto& alg : p.branches[branch].algorithms[int(stage)]) a->set(alg, value);
}

struct Declared {
  StageId stage;
  ParameterSpec spec;
  QVariant initial;
  bool comparison_owned = false;
};

std::vector<Declared> declared_parameters() {
  using P = ParameterSpec;
  auto spec = [](const char* key, const char* label, P::Kind kind, double lo, double hi,
                 QStringList choices, const char* tip) {
    P s;
    s.key = key, s.label = label, s.kind = kind, s.minimum = lo, s.maximum = hi;
    s.choices = std::move(choices), s.tooltip = tip;
    return s;
  };
  // Names, choices and defaults of lib/core's options (alignment.h,
  // cage_builder.h, coordinates.h, cage_fit.h, detail_optimization.h,
  // interpolation.h), so that the project file is the command line's.
  return {
      {StageId::Align, spec("mode", "Alignment", P::Choice, 0, 0, {"auto", "pca", "none", "pca-flips"},
                            "PCA of the vertices into T0's principal frame (paper 3.1)"), "auto"},
      {StageId::Align, spec("flip_x", "Flip axis 0", P::Bool, 0, 1, {}, "pca-flips: 180-degree flip"), false},
      {StageId::Align, spec("flip_y", "Flip axis 1", P::Bool, 0, 1, {}, "pca-flips: 180-degree flip"), false},
      {StageId::Align, spec("flip_z", "Flip axis 2", P::Bool, 0, 1, {}, "pca-flips: 180-degree flip"), false},
      {StageId::Align, spec("scale", "Scale to target", P::Bool, 0, 1, {}, "uniform scale to T0's size"), false},
      {StageId::Cage, spec("kind", "Cage", P::Choice, 0, 0,
                           {"joint", "custom", "box", "icosahedron", "sphere42", "sphere162", "file"},
                           "cage kind (paper 3.2, Fig. 4-7)"), "joint", true},
      {StageId::Cage, spec("vertices", "Vertex budget", P::Int, 4, 400, {}, "custom / joint cages"), 40},
      {StageId::Cage, spec("margin", "Margin", P::Double, 0, 1, {}, "relative enlargement"), 0.1},
      {StageId::Cage, spec("file", "Cage file", P::Path, 0, 0, {}, "kind 'file': a closed cage mesh"), QString()},
      {StageId::Coordinates, spec("kind", "Coordinates", P::Choice, 0, 0, {"mvc", "gc", "hc"},
                                  "Mean Value (Ju 2005), Green (Lipman 2008), Harmonic (Joshi 2007)"),
       "mvc", true},
      {StageId::Fit, spec("mode", "Fit", P::Choice, 0, 0, {"full", "displacement", "paper"},
                          "cage fit, paper Eq. 4"), "full"},
      {StageId::Fit, spec("regularizer", "Regulariser", P::Choice, 0, 0, {"linear", "affine", "tikhonov", "smoothness", "none"},
                          "towards the source's best linear map, the rest cage, or cage-edge smoothness"), "linear"},
      {StageId::Fit, spec("weight", "Weight", P::Double, 0, 10, {},
                          "scale-free regularisation weight mu (0: off)"), 0.1},
      {StageId::Optimise, spec("omega", "Omega", P::Double, 0, 100, {},
                               "weight of ||x - x1||^2 in the detail energy, paper Eq. 5"), 0.1},
      {StageId::Optimise, spec("iterations", "Iterations", P::Int, 1, 1000, {}, "iteration limit"), 50},
      {StageId::Interpolate, spec("frames", "Frames", P::Int, 2, 200, {}, "frames T0 -> T_op, both ends included"), 10},
      {StageId::Interpolate, spec("method", "Method", P::Choice, 0, 0, {"arap", "linear", "geodesic"},
                                  "interpolation, paper Eq. 6 (Kilian et al. 2007)"), "arap"},
  };
}

}  // namespace

std::unique_ptr<StagePipeline> make_stage_pipeline() {
  auto p = std::make_unique<StagePipeline>();
  for (auto& producer : p->producers) producer = vtkSmartPointer<vtkTrivialProducer>::New();
  for (auto& branch : p->branches) build_real_branch(*p, branch);
  return p;
}

std::array<std::vector<ParameterSpec>, kStageCount> bind_parameters(StagePipeline& pipeline) {
  std::array<std::vector<ParameterSpec>, kStageCount> out;
  StagePipeline* p = &pipeline;
  for (Declared& d : declared_parameters()) {
    ParameterSpec spec = d.spec;
    const StageId stage = d.stage;
    const bool owned = d.comparison_owned;
    ParameterSpec plain = spec;
    spec.get = [p, stage, plain] { return get_value(*p, 0, stage, plain); };
    spec.set = [p, stage, plain, owned](const QVariant& v) {
      set_value(*p, 0, stage, plain, v);
      if (!owned) set_value(*p, 1, stage, plain, v);
    };
    for (int b = 0; b < 2; ++b) set_value(pipeline, b, stage, plain, d.initial);
    out[int(stage)].push_back(std::move(spec));
  }
  // Comparison default: MVC (branch 0) against GC (branch 1), paper Sec. 4.
  set_branch_setting(pipeline, 1, "coords", "gc");
  return out;
}

namespace {
const Declared* owned_setting(const QString& key) {
  static const std::vector<Declared> all = declared_parameters();
  const StageId stage = key == "coords" ? StageId::Coordinates : StageId::Cage;
  if (key != "coords" && key != "cage") return nullptr;
  for (const Declared& d : all)
    if (d.stage == stage && d.spec.key == "kind") return &d;
  return nullptr;
}
}  // namespace

bool set_branch_setting(StagePipeline& pipeline, int branch, const QString& key, const QVariant& value) {
  const Declared* d = owned_setting(key);
  if (!d || !d->spec.choices.contains(value.toString())) return false;
  set_value(pipeline, branch, d->stage, d->spec, value);
  return true;
}

QVariant branch_setting(const StagePipeline& pipeline, int branch, const QString& key) {
  const Declared* d = owned_setting(key);
  return d ? get_value(pipeline, branch, d->stage, d->spec) : QVariant();
}

}  // namespace cagex::ui
