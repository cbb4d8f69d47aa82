// SO(3): rotations as small value types (Barfoot, "State Estimation for Robotics").
// C maps vectors from frame b to frame a when spelled C_ab.
#pragma once

#include <Eigen/Core>

namespace whiteout::geometry {

// Skew-symmetric matrix of v: Hat(v) * w == v.cross(w).
Eigen::Matrix3d Hat(const Eigen::Vector3d& v);
// Inverse of Hat for a skew-symmetric matrix (reads the antisymmetric part).
Eigen::Vector3d Vee(const Eigen::Matrix3d& m);

class SO3 {
 public:
  SO3() : C_(Eigen::Matrix3d::Identity()) {}
  // Projects m onto the nearest rotation; m must be close to one (checked by callers).
  static SO3 FromMatrix(const Eigen::Matrix3d& m);
  static SO3 Exp(const Eigen::Vector3d& phi);
  static SO3 RotX(double angle_rad);
  static SO3 RotY(double angle_rad);
  static SO3 RotZ(double angle_rad);

  // Rotation vector phi with |phi| <= pi; accurate near 0 and near pi.
  Eigen::Vector3d Log() const;
  SO3 Inverse() const { return SO3(C_.transpose(), Raw{}); }
  SO3 operator*(const SO3& other) const { return SO3(C_ * other.C_, Raw{}); }
  Eigen::Vector3d operator*(const Eigen::Vector3d& v) const { return C_ * v; }
  const Eigen::Matrix3d& Matrix() const { return C_; }
  // Adjoint of SO(3) is the rotation matrix itself.
  const Eigen::Matrix3d& Adjoint() const { return C_; }

  // Left Jacobian: Exp(phi + d) ~= Exp(J(phi) d) * Exp(phi).
  static Eigen::Matrix3d LeftJacobian(const Eigen::Vector3d& phi);
  static Eigen::Matrix3d LeftJacobianInverse(const Eigen::Vector3d& phi);

 private:
  struct Raw {};
  SO3(const Eigen::Matrix3d& C, Raw) : C_(C) {}
  Eigen::Matrix3d C_;
};

}  // namespace whiteout::geometry
