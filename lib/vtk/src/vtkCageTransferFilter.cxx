#include "cagex/vtk/vtkCageTransferFilter.h"

#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "cagex/pipeline/pipeline.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/stage_data.h"
#include "stage_common.h"

vtkStandardNewMacro(vtkCageTransferFilter);

vtkCageTransferFilter::vtkCageTransferFilter() { this->SetNumberOfInputPorts(3); }

int vtkCageTransferFilter::RequestData(vtkInformation*, vtkInformationVector** in, vtkInformationVector* out) {
  vtkPolyData* t0 = vtkPolyData::GetData(in[0]);
  vtkPolyData* cage = vtkPolyData::GetData(in[1]);
  vtkPolyData* deformed = vtkPolyData::GetData(in[2]);
  vtkPolyData* output = vtkPolyData::GetData(out);
  if (!t0 || !cage || !deformed) {
    vtkErrorMacro(<< "transfer: needs T0 with coordinates (port 0), the rest cage (port 1) and the deformed cage (port 2)");
    return 0;
  }
  return cagex::vtk::run_stage(this, "transfer", [&] {
    namespace cv = cagex::vtk;
    const cagex::Cage c = cv::cage_from_polydata(cage);
    const cagex::CageCoordinates coords = cv::coordinates_of(t0, "T0");
    this->UpdateProgress(0.1);
    cagex::TransferStage st =
        cagex::transfer_target(coords, c, cv::points_of(deformed), cv::from_polydata(t0, "T0"));
    this->Check = st.check;
    this->Warnings = st.warnings;
    cagex::vtk::shallow_copy_without_warnings(output, t0);
    for (const char* n : {"cage_phi", "cage_psi", "cage_rest_face_normals", "cage_coordinate_kind", "cage_outside"})
      output->GetFieldData()->RemoveArray(n);  // T1 is not where the coordinates were taken
    cv::set_points(output, st.T1.V);
    cv::set_field_scalar(output, "inverted_face_count", st.check.inverted_faces);
    cv::set_field_scalar(output, "deformed_cage_self_intersections", st.check.deformed_cage_self_intersections);
    for (const std::string& w : st.warnings) cv::add_warning(output, w);
    for (const std::string& w : st.check.fold_warnings) cv::add_warning(output, w);
    this->UpdateProgress(1.0);
  });
}

void vtkCageTransferFilter::PrintSelf(ostream& os, vtkIndent indent) { this->Superclass::PrintSelf(os, indent); }
