// The camera frame of a figure (render.h), apart so that headers without
// VTK (screenshots.h) can name it.
#pragma once

#include <Eigen/Core>

namespace cagex::vtk {

// Camera frame from the principal axes of P (N by 3), each snapped to the
// nearest world axis: the model's longest axis runs across the image (to the
// right along +), its second axis up (+), and the view looks along the third
// (the thinnest) one, (right, up, towards viewer) right-handed.
struct ViewFrame {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  Eigen::Vector3d towards_viewer = Eigen::Vector3d::UnitZ();  // unit, from centre to camera
};

}  // namespace cagex::vtk
