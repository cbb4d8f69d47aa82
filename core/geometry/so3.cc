#include "core/geometry/so3.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>

namespace whiteout::geometry {
namespace {
// Below this angle the closed forms lose precision to cancellation; Taylor series take over.
constexpr double kSmallAngle = 1e-4;
}  // namespace

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& m) {
  return 0.5 * Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

SO3 SO3::FromMatrix(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return SO3(svd.matrixU() * d * svd.matrixV().transpose(), Raw{});
}

SO3 SO3::Exp(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d phi_hat = Hat(phi);
  if (theta < kSmallAngle) {
    return SO3(Eigen::Matrix3d::Identity() + phi_hat + 0.5 * phi_hat * phi_hat, Raw{});
  }
  const double a = std::sin(theta) / theta;
  const double b = (1.0 - std::cos(theta)) / (theta * theta);
  return SO3(Eigen::Matrix3d::Identity() + a * phi_hat + b * phi_hat * phi_hat, Raw{});
}

SO3 SO3::RotX(double angle_rad) { return Exp(Eigen::Vector3d(angle_rad, 0.0, 0.0)); }
SO3 SO3::RotY(double angle_rad) { return Exp(Eigen::Vector3d(0.0, angle_rad, 0.0)); }
SO3 SO3::RotZ(double angle_rad) { return Exp(Eigen::Vector3d(0.0, 0.0, angle_rad)); }

Eigen::Vector3d SO3::Log() const {
  // Through the unit quaternion: well conditioned at every angle, including pi.
  Eigen::Quaterniond q(C_);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v / q.w();
  const double theta = 2.0 * std::atan2(s, q.w());
  return (theta / s) * v;
}

Eigen::Matrix3d SO3::LeftJacobian(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d phi_hat = Hat(phi);
  const double t2 = theta * theta;
  if (theta < kSmallAngle) {
    return Eigen::Matrix3d::Identity() + 0.5 * phi_hat + (1.0 / 6.0) * phi_hat * phi_hat;
  }
  const double a = (1.0 - std::cos(theta)) / t2;
  const double b = (theta - std::sin(theta)) / (t2 * theta);
  return Eigen::Matrix3d::Identity() + a * phi_hat + b * phi_hat * phi_hat;
}

Eigen::Matrix3d SO3::LeftJacobianInverse(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d phi_hat = Hat(phi);
  if (theta < kSmallAngle) {
    return Eigen::Matrix3d::Identity() - 0.5 * phi_hat + (1.0 / 12.0) * phi_hat * phi_hat;
  }
  // (1 - (theta/2) cot(theta/2)) / theta^2 stays finite up to theta = pi.
  const double half = 0.5 * theta;
  const double c = (1.0 - half * std::cos(half) / std::sin(half)) / (theta * theta);
  return Eigen::Matrix3d::Identity() - 0.5 * phi_hat + c * phi_hat * phi_hat;
}

}  // namespace whiteout::geometry
