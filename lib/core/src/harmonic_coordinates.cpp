#include "cage_geometry.h"
#include "cagex/error.h"
namespace cagex::coords_internal {
CageCoordinates harmonic_coordinates(const Eigen::MatrixX3d&, const Cage&,
                                     const CoordinateOptions&, Progress*) {
  throw Error(ErrorKind::InvalidArgument, "harmonic coordinates: not implemented yet");
}
}  // namespace cagex::coords_internal
