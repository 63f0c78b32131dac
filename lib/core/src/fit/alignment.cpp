// Alignment of the sources onto the target (paper Sec. 3.1): PCA frames with
// deterministic signs, user overrides, and an automatic choice.
#include "cagex/fit/alignment.h"

#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh.h"
#include "cagex/mesh/rotation.h"

namespace cagex {

const char* to_string(AlignMode mode) { return enum_name(kAlignModeNames, mode); }
AlignMode align_mode_from_string(const std::string& s) { return enum_from_name(kAlignModeNames, s, "alignment"); }

PrincipalFrame principal_frame(const Eigen::MatrixX3d& P) {
  if (P.rows() == 0) throw Error(ErrorKind::InvalidArgument, "principal_frame: no points");
  PrincipalFrame frame;
  frame.centroid = P.colwise().mean().transpose();
  const Eigen::MatrixX3d Q = P.rowwise() - frame.centroid.transpose();
  const Eigen::Matrix3d C = (Q.transpose() * Q) / static_cast<double>(P.rows());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  // Eigen sorts increasing; we want decreasing variance.
  for (int k = 0; k < 3; ++k) {
    frame.axes.col(k) = eig.eigenvectors().col(2 - k);
    frame.deviations(k) = std::sqrt(std::max(0.0, eig.eigenvalues()(2 - k)));
  }
  // Sign of each axis: the third moment of the projections is made
  // non-negative, which is invariant under rigid motions of the points.
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd proj = Q * frame.axes.col(k);
    if (proj.array().cube().sum() < 0.0) frame.axes.col(k) *= -1.0;
  }
  // The third axis follows from det = +1 (a rotation, never a reflection).
  frame.axes.col(2) = frame.axes.col(0).cross(frame.axes.col(1));
  return frame;
}

Eigen::MatrixX3d apply_transform(const Eigen::Matrix4d& T, const Eigen::MatrixX3d& P) {
  const Eigen::Matrix3d M = T.topLeftCorner<3, 3>();
  const Eigen::RowVector3d t = T.topRightCorner<3, 1>().transpose();
  return (P * M.transpose()).rowwise() + t;
}

Eigen::Matrix4d best_fit_affine(const Eigen::MatrixX3d& from, const Eigen::MatrixX3d& to) {
  if (from.rows() != to.rows())
    throw Error(ErrorKind::Mismatch, "affine fit: " + std::to_string(from.rows()) + " source points but " +
                                         std::to_string(to.rows()) + " target points");
  if (from.rows() < 4) throw Error(ErrorKind::InvalidArgument, "affine fit: needs at least 4 points");
  // Centred normal equations: A (X^T X) = Y^T X with X, Y the centred points.
  const Eigen::RowVector3d cf = from.colwise().mean(), ct = to.colwise().mean();
  const Eigen::MatrixX3d X = from.rowwise() - cf, Y = to.rowwise() - ct;
  const Eigen::Matrix3d XtX = X.transpose() * X, YtX = Y.transpose() * X;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(XtX);
  const Eigen::Vector3d d = ldlt.vectorD().cwiseAbs();
  if (ldlt.info() != Eigen::Success || !(d.minCoeff() > 1e-12 * d.maxCoeff()))
    throw Error(ErrorKind::NumericalFailure, "affine fit: the source points are flat (rank < 3)");
  const Eigen::Matrix3d A = ldlt.solve(YtX.transpose()).transpose();
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = A;
  T.topRightCorner<3, 1>() = ct.transpose() - A * cf.transpose();
  return T;
}

namespace {

double rms_radius(const Eigen::MatrixX3d& P, const Eigen::Vector3d& c) {
  return std::sqrt((P.rowwise() - c.transpose()).rowwise().squaredNorm().mean());
}

// At most n rows of P, evenly strided (deterministic).
Eigen::MatrixX3d subsample(const Eigen::MatrixX3d& P, int n) {
  if (P.rows() <= n) return P;
  Eigen::MatrixX3d S(n, 3);
  const double step = static_cast<double>(P.rows()) / n;
  for (int i = 0; i < n; ++i) S.row(i) = P.row(static_cast<Eigen::Index>(i * step));
  return S;
}

// Mean distance from each row of X to its nearest row of Y (brute force on
// subsamples, enough to rank a handful of candidate alignments): Y's columns
// are contiguous (Eigen is column-major), so the inner loop vectorises; rows
// of X in parallel, summed in a fixed order.
double mean_closest(const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& Y) {
  const Eigen::Index n = X.rows(), m = Y.rows();
  const double *yx = Y.col(0).data(), *yy = Y.col(1).data(), *yz = Y.col(2).data();
  std::vector<double> nearest(static_cast<std::size_t>(n));
  tbb::parallel_for(Eigen::Index(0), n, Eigen::Index(64), [&](Eigen::Index begin) {
    const Eigen::Index end = std::min(n, begin + 64);
    for (Eigen::Index i = begin; i < end; ++i) {
      const double px = X(i, 0), py = X(i, 1), pz = X(i, 2);
      double best = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < m; ++j) {
        const double dx = yx[j] - px, dy = yy[j] - py, dz = yz[j] - pz;
        best = std::min(best, dx * dx + dy * dy + dz * dz);
      }
      nearest[static_cast<std::size_t>(i)] = std::sqrt(best);
    }
  });
  double sum = 0.0;
  for (double d : nearest) sum += d;
  return sum / static_cast<double>(std::max<Eigen::Index>(n, 1));
}

Alignment make_alignment(const Eigen::Matrix3d& R, double s, const Eigen::Vector3d& t, AlignMode mode) {
  Alignment a;
  a.rotation = R;
  a.scale = s;
  a.translation = t;
  a.transform.setIdentity();
  a.transform.topLeftCorner<3, 3>() = s * R;
  a.transform.topRightCorner<3, 1>() = t;
  a.mode_used = mode;
  return a;
}

// p' = s R (p - cS) + cT with R = A_T A_S^T (flip: diagonal of +-1 applied in T's frame).
Alignment pca_alignment(const PrincipalFrame& fs, const PrincipalFrame& ft, const Eigen::Vector3d& flip,
                        double s, AlignMode mode) {
  const Eigen::Matrix3d R = ft.axes * flip.asDiagonal() * fs.axes.transpose();
  return make_alignment(R, s, ft.centroid - s * R * fs.centroid, mode);
}

double rotation_angle_degrees(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI;
}

std::string describe(const Alignment& a) {
  std::ostringstream os;
  os.precision(6);
  os << to_string(a.mode_used) << ": scale " << a.scale << ", translation (" << a.translation.x()
     << ", " << a.translation.y() << ", " << a.translation.z() << "), rotation angle "
     << rotation_angle_degrees(a.rotation) << " deg";
  return os.str();
}

// One candidate of the automatic choice: the transform, what to call it in a
// message, and the command-line options that ask for it explicitly.
struct Candidate {
  Alignment alignment;
  std::string label;
  std::string options;
};

std::string matrix_options(const Eigen::Matrix4d& T) {
  std::ostringstream os;
  os.precision(9);
  os << "--align-matrix";
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) os << ' ' << T(i, j);
  return os.str();
}

std::string percent(double fraction) {
  std::ostringstream os;
  os.precision(3);
  os << 100.0 * fraction << " %";
  return os.str();
}

// Paper Sec. 3.1 leaves the choice between PCA sign variants open; Auto takes
// the candidate whose aligned S0 lies closest to T0. Every candidate is judged
// the same way: aligned S0 is scaled about its own centroid to T0's RMS radius
// for the comparison (a source 1.5x larger than T0 is judged on its
// orientation and placement, not its size), and the returned transform keeps
// the user's scale choice. Earlier candidates are preferred: a later one wins
// only when it is 5 % better. The chosen candidate is ambiguous when the best
// candidate with a clearly other rotation (more than 45 degrees away) is not
// 5 % worse.
Alignment choose_alignment(std::vector<Candidate> candidates, const Eigen::MatrixX3d& S0,
                           const Eigen::MatrixX3d& T0, const PrincipalFrame& fs,
                           const PrincipalFrame& ft, Progress* progress) {
  const Eigen::MatrixX3d S = subsample(S0, 1000), T = subsample(T0, 1000);
  const double diag = std::max(1e-300, bounding_box_diagonal(T0));
  const double rs = rms_radius(S0, fs.centroid), rt = rms_radius(T0, ft.centroid);
  constexpr double kMargin = 0.95;
  std::size_t chosen = 0;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    check_cancelled(progress, "align");
    Alignment& a = candidates[c].alignment;
    const double k = rs > 0.0 ? rt / (a.scale * rs) : 1.0;
    const Eigen::RowVector3d centre =
        (a.scale * a.rotation * fs.centroid + a.translation).transpose();
    const Eigen::MatrixX3d SA =
        ((apply_transform(a.transform, S).rowwise() - centre) * k).rowwise() + centre;
    a.mismatch = 0.5 * (mean_closest(SA, T) + mean_closest(T, SA)) / diag;
    if (a.mismatch < kMargin * candidates[chosen].alignment.mismatch) chosen = c;
    report(progress, "align", static_cast<double>(c + 1) / candidates.size());
  }
  Alignment result = candidates[chosen].alignment;
  std::size_t runner_up = candidates.size();
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const Alignment& a = candidates[c].alignment;
    if (rotation_angle_degrees(a.rotation.transpose() * result.rotation) <= 45.0) continue;
    if (runner_up == candidates.size() || a.mismatch < candidates[runner_up].alignment.mismatch)
      runner_up = c;
  }
  if (runner_up == candidates.size()) return result;
  const Candidate& other = candidates[runner_up];
  result.runner_up_mismatch = other.alignment.mismatch;
  result.ambiguous = !(result.mismatch < kMargin * result.runner_up_mismatch);
  if (result.ambiguous)
    result.warnings.push_back(
        "alignment is ambiguous: auto took " + candidates[chosen].label + " (mismatch " +
        percent(result.mismatch) + " of T0's diagonal), but " + other.label +
        " fits about as well (mismatch " + percent(result.runner_up_mismatch) +
        ", within 5 %); look at S0_aligned and choose with " + candidates[chosen].options + " or " +
        other.options);
  return result;
}

}  // namespace

Alignment compute_alignment(const Eigen::MatrixX3d& S0, const Eigen::MatrixX3d& T0,
                            const AlignOptions& options, Progress* progress) {
  if (S0.rows() == 0 || T0.rows() == 0)
    throw Error(ErrorKind::InvalidArgument, "alignment: S0 and T0 need at least one vertex each");
  report(progress, "align", 0.0);
  Alignment result;
  if (options.mode == AlignMode::None) {
    result.mode_used = AlignMode::None;
  } else if (options.mode == AlignMode::Matrix) {
    const Eigen::Matrix3d M = options.matrix.topLeftCorner<3, 3>();
    const double det = M.determinant();
    if (!std::isfinite(det) || std::abs(det) <= 1e-12 * std::pow(M.norm(), 3))
      throw Error(ErrorKind::InvalidArgument, "alignment matrix: the 3x3 part is singular");
    result.transform = options.matrix;
    result.transform.row(3) << 0, 0, 0, 1;
    // Polar decomposition for the report (rotation and mean scale).
    result.rotation = polar_decomposition(M, /*proper=*/false).R;  // a flip stays a flip
    result.scale = std::cbrt(std::abs(det));
    result.translation = options.matrix.topRightCorner<3, 1>();
    result.mode_used = AlignMode::Matrix;
  } else {
    const PrincipalFrame fs = principal_frame(S0), ft = principal_frame(T0);
    double s = 1.0;
    if (options.scale_to_target) {
      const double rs = rms_radius(S0, fs.centroid);
      if (rs > 0) s = rms_radius(T0, ft.centroid) / rs;
    }
    Eigen::Vector3d flip(1, 1, 1);
    if (options.mode == AlignMode::PcaFlips) {
      // A 180-degree flip about axis k negates the other two axes.
      for (int k = 0; k < 3; ++k)
        if (options.flips[k])
          for (int m = 0; m < 3; ++m)
            if (m != k) flip(m) *= -1.0;
    }
    if (options.mode == AlignMode::Pca || options.mode == AlignMode::PcaFlips) {
      result = pca_alignment(fs, ft, flip, s, options.mode);
    } else {  // Auto
      const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
      std::vector<Candidate> candidates;
      // S0 where it is (inputs that already share a frame, e.g. the Sumner
      // pairs), then the identity rotation centred on T0 like the PCA frames.
      if (!options.scale_to_target)
        candidates.push_back({make_alignment(I, 1.0, Eigen::Vector3d::Zero(), AlignMode::None),
                              "S0 as given", "--align none"});
      const Alignment centred =
          make_alignment(I, s, ft.centroid - s * fs.centroid, AlignMode::None);
      candidates.push_back(
          {centred, "the identity rotation centred on T0", matrix_options(centred.transform)});
      const double signs[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3d f(signs[k][0], signs[k][1], signs[k][2]);
        const std::string axis = std::to_string(k - 1);
        candidates.push_back(
            {pca_alignment(fs, ft, f, s, AlignMode::Pca),
             k == 0 ? "the PCA frame" : "the PCA frame turned about principal axis " + axis,
             k == 0 ? "--align pca" : "--flip " + axis});
      }
      result = choose_alignment(std::move(candidates), S0, T0, fs, ft, progress);
    }
  }
  // Issue 12: a source several times larger or smaller than the target
  // fits badly in one cage around both (the fit loses rank, T1 hardly
  // moves); say so, with the option that fixes it.
  if (!options.scale_to_target && options.mode != AlignMode::Matrix) {
    const Eigen::Vector3d cs = S0.colwise().mean().transpose(), ct = T0.colwise().mean().transpose();
    const double rs = result.scale * rms_radius(S0, cs), rt = rms_radius(T0, ct);
    const double ratio = rt > 0 ? rs / rt : 0.0;
    if (rt > 0 && rs > 0 && (ratio > 2.0 || ratio < 0.5)) {
      std::ostringstream os;
      os.precision(3);
      os << "the source is " << (ratio > 1 ? ratio : 1.0 / ratio) << "x " << (ratio > 1 ? "larger" : "smaller")
         << " than the target (RMS radius): one cage around both represents the source's motion poorly; use --scale"
            " (align.scale_to_target) to bring the sources to the target's size";
      result.warnings.push_back(os.str());
    }
  }
  result.description = describe(result);
  if (result.ambiguous) result.description += " (ambiguous)";
  report(progress, "align", 1.0);
  return result;
}

}  // namespace cagex
