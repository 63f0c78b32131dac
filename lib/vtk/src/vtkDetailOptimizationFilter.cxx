#include "cagex/vtk/vtkDetailOptimizationFilter.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "cagex/shape/detail_optimization.h"
#include "cagex/quality/quality.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/stage_data.h"
#include "stage_common.h"

vtkStandardNewMacro(vtkDetailOptimizationFilter);

vtkDetailOptimizationFilter::vtkDetailOptimizationFilter() { this->SetNumberOfInputPorts(2); }
vtkDetailOptimizationFilter::~vtkDetailOptimizationFilter() = default;

namespace {
bool same_mesh(const cagex::SurfaceMesh& a, const cagex::SurfaceMesh& b) {
  return a.V.rows() == b.V.rows() && a.V == b.V && a.face_starts() == b.face_starts() &&
         a.face_vertices() == b.face_vertices();
}
}  // namespace

int vtkDetailOptimizationFilter::RequestData(vtkInformation*, vtkInformationVector** in, vtkInformationVector* out) {
  vtkPolyData* t0 = vtkPolyData::GetData(in[0]);
  vtkPolyData* t1 = vtkPolyData::GetData(in[1]);
  vtkPolyData* output = vtkPolyData::GetData(out);
  if (!t0 || !t1) {
    vtkErrorMacro(<< "detail optimisation: needs T0 (port 0) and T1 (port 1)");
    return 0;
  }
  return cagex::vtk::run_stage(this, "detail optimisation", [&] {
    namespace cv = cagex::vtk;
    cagex::vtk::shallow_copy_without_warnings(output, t1);
    this->Result = cagex::DetailResult{};
    this->InvertedFaces = 0;
    this->Warnings.clear();
    if (!this->Enabled) return;
    cagex::SurfaceMesh rest = cv::from_polydata(t0, "T0");
    cv::AlgorithmProgress progress(this);
    // The same T0 (an omega change, or a re-run of the stages after it): the
    // optimiser is kept and only refactorised for a new omega.
    if (this->Optimizer && same_mesh(rest, this->CachedT0) &&
        cagex::DetailOptimizer::reusable(this->Optimizer->options(), this->Options)) {
      this->Optimizer->set_options(this->Options);
      ++this->OptimizersReused;
    } else {
      this->Optimizer.reset();
      this->CachedT0 = std::move(rest);
      this->Optimizer = std::make_unique<cagex::DetailOptimizer>(this->CachedT0, this->Options, &progress);
      ++this->OptimizersBuilt;
    }
    cagex::DetailStage st =
        cagex::optimize_target(this->CachedT0, cv::from_polydata(t1, "T1"), *this->Optimizer, {}, &progress);
    cv::set_points(output, st.T_op.V);
    cv::attach_map(output, cagex::magnitude_map("detail_loss", "Detail loss | |Lx| - |L x0| |",
                                                this->Optimizer->detail_loss(st.T_op.V)));
    auto energy = vtkSmartPointer<vtkDoubleArray>::New();
    energy->SetName("detail_energy");
    for (double e : st.detail.energy) energy->InsertNextValue(e);
    output->GetFieldData()->RemoveArray("detail_energy");
    output->GetFieldData()->AddArray(energy);
    cv::set_field_scalar(output, "detail_iterations", st.detail.iterations);
    cv::set_field_scalar(output, "detail_converged", st.detail.converged ? 1.0 : 0.0);
    cv::set_field_scalar(output, "inverted_face_count", static_cast<double>(st.inverted_faces));
    for (const std::string& w : st.warnings) cv::add_warning(output, w);
    this->Result = std::move(st.detail);
    this->InvertedFaces = st.inverted_faces;
    this->Warnings = std::move(st.warnings);
  });
}

void vtkDetailOptimizationFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Enabled: " << this->Enabled << "\n"
     << indent << "Omega: " << this->Options.omega << "\n"
     << indent << "MaxIterations: " << this->Options.max_iterations << "\n"
     << indent << "RelativeTolerance: " << this->Options.relative_tolerance << "\n";
}
