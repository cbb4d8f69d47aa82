// SE(3): rigid transforms. T_ab maps points from frame b to frame a.
// Lie algebra vectors are xi = [rho; phi] (translation first), as in Barfoot.
#pragma once

#include <Eigen/Core>

#include "core/geometry/so3.h"

namespace whiteout::geometry {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

class SE3 {
 public:
  SE3() : t_(Eigen::Vector3d::Zero()) {}
  SE3(const SO3& C, const Eigen::Vector3d& t) : C_(C), t_(t) {}
  // The rotation block is projected onto SO(3); the bottom row is ignored.
  static SE3 FromMatrix(const Eigen::Matrix4d& m);
  static SE3 Exp(const Vector6d& xi);

  Vector6d Log() const;
  SE3 Inverse() const;
  SE3 operator*(const SE3& other) const { return SE3(C_ * other.C_, C_ * other.t_ + t_); }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return C_ * p + t_; }
  Eigen::Matrix4d Matrix() const;
  Matrix6d Adjoint() const;

  const SO3& Rotation() const { return C_; }
  const Eigen::Vector3d& Translation() const { return t_; }

  // 4x4 element of se(3) from xi, and back.
  static Eigen::Matrix4d Hat(const Vector6d& xi);
  static Vector6d Vee(const Eigen::Matrix4d& m);
  // 6x6 "curly hat": adjoint of the Lie algebra, CurlyHat(a) * b = [a, b].
  static Matrix6d CurlyHat(const Vector6d& xi);
  // Odot of a homogeneous point p: Hat(xi) * p == Odot(p) * xi (4x6).
  static Eigen::Matrix<double, 4, 6> Odot(const Eigen::Vector4d& p);
  // Same for a Euclidean point (w = 1), keeping the top 3 rows.
  static Eigen::Matrix<double, 3, 6> Odot(const Eigen::Vector3d& p);

  // Left Jacobian: Exp(xi + d) ~= Exp(J(xi) d) * Exp(xi).
  static Matrix6d LeftJacobian(const Vector6d& xi);
  static Matrix6d LeftJacobianInverse(const Vector6d& xi);

 private:
  SO3 C_;
  Eigen::Vector3d t_;
};

}  // namespace whiteout::geometry
