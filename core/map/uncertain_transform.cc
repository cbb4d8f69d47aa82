#include "core/map/uncertain_transform.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/map/internal/format.h"

namespace whiteout::map {

UncertainTransform Compose(const UncertainTransform& T_ab, const UncertainTransform& T_bc) {
  const geometry::Matrix6d ad = T_ab.T.Adjoint();
  UncertainTransform out;
  out.T = T_ab.T * T_bc.T;
  out.covariance = T_ab.covariance + ad * T_bc.covariance * ad.transpose();
  // Keep exact symmetry so long chains stay valid for CheckCovariance and Cholesky.
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose()).eval();
  return out;
}

UncertainTransform Invert(const UncertainTransform& T_ab) {
  UncertainTransform out;
  out.T = T_ab.T.Inverse();
  const geometry::Matrix6d ad = out.T.Adjoint();
  out.covariance = ad * T_ab.covariance * ad.transpose();
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose()).eval();
  return out;
}

Status CheckCovariance(const geometry::Matrix6d& covariance) {
  if (!covariance.allFinite()) return Error{"covariance has non-finite entries"};
  const double scale = std::max(1e-300, covariance.cwiseAbs().maxCoeff());
  const double asymmetry = (covariance - covariance.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > 1e-9 * scale) {
    return Error{"covariance is not symmetric (max |S - S^T| = " + internal::Short(asymmetry) +
                 ")"};
  }
  const Eigen::SelfAdjointEigenSolver<geometry::Matrix6d> eig(covariance,
                                                               Eigen::EigenvaluesOnly);
  const double min_eigenvalue = eig.eigenvalues().minCoeff();
  if (min_eigenvalue < -1e-9 * scale) {
    return Error{"covariance is not positive semidefinite (smallest eigenvalue " +
                 internal::Short(min_eigenvalue) + ")"};
  }
  return Ok{};
}

Status CheckTransform(const geometry::SE3& T) {
  if (!T.Translation().allFinite() || !T.Rotation().Matrix().allFinite()) {
    return Error{"transform has non-finite entries"};
  }
  return Ok{};
}

}  // namespace whiteout::map
