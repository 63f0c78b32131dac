#include "cagex/vtk/vtkCageTransferFilter.h"

#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "cagex/mesh/error.h"
#include "cagex/pipeline/option_equality.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/stage_data.h"
#include "stage_common.h"

vtkStandardNewMacro(vtkCageTransferFilter);

vtkCageTransferFilter::vtkCageTransferFilter() { this->SetNumberOfInputPorts(6); }

int vtkCageTransferFilter::FillInputPortInformation(int port, vtkInformation* info) {
  if (!this->Superclass::FillInputPortInformation(port, info)) return 0;
  if (port >= 3) info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);  // only for local cages
  return 1;
}

void vtkCageTransferFilter::SetLocalCages(const cagex::LocalCageOptions& local, cagex::CoordinateKind kind,
                                          const cagex::CoordinateOptions& coord_options,
                                          const cagex::FitOptions& fit) {
  const bool same = local == this->Local &&
                    (!local.enabled || (kind == this->Kind && coord_options == this->CoordOptions && fit == this->Fit));
  this->Local = local;
  this->Kind = kind;
  this->CoordOptions = coord_options;
  this->Fit = fit;
  if (!same) this->Modified();
}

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
    const Eigen::MatrixX3d deformed_V = cv::points_of(deformed);
    const cagex::SurfaceMesh T0 = cv::from_polydata(t0, "T0");
    this->LocalApplied = false;
    this->LocalResult = cagex::LocalCages{};
    if (this->Local.enabled) {
      // The same calls as run_pipeline's (pipeline.cpp), so the window gives
      // cagex run's T1.
      vtkPolyData* source = vtkPolyData::GetData(in[3]);
      vtkPolyData* pose = vtkPolyData::GetData(in[4]);
      if (!source || !pose)
        throw cagex::Error(cagex::ErrorKind::InvalidArgument,
                           "transfer: local cages need the aligned S0 with its coordinates and the aligned S1");
      const cagex::SurfaceMesh S0 = cv::from_polydata(source, "aligned S0");
      const Eigen::MatrixX3d S1 = cv::points_of(pose);
      const cagex::CageCoordinates cs = cv::coordinates_of(source, "aligned S0");
      cv::AlgorithmProgress progress(this);
      const cagex::RigidSegmentation segmentation = cagex::segment_rigid_parts(S0, S1, this->Local.parts);
      // The parts are ranked by the fitted cage's residual, before any correction.
      vtkPolyData* fitted = vtkPolyData::GetData(in[5]);
      const Eigen::MatrixX3d ranking_V = fitted ? cv::points_of(fitted) : deformed_V;
      if (ranking_V.rows() != deformed_V.rows())
        throw cagex::Error(cagex::ErrorKind::Mismatch, "transfer: the fitted cage does not match the deformed cage");
      this->LocalResult = cagex::fit_local_cages(S0, S1, segmentation, cs, c, ranking_V, T0,
                                                 cagex::transfer(coords, c, deformed_V), this->Kind,
                                                 this->CoordOptions, this->Fit, this->Local, &progress);
      this->LocalApplied = true;
    }
    cagex::TransferStage st =
        cagex::transfer_target(coords, c, deformed_V, T0, this->LocalApplied ? &this->LocalResult : nullptr);
    // The positions stay: the window's cage editing blends its preview with them.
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
