// Transfer (paper Eq. 4) and the checks of its failure case (paper Fig. 18).
#include "cagex/fit/transfer.h"

#include "cagex/cage/cage_builder.h"
#include "cagex/mesh/error.h"

#include <string>

namespace cagex {

Eigen::MatrixX3d transfer(const CageCoordinates& coords_t0, const Cage& rest_cage, const Eigen::MatrixX3d& deformed_V) {
  if (deformed_V.rows() != rest_cage.V.rows())
    throw Error(ErrorKind::Mismatch, "transfer: the deformed cage has " + std::to_string(deformed_V.rows()) +
                                         " vertices, the rest cage " + std::to_string(rest_cage.V.rows()));
  return deform(coords_t0, rest_cage, deformed_V);
}

Eigen::MatrixX3d corrected_cage(const Eigen::MatrixX3d& fitted, const CageCorrection& correction) {
  Eigen::MatrixX3d V = fitted;
  std::vector<char> seen(static_cast<std::size_t>(fitted.rows()), 0);
  for (std::size_t k = 0; k < correction.size(); ++k) {
    const CageVertexOffset& c = correction[k];
    const std::string entry = "cage correction: entry " + std::to_string(k) + ": ";
    if (c.vertex < 0 || c.vertex >= fitted.rows())
      throw Error(ErrorKind::InvalidArgument,
                  entry + "vertex " + std::to_string(c.vertex) + ", but the cage has " +
                      std::to_string(fitted.rows()) +
                      " vertices (a correction made on another cage; reset the cage edits)");
    if (seen[static_cast<std::size_t>(c.vertex)])
      throw Error(ErrorKind::InvalidArgument, entry + "vertex " + std::to_string(c.vertex) + " is listed twice");
    if (!c.offset.allFinite())
      throw Error(ErrorKind::InvalidArgument, entry + "the offset of vertex " + std::to_string(c.vertex) +
                                                  " is not finite");
    seen[static_cast<std::size_t>(c.vertex)] = 1;
    V.row(c.vertex) += c.offset.transpose();
  }
  return V;
}

}  // namespace cagex
