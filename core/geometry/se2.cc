#include "core/geometry/se2.h"

#include <Eigen/LU>
#include <cmath>
#include <numbers>

namespace whiteout::geometry {
namespace {

double Wrap(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

// V(theta) with r = V * rho in Exp; sin(t)/t and (1-cos t)/t by series near 0.
Eigen::Matrix2d V(double theta) {
  double a, b;
  if (std::abs(theta) < 1e-4) {
    a = 1.0 - theta * theta / 6.0;
    b = 0.5 * theta - theta * theta * theta / 24.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta;
  }
  Eigen::Matrix2d v;
  v << a, -b, b, a;
  return v;
}

}  // namespace

SE2::SE2(double theta_rad, const Eigen::Vector2d& t) : theta_(Wrap(theta_rad)), t_(t) {}

SE2 SE2::FromMatrix(const Eigen::Matrix3d& m) {
  return SE2(std::atan2(m(1, 0), m(0, 0)), m.topRightCorner<2, 1>());
}

SE2 SE2::Exp(const Eigen::Vector3d& xi) { return SE2(xi.z(), V(xi.z()) * xi.head<2>()); }

SE2 SE2::FromSE3(const SE3& T) {
  const Eigen::Matrix3d& C = T.Rotation().Matrix();
  return SE2(std::atan2(C(1, 0), C(0, 0)), T.Translation().head<2>());
}

Eigen::Vector3d SE2::Log() const {
  Eigen::Vector3d xi;
  xi << V(theta_).inverse() * t_, theta_;
  return xi;
}

SE2 SE2::Inverse() const { return SE2(-theta_, -(Rotation().transpose() * t_)); }

SE2 SE2::operator*(const SE2& other) const {
  return SE2(theta_ + other.theta_, Rotation() * other.t_ + t_);
}

Eigen::Matrix2d SE2::Rotation() const {
  const double c = std::cos(theta_), s = std::sin(theta_);
  Eigen::Matrix2d C;
  C << c, -s, s, c;
  return C;
}

Eigen::Matrix3d SE2::Matrix() const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m.topLeftCorner<2, 2>() = Rotation();
  m.topRightCorner<2, 1>() = t_;
  return m;
}

Eigen::Matrix3d SE2::Adjoint() const {
  Eigen::Matrix3d ad = Eigen::Matrix3d::Identity();
  ad.topLeftCorner<2, 2>() = Rotation();
  ad(0, 2) = t_.y();
  ad(1, 2) = -t_.x();
  return ad;
}

SE3 SE2::ToSE3() const {
  return SE3(SO3::RotZ(theta_), Eigen::Vector3d(t_.x(), t_.y(), 0.0));
}

Eigen::Matrix3d SE2::Hat(const Eigen::Vector3d& xi) {
  Eigen::Matrix3d m;
  m << 0.0, -xi.z(), xi.x(), xi.z(), 0.0, xi.y(), 0.0, 0.0, 0.0;
  return m;
}

Eigen::Vector3d SE2::Vee(const Eigen::Matrix3d& m) {
  return Eigen::Vector3d(m(0, 2), m(1, 2), 0.5 * (m(1, 0) - m(0, 1)));
}

Eigen::Matrix3d SE2::Odot(const Eigen::Vector3d& p) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m(0, 0) = p.z();
  m(1, 1) = p.z();
  m(0, 2) = -p.y();
  m(1, 2) = p.x();
  return m;
}

namespace {
// SE(2) is a subgroup of SE(3): its Jacobians are the planar rows and columns of SE(3)'s.
Eigen::Matrix3d PlanarBlock(const Matrix6d& m) {
  constexpr int kIdx[3] = {0, 1, 5};
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = m(kIdx[r], kIdx[c]);
  return out;
}
Vector6d Embed(const Eigen::Vector3d& xi) {
  Vector6d x = Vector6d::Zero();
  x << xi.x(), xi.y(), 0.0, 0.0, 0.0, xi.z();
  return x;
}
}  // namespace

Eigen::Matrix3d SE2::LeftJacobian(const Eigen::Vector3d& xi) {
  return PlanarBlock(SE3::LeftJacobian(Embed(xi)));
}

Eigen::Matrix3d SE2::LeftJacobianInverse(const Eigen::Vector3d& xi) {
  return PlanarBlock(SE3::LeftJacobianInverse(Embed(xi)));
}

}  // namespace whiteout::geometry
