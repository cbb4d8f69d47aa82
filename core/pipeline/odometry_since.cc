#include "core/pipeline/odometry_since.h"

namespace whiteout::pipeline {
namespace {

using geometry::Matrix6d;
using geometry::SE3;

Matrix6d IncrementCovariance(const OdometryEstimate& estimate) {
  if (estimate.registered && estimate.covariance.allFinite()) return estimate.covariance;
  // Unregistered: the motion prior alone carried the scan; 1 m and ~6 deg, 1 sigma.
  Matrix6d wide = Matrix6d::Zero();
  wide.diagonal() << 1.0, 1.0, 1.0, 0.01, 0.01, 0.01;
  return wide;
}

}  // namespace

void OdometrySince::Reset(const OdometryEstimate& a) {
  T_a0_ = a.T_r0;
  T_prev0_ = a.T_r0;
  T_ra_ = {SE3(), Matrix6d::Zero()};
  path_m_ = 0.0;
}

void OdometrySince::Add(const OdometryEstimate& e) {
  const SE3 T_r_prev = e.T_r0 * T_prev0_.Inverse();
  T_ra_ = map::Compose({T_r_prev, IncrementCovariance(e)}, T_ra_);
  path_m_ += T_r_prev.Translation().norm();
  T_ra_.T = e.T_r0 * T_a0_.Inverse();  // the mean straight from the odometry, no round-off
  T_prev0_ = e.T_r0;
}

}  // namespace whiteout::pipeline
