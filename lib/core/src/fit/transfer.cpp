// Transfer (paper Eq. 4) and the checks of its failure case (paper Fig. 18).
#include "cagex/fit/transfer.h"

#include "cagex/cage/cage_builder.h"
#include "cagex/mesh/error.h"

namespace cagex {

Eigen::MatrixX3d transfer(const CageCoordinates& coords_t0, const Cage& rest_cage, const Eigen::MatrixX3d& deformed_V) {
  if (deformed_V.rows() != rest_cage.V.rows())
    throw Error(ErrorKind::Mismatch, "transfer: the deformed cage has " + std::to_string(deformed_V.rows()) +
                                         " vertices, the rest cage " + std::to_string(rest_cage.V.rows()));
  return deform(coords_t0, rest_cage, deformed_V);
}

}  // namespace cagex
