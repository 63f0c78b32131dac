#include "cagex/vtk/vtkReferenceErrorFilter.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <cmath>
#include <exception>

#include "cagex/quality/distortion.h"
#include "cagex/quality/quality.h"
#include "cagex/vtk/convert.h"

vtkStandardNewMacro(vtkReferenceErrorFilter);

vtkReferenceErrorFilter::vtkReferenceErrorFilter() { this->SetNumberOfInputPorts(2); }

int vtkReferenceErrorFilter::FillInputPortInformation(int port, vtkInformation* info) {
  // The reference only needs points (any vtkPointSet).
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), port == 0 ? "vtkPolyData" : "vtkPointSet");
  return 1;
}

int vtkReferenceErrorFilter::RequestData(vtkInformation*, vtkInformationVector** inputVector,
                                         vtkInformationVector* outputVector) {
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0]);
  vtkPointSet* reference = vtkPointSet::GetData(inputVector[1]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  if (!reference) {
    vtkErrorMacro(<< "reference error: no reference on input port 1");
    return 0;
  }
  try {
    const Eigen::MatrixX3d X = cagex::vtk::points_of(input), R = cagex::vtk::points_of(reference);
    const cagex::QualityMap m = cagex::reference_error_map(X, R);
    cagex::vtk::shallow_copy_without_warnings(output, input);
    cagex::vtk::attach_map(output, m);
    output->GetPointData()->SetActiveScalars(m.name.c_str());
    const cagex::ReferenceError e = cagex::reference_error(X, R);  // the metrics' numbers
    cagex::vtk::set_field_scalar(output, "reference_error_rms", e.rms);
    cagex::vtk::set_field_scalar(output, "reference_error_max", e.max);
  } catch (const std::exception& e) {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

void vtkReferenceErrorFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
}
