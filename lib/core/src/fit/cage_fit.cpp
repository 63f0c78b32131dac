// Cage fit (paper Eq. 3-4) by factorising the small normal matrix, with
// optional Tikhonov or cage-edge smoothness regularisation, and Gauss-Newton on
// the complete Green-coordinates map (Lipman et al. 2008, Eq. 1).
#include "cagex/fit/cage_fit.h"

#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "cagex/fit/alignment.h"
#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh.h"

namespace cagex {

const char* to_string(FitMode mode) { return enum_name(kFitModeNames, mode); }
FitMode fit_mode_from_string(const std::string& s) { return enum_from_name(kFitModeNames, s, "fit mode"); }
const char* to_string(Regularizer r) { return enum_name(kRegularizerNames, r); }
Regularizer regularizer_from_string(const std::string& s) {
  return enum_from_name(kRegularizerNames, s, "regulariser");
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

// The Jacobian of the Green face term g(V) (Fc by 3, rows s_j n_j) with
// respect to x = [V(:,0); V(:,1); V(:,2)]. Face f depends on its own three
// corners only: J[f](k, 3 c + l) = d g(f, k) / d V(F(f, c), l), by central
// differences per face and corner. G_k (Fc by 3Nc, the derivative of column k)
// is never formed; the products below use the 9 non-zeros of each row.
struct FaceJacobian {
  const Eigen::MatrixX3i* F = nullptr;
  Eigen::Index Nc = 0;
  std::vector<Eigen::Matrix<double, 3, 9>> J;

  // Column index in x of corner c, coordinate l of face f.
  Eigen::Index col(Eigen::Index f, int c, int l) const { return l * Nc + (*F)(f, c); }
  // M G_k for M (r by Fc): r by 3Nc.
  Eigen::MatrixXd right(const Eigen::MatrixXd& M, int k) const {
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(M.rows(), 3 * Nc);
    for (Eigen::Index f = 0; f < F->rows(); ++f)
      for (int c = 0; c < 3; ++c)
        for (int l = 0; l < 3; ++l) out.col(col(f, c, l)) += J[f](k, 3 * c + l) * M.col(f);
    return out;
  }
  // G_k^T Y for Y (Fc by m): 3Nc by m, as (Y^T G_k)^T so that every update
  // is a contiguous column.
  Eigen::MatrixXd left_transpose(const Eigen::MatrixXd& Y, int k) const {
    const Eigen::MatrixXd Yt = Y.transpose();
    return right(Yt, k).transpose();
  }
};

FaceJacobian face_term_jacobian(const Cage& rest, const Eigen::MatrixX3d& V, double h) {
  FaceJacobian G;
  G.F = &rest.F;
  G.Nc = V.rows();
  G.J.resize(static_cast<std::size_t>(rest.F.rows()));
  for (Eigen::Index f = 0; f < rest.F.rows(); ++f) {
    const int i0 = rest.F(f, 0), i1 = rest.F(f, 1), i2 = rest.F(f, 2);
    const Eigen::Vector3d u = (rest.V.row(i1) - rest.V.row(i0)).transpose();
    const Eigen::Vector3d v = (rest.V.row(i2) - rest.V.row(i0)).transpose();
    std::array<Eigen::Vector3d, 3> p = {V.row(i0).transpose(), V.row(i1).transpose(), V.row(i2).transpose()};
    // A face that degenerates under the perturbation contributes 0 there.
    auto face_term = [&] {
      Eigen::Vector3d sn;
      green_scaled_normal(u, v, p[1] - p[0], p[2] - p[0], sn);
      return sn;
    };
    for (int c = 0; c < 3; ++c)
      for (int l = 0; l < 3; ++l) {
        const double x = p[c](l);
        p[c](l) = x + h;
        const Eigen::Vector3d gp = face_term();
        p[c](l) = x - h;
        const Eigen::Vector3d gm = face_term();
        p[c](l) = x;
        G.J[f].col(3 * c + l) = (gp - gm) / (2.0 * h);
      }
  }
  return G;
}

// X^T Y for tall X (N by a) and Y (N by b): partial products over fixed row
// blocks in parallel (the products with the N source rows dominate the fit's
// cost), summed in block order so that the result does not depend on the
// thread schedule. With same = true (Y is X) only the lower triangle is
// accumulated (rank updates, half the work) and mirrored at the end.
Eigen::MatrixXd gram(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, bool same = false) {
  const Eigen::Index N = X.rows();
  constexpr Eigen::Index kBlock = 1024;
  const Eigen::Index blocks = std::max<Eigen::Index>(1, (N + kBlock - 1) / kBlock);
  std::vector<Eigen::MatrixXd> part(static_cast<std::size_t>(blocks));
  tbb::parallel_for(Eigen::Index(0), blocks, [&](Eigen::Index k) {
    const Eigen::Index begin = k * kBlock, rows = std::min(N, begin + kBlock) - begin;
    Eigen::MatrixXd& acc = part[static_cast<std::size_t>(k)];
    acc.setZero(X.cols(), Y.cols());
    if (same)
      acc.selfadjointView<Eigen::Lower>().rankUpdate(X.middleRows(begin, rows).transpose());
    else
      acc.noalias() += X.middleRows(begin, rows).transpose() * Y.middleRows(begin, rows);
  });
  Eigen::MatrixXd G = part[0];
  for (std::size_t k = 1; k < part.size(); ++k) G += part[k];
  if (same) G = G.selfadjointView<Eigen::Lower>();
  return G;
}

// X Y for tall X (N by a) and small Y (a by 3), over fixed row blocks in
// parallel: each block's product packs only its own rows (in cache), where
// one product of the whole X would copy all of it first. Per frame of a
// sequence this and gram(A, dP) are the products with the N source rows.
Eigen::MatrixX3d tall_times_small(const Eigen::MatrixXd& X, const Eigen::MatrixX3d& Y) {
  const Eigen::Index N = X.rows();
  constexpr Eigen::Index kBlock = 1024;
  const Eigen::Index blocks = std::max<Eigen::Index>(1, (N + kBlock - 1) / kBlock);
  Eigen::MatrixX3d out(N, 3);
  tbb::parallel_for(Eigen::Index(0), blocks, [&](Eigen::Index k) {
    const Eigen::Index begin = k * kBlock, rows = std::min(N, begin + kBlock) - begin;
    if (rows > 0) out.middleRows(begin, rows).noalias() = X.middleRows(begin, rows) * Y;
  });
  return out;
}

}  // namespace

struct CageFitter::Impl {
  const CageCoordinates& coords;
  const Cage& rest;
  FitOptions options;
  Eigen::Index N = 0, Nc = 0, Fc = 0;
  bool green = false;
  Eigen::RowVector3d c;
  Eigen::MatrixX3d P0, V0;
  Eigen::MatrixXd AtA, R;
  double lambda2 = 0.0;
  bool linear_prior = false;
  int rank = 0;
  bool rank_deficient = false;
  std::vector<std::string> warnings;  // of every fit (rank deficiency)
  Factorised M;
  Eigen::MatrixXd AtB, BtB;  // Full with Green coordinates

  Impl(const CageCoordinates& coords_, const Cage& rest_) : coords(coords_), rest(rest_) {}
};

CageFitter::~CageFitter() = default;

CageFitter::CageFitter(const CageCoordinates& coords, const Cage& rest, const Eigen::MatrixX3d& S0,
                       const FitOptions& options, Progress* progress)
    : impl_(std::make_unique<Impl>(coords, rest)) {
  Impl& m = *impl_;
  const Eigen::Index N = S0.rows(), Nc = rest.V.rows(), Fc = rest.F.rows();
  m.N = N, m.Nc = Nc, m.Fc = Fc;
  m.options = options;
  if (coords.phi.rows() != N || coords.phi.cols() != Nc)
    throw Error(ErrorKind::Mismatch, "fit: the coordinates are " + std::to_string(coords.phi.rows()) + " by " +
                                         std::to_string(coords.phi.cols()) + ", expected " + std::to_string(N) +
                                         " points by " + std::to_string(Nc) + " cage vertices");
  m.green = coords.psi.cols() > 0;
  if (m.green && (coords.psi.cols() != Fc || coords.psi.rows() != N))
    throw Error(ErrorKind::Mismatch, "fit: the Green face coordinates do not match the cage faces");
  if (!(options.weight >= 0.0) || !std::isfinite(options.weight))
    throw Error(ErrorKind::InvalidArgument, "fit: regularisation weight must be >= 0");
  report(progress, kStage, 0.0);

  // Work relative to S0's centroid: every coordinate kind reproduces
  // translations, and smaller magnitudes keep the quadratic forms accurate.
  m.c = S0.colwise().mean();
  m.P0 = S0.rowwise() - m.c;
  m.V0 = rest.V.rowwise() - m.c;
  const Eigen::MatrixXd& A = coords.phi;

  m.AtA = gram(A, A, true);
  const Eigen::MatrixXd& AtA = m.AtA;
  const double fro2 = AtA.trace();  // ||A||_F^2
  check_cancelled(progress, kStage);

  // Rank of the unregularised normal matrix (pivoted LDLT: tiny pivots).
  {
    Eigen::LDLT<Eigen::MatrixXd> plain(AtA);
    const Eigen::VectorXd D = plain.vectorD().cwiseAbs();
    const double dmax = D.maxCoeff();
    m.rank = static_cast<int>((D.array() > 1e-12 * dmax).count());
    m.rank_deficient = m.rank < Nc;
  }

  // Regulariser: lambda^2 R with a scale-free weight (cagex FitOptions::weight).
  Eigen::MatrixXd& R = m.R;
  R = Eigen::MatrixXd::Zero(Nc, Nc);
  double& lambda2 = m.lambda2;
  if (options.regularizer != Regularizer::None && options.weight > 0) {
    m.linear_prior = options.regularizer == Regularizer::Linear || options.regularizer == Regularizer::Affine;
    if (options.regularizer == Regularizer::Tikhonov || m.linear_prior) {
      R.setIdentity();
      lambda2 = options.weight * fro2 / static_cast<double>(Nc);
      // Affine: translations are left to the data term (R = I - 1 1^T /
      // Nc; A 1 = 1 keeps the normal matrix definite), so any affine pose
      // change is reproduced exactly.
      if (options.regularizer == Regularizer::Affine) R.array() -= 1.0 / static_cast<double>(Nc);
    } else {
      R = cage_smoothness_matrix(rest);
      lambda2 = options.weight * fro2 / std::max(1e-300, R.trace());
    }
  } else if (m.rank_deficient) {
    // Without regularisation the fit has no unique answer; a vanishing
    // Tikhonov term picks the smallest cage displacement among the minimisers.
    R.setIdentity();
    lambda2 = 1e-10 * fro2 / static_cast<double>(Nc);
    m.warnings.push_back("the normal matrix is rank deficient (rank " + std::to_string(m.rank) + " of " +
                         std::to_string(Nc) + "): the source does not constrain every cage vertex; "
                         "regularise (--regularize) for a stable answer");
  }
  m.M = factorise(AtA + lambda2 * R, "normal matrix");
  if (m.green && options.mode == FitMode::Full) {
    m.AtB = gram(A, coords.psi);
    m.BtB = gram(coords.psi, coords.psi, true);
  }
  report(progress, kStage, 0.2);
}

FitResult fit_cage(const CageCoordinates& coords, const Cage& rest, const Eigen::MatrixX3d& S0,
                   const Eigen::MatrixX3d& S1, const FitOptions& options, Progress* progress) {
  if (S1.rows() != S0.rows())
    throw Error(ErrorKind::Mismatch, "fit: S0 has " + std::to_string(S0.rows()) + " vertices but S1 has " +
                                         std::to_string(S1.rows()));
  return CageFitter(coords, rest, S0, options, progress).fit(S1, {}, progress);
}

FitResult CageFitter::fit(const Eigen::MatrixX3d& S1, const Eigen::MatrixX3d& warm_start, Progress* progress) const {
  const Impl& m = *impl_;
  const Eigen::Index N = m.N, Nc = m.Nc;
  if (S1.rows() != N)
    throw Error(ErrorKind::Mismatch, "fit: S0 has " + std::to_string(N) + " vertices but S1 has " +
                                         std::to_string(S1.rows()));
  if (warm_start.size() != 0 && warm_start.rows() != Nc)
    throw Error(ErrorKind::Mismatch, "fit: the warm start has " + std::to_string(warm_start.rows()) +
                                         " rows, the cage " + std::to_string(Nc) + " vertices");
  const CageCoordinates& coords = m.coords;
  const Cage& rest = m.rest;
  const FitOptions& options = m.options;
  const bool green = m.green;
  const Eigen::RowVector3d& c = m.c;
  const Eigen::MatrixX3d& P0 = m.P0;
  const Eigen::MatrixX3d& V0 = m.V0;
  const Eigen::MatrixX3d P1 = S1.rowwise() - c;
  const Eigen::MatrixXd& A = coords.phi;
  const Eigen::MatrixXd& AtA = m.AtA;
  const Eigen::MatrixXd& R = m.R;
  const double lambda2 = m.lambda2;
  const Factorised& M = m.M;

  FitResult res;
  res.num_cage_vertices = static_cast<int>(Nc);
  res.rank = m.rank;
  res.rank_deficient = m.rank_deficient;
  res.warnings = m.warnings;
  res.lambda2 = lambda2;
  res.rcond = M.rcond;
  // The regulariser's centre: the rest cage, or (Linear, Affine) the rest cage
  // under the source's best-fit linear map about its centroid (V0 is centred
  // there).
  Eigen::MatrixX3d Vprior = V0;
  if (m.linear_prior) {
    try {
      const Eigen::Matrix3d L = best_fit_affine(P0, P1).topLeftCorner<3, 3>();
      Vprior = V0 * L.transpose();
    } catch (const Error&) {
      res.warnings.push_back("the source is flat, no linear map to regularise towards: "
                             "regularised towards the rest cage instead");
    }
  }

  // Linear fit: paper mode fits positions with phi only (Eq. 4); the
  // displacement mode fits the pose change, so S1 = S0 gives the rest cage.
  Eigen::MatrixX3d V;
  if (options.mode == FitMode::Paper) {
    const Eigen::MatrixX3d rhs = gram(A, P1) + lambda2 * R * Vprior;
    V = M.ldlt.solve(rhs);
  } else {
    const Eigen::MatrixX3d dP = P1 - P0;
    const Eigen::MatrixX3d rhs = gram(A, dP) + lambda2 * R * (Vprior - V0);
    V = V0 + M.ldlt.solve(rhs);
  }

  const Eigen::MatrixXd& B = coords.psi;
  if (green && options.mode == FitMode::Full) {
    // Gauss-Newton on E(V) = ||A V + B g(V) - P1||^2 + lambda^2 tr(D^T R D), D = V - Vprior.
    // Every product with the N rows is precomputed once, so an iteration costs
    // O(Nc^2 Fc) whatever the model size.
    const Eigen::MatrixXd& AtB = m.AtB;
    const Eigen::MatrixXd& BtB = m.BtB;
    const Eigen::MatrixX3d AtP1 = gram(A, P1), BtP1 = gram(B, P1);
    const double p1sq = P1.squaredNorm();
    auto energy = [&](const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& g) {
      double e = p1sq;
      for (int k = 0; k < 3; ++k) {
        const Eigen::VectorXd x = X.col(k), gk = g.col(k);
        e += x.dot(AtA * x) + 2.0 * x.dot(AtB * gk) + gk.dot(BtB * gk) - 2.0 * x.dot(AtP1.col(k)) -
             2.0 * gk.dot(BtP1.col(k));
        const Eigen::VectorXd d = x - Vprior.col(k);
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
    if (warm_start.size() != 0) {
      // The previous frame's cage, when it explains this pose better than
      // the linear fit does (consecutive frames differ little).
      const Eigen::MatrixX3d Vw = warm_start.rowwise() - c;
      const Eigen::MatrixX3d gw = gfun(Vw);
      const double Ew = energy(Vw, gw);
      if (Ew < E) V = Vw, g = gw, E = Ew;
    }
    res.energy.push_back(E);
    const Eigen::Index n3 = 3 * Nc;
    for (int it = 0; it < options.max_iterations; ++it) {
      check_cancelled(progress, kStage);
      const FaceJacobian G = face_term_jacobian(rest, V.rowwise() + c, h);
      Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n3, n3);
      Eigen::VectorXd grad = Eigen::VectorXd::Zero(n3);
      for (int k = 0; k < 3; ++k) {
        H.block(k * Nc, k * Nc, Nc, Nc) += AtA + lambda2 * R;
        const Eigen::MatrixXd X = G.right(AtB, k);  // AtB G_k, Nc by 3Nc
        H.middleRows(k * Nc, Nc) += X;
        H.middleCols(k * Nc, Nc) += X.transpose();
        H += G.left_transpose(G.right(BtB, k), k);  // G_k^T BtB G_k
        const Eigen::VectorXd x = V.col(k), gk = g.col(k);
        grad.segment(k * Nc, Nc) += AtA * x + AtB * gk - AtP1.col(k) + lambda2 * (R * (x - Vprior.col(k)));
        grad += G.left_transpose(AtB.transpose() * x + BtB * gk - BtP1.col(k), k);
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
  const Eigen::MatrixX3d fitted_phi = tall_times_small(A, V);
  Eigen::MatrixX3d full = fitted_phi;
  if (green) full += B * green_scaled_normals(rest, V.rowwise() + c);
  const bool phi_only = !green || options.mode == FitMode::Paper;
  const Eigen::MatrixX3d& fitted = phi_only ? fitted_phi : full;
  res.residual_rms = std::sqrt((fitted - P1).rowwise().squaredNorm().mean());
  res.residual_relative = res.residual_rms / diag;
  res.full_map_residual_relative = std::sqrt((full - P1).rowwise().squaredNorm().mean()) / diag;
  if (phi_only && coords.kind == CoordinateKind::Green) {
    // Issue 12: Eq. 4 as written fits phi alone, but the transfer applies the
    // whole Green map, so even S1 = S0 moves the target; the residual of the
    // fitted map is not what the target gets.
    std::ostringstream os;
    os.precision(3);
    os << "mode 'paper' (Eq. 4 with phi only) with Green coordinates is not identity-preserving: the fitted map's "
          "residual on S1 is "
       << res.residual_relative << " of S1's diagonal, but the whole Green map that the target gets misses S1 by "
       << res.full_map_residual_relative << "; use --fit full (the default) or displacement";
    res.warnings.push_back(os.str());
  }

  res.deformed_cage_V = V.rowwise() + c;
  const double cage_diag = std::max(1e-300, bounding_box_diagonal(rest.V));
  Eigen::Index worst = 0;
  res.displacement_norm = (V - V0).rowwise().norm().maxCoeff(&worst) / cage_diag;
  if (res.displacement_norm > 1.0) {
    std::ostringstream os;
    os.precision(3);
    os << "cage vertex " << worst << " moved " << res.displacement_norm
       << " cage diagonals: the fit is ill-posed there; increase --regularize";
    res.warnings.push_back(os.str());
  }
  report(progress, kStage, 1.0);
  return res;
}

}  // namespace cagex
