#include "cagex/vtk/vtkCageTransferFilter.h"

#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "cagex/transfer.h"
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
    const Eigen::MatrixX3d V1 = cv::points_of(deformed);
    if (V1.rows() != c.V.rows())
      throw cagex::Error(cagex::ErrorKind::Mismatch, "deformed cage has " + std::to_string(V1.rows()) +
                                                         " vertices, the rest cage " + std::to_string(c.V.rows()));
    const cagex::CageCoordinates coords = cv::coordinates_of(t0, "T0");
    this->UpdateProgress(0.1);
    const Eigen::MatrixX3d T1 = cagex::transfer(coords, c, V1);
    const cagex::SurfaceMesh mesh = cv::from_polydata(t0, "T0");
    const cagex::TransferCheck check = cagex::check_transfer(c, V1, mesh, T1);
    cagex::vtk::shallow_copy_without_warnings(output, t0);
    for (const char* n : {"cage_phi", "cage_psi", "cage_rest_face_normals", "cage_coordinate_kind", "cage_outside"})
      output->GetFieldData()->RemoveArray(n);  // T1 is not where the coordinates were taken
    cv::set_points(output, T1);
    cv::set_field_scalar(output, "inverted_face_count", check.inverted_faces);
    cv::set_field_scalar(output, "deformed_cage_self_intersections", check.deformed_cage_self_intersections);
    if (check.deformed_cage_self_intersections > 0)
      cv::add_warning(output, "the fitted cage intersects itself (" +
                                  std::to_string(check.deformed_cage_self_intersections) +
                                  " triangle pairs): try a regularised fit");
    if (check.inverted_faces > 0)
      cv::add_warning(output, std::to_string(check.inverted_faces) + " faces of T1 are inverted");
    this->UpdateProgress(1.0);
  });
}

void vtkCageTransferFilter::PrintSelf(ostream& os, vtkIndent indent) { this->Superclass::PrintSelf(os, indent); }
