// Cage fit (paper Eq. 3-4) by factorising the small normal matrix, with
// optional Tikhonov or cage-edge smoothness regularisation, and Gauss-Newton on
// the complete Green-coordinates map (Lipman et al. 2008, Eq. 1).
#include "cagex/cage_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "cagex/error.h"
#include "cagex/mesh.h"

namespace cagex {

const char* to_string(FitMode mode) {
  switch (mode) {
    case FitMode::Paper: return "paper";
    case FitMode::Displacement: return "displacement";
    case FitMode::Full: return "full";
  }
  return "full";
}

FitMode fit_mode_from_string(const std::string& s) {
  for (FitMode m : {FitMode::Paper, FitMode::Displacement, FitMode::Full})
    if (s == to_string(m)) return m;
  throw Error(ErrorKind::InvalidArgument, "fit mode '" + s + "': expected paper, displacement or full");
}

const char* to_string(Regularizer r) {
  switch (r) {
    case Regularizer::None: return "none";
    case Regularizer::Tikhonov: return "tikhonov";
    case Regularizer::Smoothness: return "smoothness";
  }
  return "none";
}

Regularizer regularizer_from_string(const std::string& s) {
  for (Regularizer r : {Regularizer::None, Regularizer::Tikhonov, Regularizer::Smoothness})
    if (s == to_string(r)) return r;
  throw Error(ErrorKind::InvalidArgument, "regulariser '" + s + "': expected none, tikhonov or smoothness");
}

Eigen::MatrixXd cage_smoothness_matrix(const Cage& cage) {
  const int Nc = cage.num_vertices();
  std::map<std::pair<int, int>, double> w;
  for (int f = 0; f < cage.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      // The angle at corner k is opposite the edge (k+1, k+2).
      const int o = cage.F(f, k), i = cage.F(f, (k + 1) % 3), j = cage.F(f, (k + 2) % 3);
      const Eigen::Vector3d a = cage.V.row(i) - cage.V.row(o), b = cage.V.row(j) - cage.V.row(o);
      const double cross = a.cross(b).norm();
      const double cot = cross > 0 ? a.dot(b) / cross : 0.0;
      w[std::minmax(i, j)] += 0.5 * cot;
    }
  }
  // Clipped: obtuse pairs would give negative weights, which make the energy
  // indefinite; a small positive floor keeps every edge coupled.
  const double eps = 1e-3;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(Nc, Nc);
  for (const auto& [e, wij] : w) {
    const double c = std::max(eps, wij);
    L(e.first, e.first) += c;
    L(e.second, e.second) += c;
    L(e.first, e.second) -= c;
    L(e.second, e.first) -= c;
  }
  return L;
}

namespace {

const char* const kStage = "fit";

struct Factorised {
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  double rcond = 0.0;
};

Factorised factorise(const Eigen::MatrixXd& M, const std::string& what) {
  Factorised f;
  f.ldlt.compute(M);
  if (f.ldlt.info() != Eigen::Success || !f.ldlt.isPositive())
    throw Error(ErrorKind::NumericalFailure, "fit: the " + what + " could not be factorised (not positive definite)");
  f.rcond = f.ldlt.rcond();
  if (!(f.rcond > 0)) throw Error(ErrorKind::NumericalFailure, "fit: the " + what + " is singular");
  return f;
}

// The Green face term g(V) (Fc by 3, rows s_j n_j) and its Jacobian by central
// differences: G[k] is Fc by 3Nc, d g(:, k) / d x with x = [V(:,0); V(:,1); V(:,2)].
void face_term_jacobian(const Cage& rest, const Eigen::MatrixX3d& V, double h, std::array<Eigen::MatrixXd, 3>& G) {
  const Eigen::Index Nc = V.rows(), Fc = rest.F.rows();
  for (auto& g : G) g.setZero(Fc, 3 * Nc);
  Eigen::MatrixX3d Vp = V;
  for (Eigen::Index i = 0; i < Nc; ++i) {
    for (int l = 0; l < 3; ++l) {
      const double x = V(i, l);
      Vp(i, l) = x + h;
      const Eigen::MatrixX3d gp = green_scaled_normals(rest, Vp);
      Vp(i, l) = x - h;
      const Eigen::MatrixX3d gm = green_scaled_normals(rest, Vp);
      Vp(i, l) = x;
      const Eigen::MatrixX3d d = (gp - gm) / (2.0 * h);
      for (int k = 0; k < 3; ++k) G[k].col(l * Nc + i) = d.col(k);
    }
  }
}

}  // namespace

FitResult fit_cage(const CageCoordinates& coords, const Cage& rest, const Eigen::MatrixX3d& S0,
                   const Eigen::MatrixX3d& S1, const FitOptions& options, Progress* progress) {
  const Eigen::Index N = S0.rows(), Nc = rest.V.rows(), Fc = rest.F.rows();
  if (S1.rows() != N)
    throw Error(ErrorKind::Mismatch, "fit: S0 has " + std::to_string(N) + " vertices but S1 has " +
                                         std::to_string(S1.rows()));
  if (coords.phi.rows() != N || coords.phi.cols() != Nc)
    throw Error(ErrorKind::Mismatch, "fit: the coordinates are " + std::to_string(coords.phi.rows()) + " by " +
                                         std::to_string(coords.phi.cols()) + ", expected " + std::to_string(N) +
                                         " points by " + std::to_string(Nc) + " cage vertices");
  const bool green = coords.psi.cols() > 0;
  if (green && (coords.psi.cols() != Fc || coords.psi.rows() != N))
    throw Error(ErrorKind::Mismatch, "fit: the Green face coordinates do not match the cage faces");
  if (!(options.weight >= 0.0) || !std::isfinite(options.weight))
    throw Error(ErrorKind::InvalidArgument, "fit: regularisation weight must be >= 0");
  report(progress, kStage, 0.0);

  FitResult res;
  res.num_cage_vertices = static_cast<int>(Nc);
  // Work relative to S0's centroid: every coordinate kind reproduces
  // translations, and smaller magnitudes keep the quadratic forms accurate.
  const Eigen::RowVector3d c = S0.colwise().mean();
  const Eigen::MatrixX3d P0 = S0.rowwise() - c, P1 = S1.rowwise() - c, V0 = rest.V.rowwise() - c;
  const Eigen::MatrixXd& A = coords.phi;

  Eigen::MatrixXd AtA = Eigen::MatrixXd::Zero(Nc, Nc);
  AtA.selfadjointView<Eigen::Lower>().rankUpdate(A.transpose());
  AtA = AtA.selfadjointView<Eigen::Lower>();
  const double fro2 = AtA.trace();  // ||A||_F^2
  check_cancelled(progress, kStage);

  // Rank of the unregularised normal matrix (pivoted LDLT: tiny pivots).
  {
    Eigen::LDLT<Eigen::MatrixXd> plain(AtA);
    const Eigen::VectorXd D = plain.vectorD().cwiseAbs();
    const double dmax = D.maxCoeff();
    res.rank = static_cast<int>((D.array() > 1e-12 * dmax).count());
    res.rank_deficient = res.rank < Nc;
  }

  // Regulariser: lambda^2 R with a scale-free weight (cagex FitOptions::weight).
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(Nc, Nc);
  double lambda2 = 0.0;
  if (options.regularizer != Regularizer::None && options.weight > 0) {
    if (options.regularizer == Regularizer::Tikhonov) {
      R.setIdentity();
      lambda2 = options.weight * fro2 / static_cast<double>(Nc);
    } else {
      R = cage_smoothness_matrix(rest);
      lambda2 = options.weight * fro2 / std::max(1e-300, R.trace());
    }
  } else if (res.rank_deficient) {
    // Without regularisation the fit has no unique answer; a vanishing
    // Tikhonov term picks the smallest cage displacement among the minimisers.
    R.setIdentity();
    lambda2 = 1e-10 * fro2 / static_cast<double>(Nc);
    res.warnings.push_back("fit: the normal matrix is rank deficient (rank " + std::to_string(res.rank) + " of " +
                           std::to_string(Nc) + "): the source does not constrain every cage vertex; "
                           "regularise (--regularize) for a stable answer");
  }
  res.lambda2 = lambda2;
  const Factorised M = factorise(AtA + lambda2 * R, "normal matrix");
  res.rcond = M.rcond;
  report(progress, kStage, 0.2);

  // Linear fit: paper mode fits positions with phi only (Eq. 4); the
  // displacement mode fits the pose change, so S1 = S0 gives the rest cage.
  Eigen::MatrixX3d V;
  if (options.mode == FitMode::Paper) {
    const Eigen::MatrixX3d rhs = A.transpose() * P1 + lambda2 * R * V0;
    V = M.ldlt.solve(rhs);
  } else {
    const Eigen::MatrixX3d rhs = A.transpose() * (P1 - P0);
    V = V0 + M.ldlt.solve(rhs);
  }

  const Eigen::MatrixXd& B = coords.psi;
  if (green && options.mode == FitMode::Full) {
    // Gauss-Newton on E(V) = ||A V + B g(V) - P1||^2 + lambda^2 tr(dV^T R dV).
    // Every product with the N rows is precomputed once, so an iteration costs
    // O(Nc^2 Fc) whatever the model size.
    const Eigen::MatrixXd AtB = A.transpose() * B;
    Eigen::MatrixXd BtB = Eigen::MatrixXd::Zero(Fc, Fc);
    BtB.selfadjointView<Eigen::Lower>().rankUpdate(B.transpose());
    BtB = BtB.selfadjointView<Eigen::Lower>();
    const Eigen::MatrixX3d AtP1 = A.transpose() * P1, BtP1 = B.transpose() * P1;
    const double p1sq = P1.squaredNorm();
    auto energy = [&](const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& g) {
      double e = p1sq;
      for (int k = 0; k < 3; ++k) {
        const Eigen::VectorXd x = X.col(k), gk = g.col(k);
        e += x.dot(AtA * x) + 2.0 * x.dot(AtB * gk) + gk.dot(BtB * gk) - 2.0 * x.dot(AtP1.col(k)) -
             2.0 * gk.dot(BtP1.col(k));
        const Eigen::VectorXd d = x - V0.col(k);
        e += lambda2 * d.dot(R * d);
      }
      return std::max(0.0, e);
    };
    const double h = 1e-6 * std::max(1e-300, bounding_box_diagonal(rest.V));
    auto gfun = [&](const Eigen::MatrixX3d& X) {
      return green_scaled_normals(rest, X.rowwise() + c);  // the face term is translation invariant
    };
    Eigen::MatrixX3d g = gfun(V);
    double E = energy(V, g);
    res.energy.push_back(E);
    std::array<Eigen::MatrixXd, 3> G;
    const Eigen::Index n3 = 3 * Nc;
    for (int it = 0; it < options.max_iterations; ++it) {
      check_cancelled(progress, kStage);
      face_term_jacobian(rest, V.rowwise() + c, h, G);
      Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n3, n3);
      Eigen::VectorXd grad = Eigen::VectorXd::Zero(n3);
      for (int k = 0; k < 3; ++k) {
        H.block(k * Nc, k * Nc, Nc, Nc) += AtA + lambda2 * R;
        const Eigen::MatrixXd X = AtB * G[k];  // Nc by 3Nc
        H.middleRows(k * Nc, Nc) += X;
        H.middleCols(k * Nc, Nc) += X.transpose();
        H += G[k].transpose() * (BtB * G[k]);
        const Eigen::VectorXd x = V.col(k), gk = g.col(k);
        grad.segment(k * Nc, Nc) += AtA * x + AtB * gk - AtP1.col(k) + lambda2 * (R * (x - V0.col(k)));
        grad += G[k].transpose() * (AtB.transpose() * x + BtB * gk - BtP1.col(k));
      }
      Eigen::LDLT<Eigen::MatrixXd> step(H);
      if (step.info() != Eigen::Success)
        throw Error(ErrorKind::NumericalFailure, "fit: Gauss-Newton system could not be factorised");
      const Eigen::VectorXd delta = -step.solve(grad);
      // Backtracking: accept the first step length that lowers the energy.
      double t = 1.0, Enew = E;
      Eigen::MatrixX3d Vnew, gnew;
      bool accepted = false;
      for (int ls = 0; ls < 20; ++ls, t *= 0.5) {
        Vnew = V;
        for (int k = 0; k < 3; ++k) Vnew.col(k) += t * delta.segment(k * Nc, Nc);
        gnew = gfun(Vnew);
        Enew = energy(Vnew, gnew);
        if (Enew < E) {
          accepted = true;
          break;
        }
      }
      res.iterations = it + 1;
      if (!accepted) break;
      const double decrease = (E - Enew) / std::max(E, 1e-300);
      V = Vnew;
      g = gnew;
      E = Enew;
      res.energy.push_back(E);
      report(progress, kStage, 0.2 + 0.8 * (it + 1) / options.max_iterations);
      if (decrease < options.tolerance) break;
    }
  }

  // Residuals: of the map that was fitted, and of the full map the transfer applies.
  const double diag = std::max(1e-300, bounding_box_diagonal(S1));
  const Eigen::MatrixX3d fitted_phi = A * V;
  Eigen::MatrixX3d full = fitted_phi;
  if (green) full += B * green_scaled_normals(rest, V.rowwise() + c);
  const bool phi_only = !green || options.mode == FitMode::Paper;
  const Eigen::MatrixX3d& fitted = phi_only ? fitted_phi : full;
  res.residual_rms = std::sqrt((fitted - P1).rowwise().squaredNorm().mean());
  res.residual_relative = res.residual_rms / diag;
  res.full_map_residual_relative = std::sqrt((full - P1).rowwise().squaredNorm().mean()) / diag;

  res.deformed_cage_V = V.rowwise() + c;
  const double cage_diag = std::max(1e-300, bounding_box_diagonal(rest.V));
  Eigen::Index worst = 0;
  res.displacement_norm = (V - V0).rowwise().norm().maxCoeff(&worst) / cage_diag;
  if (res.displacement_norm > 1.0) {
    std::ostringstream os;
    os.precision(3);
    os << "fit: cage vertex " << worst << " moved " << res.displacement_norm
       << " cage diagonals: the fit is ill-posed there; increase --regularize";
    res.warnings.push_back(os.str());
  }
  report(progress, kStage, 1.0);
  return res;
}

}  // namespace cagex
