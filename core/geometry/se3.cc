#include "core/geometry/se3.h"

#include <cmath>

namespace whiteout::geometry {
namespace {

// The Q block of the SE(3) left Jacobian (Barfoot eq. 7.86b).
Eigen::Matrix3d QBlock(const Eigen::Vector3d& rho, const Eigen::Vector3d& phi) {
  const Eigen::Matrix3d rx = geometry::Hat(rho);
  const Eigen::Matrix3d px = geometry::Hat(phi);
  const double theta = phi.norm();
  const double t2 = theta * theta;
  double c1, c2, c3;
  if (theta < 0.02) {  // series: the closed forms cancel catastrophically near 0
    c1 = 1.0 / 6.0 - t2 / 120.0;
    c2 = 1.0 / 24.0 - t2 / 720.0;
    c3 = 1.0 / 120.0 - t2 / 2520.0;
  } else {
    const double s = std::sin(theta), c = std::cos(theta);
    c1 = (theta - s) / (t2 * theta);
    c2 = (t2 + 2.0 * c - 2.0) / (2.0 * t2 * t2);
    c3 = (2.0 * theta - 3.0 * s + theta * c) / (2.0 * t2 * t2 * theta);
  }
  const Eigen::Matrix3d pr = px * rx;
  const Eigen::Matrix3d rp = rx * px;
  const Eigen::Matrix3d prp = pr * px;
  return 0.5 * rx + c1 * (pr + rp + prp) + c2 * (px * pr + rp * px - 3.0 * prp) +
         c3 * (prp * px + px * prp);
}

}  // namespace

SE3 SE3::FromMatrix(const Eigen::Matrix4d& m) {
  return SE3(SO3::FromMatrix(m.topLeftCorner<3, 3>()), m.topRightCorner<3, 1>());
}

SE3 SE3::Exp(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  return SE3(SO3::Exp(phi), SO3::LeftJacobian(phi) * rho);
}

Vector6d SE3::Log() const {
  const Eigen::Vector3d phi = C_.Log();
  Vector6d xi;
  xi << SO3::LeftJacobianInverse(phi) * t_, phi;
  return xi;
}

SE3 SE3::Inverse() const {
  const SO3 C_inv = C_.Inverse();
  return SE3(C_inv, -(C_inv * t_));
}

Eigen::Matrix4d SE3::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = C_.Matrix();
  m.topRightCorner<3, 1>() = t_;
  return m;
}

Matrix6d SE3::Adjoint() const {
  Matrix6d ad = Matrix6d::Zero();
  ad.topLeftCorner<3, 3>() = C_.Matrix();
  ad.bottomRightCorner<3, 3>() = C_.Matrix();
  ad.topRightCorner<3, 3>() = geometry::Hat(t_) * C_.Matrix();
  return ad;
}

Eigen::Matrix4d SE3::Hat(const Vector6d& xi) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m.topLeftCorner<3, 3>() = geometry::Hat(xi.tail<3>());
  m.topRightCorner<3, 1>() = xi.head<3>();
  return m;
}

Vector6d SE3::Vee(const Eigen::Matrix4d& m) {
  Vector6d xi;
  xi << m.topRightCorner<3, 1>(), geometry::Vee(m.topLeftCorner<3, 3>());
  return xi;
}

Matrix6d SE3::CurlyHat(const Vector6d& xi) {
  Matrix6d m = Matrix6d::Zero();
  const Eigen::Matrix3d px = geometry::Hat(xi.tail<3>());
  m.topLeftCorner<3, 3>() = px;
  m.bottomRightCorner<3, 3>() = px;
  m.topRightCorner<3, 3>() = geometry::Hat(xi.head<3>());
  return m;
}

Eigen::Matrix<double, 4, 6> SE3::Odot(const Eigen::Vector4d& p) {
  Eigen::Matrix<double, 4, 6> m = Eigen::Matrix<double, 4, 6>::Zero();
  m.topLeftCorner<3, 3>() = p.w() * Eigen::Matrix3d::Identity();
  m.topRightCorner<3, 3>() = -geometry::Hat(p.head<3>());
  return m;
}

Eigen::Matrix<double, 3, 6> SE3::Odot(const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 3, 6> m;
  m.leftCols<3>().setIdentity();
  m.rightCols<3>() = -geometry::Hat(p);
  return m;
}

Matrix6d SE3::LeftJacobian(const Vector6d& xi) {
  const Eigen::Vector3d phi = xi.tail<3>();
  const Eigen::Matrix3d J = SO3::LeftJacobian(phi);
  Matrix6d out = Matrix6d::Zero();
  out.topLeftCorner<3, 3>() = J;
  out.bottomRightCorner<3, 3>() = J;
  out.topRightCorner<3, 3>() = QBlock(xi.head<3>(), phi);
  return out;
}

Matrix6d SE3::LeftJacobianInverse(const Vector6d& xi) {
  const Eigen::Vector3d phi = xi.tail<3>();
  const Eigen::Matrix3d J_inv = SO3::LeftJacobianInverse(phi);
  Matrix6d out = Matrix6d::Zero();
  out.topLeftCorner<3, 3>() = J_inv;
  out.bottomRightCorner<3, 3>() = J_inv;
  out.topRightCorner<3, 3>() = -J_inv * QBlock(xi.head<3>(), phi) * J_inv;
  return out;
}

}  // namespace whiteout::geometry
