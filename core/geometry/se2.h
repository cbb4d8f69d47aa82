// SE(2): planar rigid transforms, xi = [rho_x, rho_y, theta]. Radar estimation lives here.
#pragma once

#include <Eigen/Core>

#include "core/geometry/se3.h"

namespace whiteout::geometry {

class SE2 {
 public:
  SE2() : theta_(0.0), t_(Eigen::Vector2d::Zero()) {}
  SE2(double theta_rad, const Eigen::Vector2d& t);
  static SE2 FromMatrix(const Eigen::Matrix3d& m);
  static SE2 Exp(const Eigen::Vector3d& xi);
  // Planar part of a 3D transform: x, y and the yaw about z.
  static SE2 FromSE3(const SE3& T);

  Eigen::Vector3d Log() const;
  SE2 Inverse() const;
  SE2 operator*(const SE2& other) const;
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const { return Rotation() * p + t_; }
  Eigen::Matrix3d Matrix() const;
  Eigen::Matrix3d Adjoint() const;
  // Embedding as a rotation about z, zero z translation.
  SE3 ToSE3() const;

  double Angle() const { return theta_; }
  Eigen::Matrix2d Rotation() const;
  const Eigen::Vector2d& Translation() const { return t_; }

  static Eigen::Matrix3d Hat(const Eigen::Vector3d& xi);
  static Eigen::Vector3d Vee(const Eigen::Matrix3d& m);
  // Hat(xi) * p == Odot(p) * xi for a homogeneous planar point p.
  static Eigen::Matrix3d Odot(const Eigen::Vector3d& p);
  static Eigen::Matrix3d LeftJacobian(const Eigen::Vector3d& xi);
  static Eigen::Matrix3d LeftJacobianInverse(const Eigen::Vector3d& xi);

 private:
  double theta_;  // wrapped to (-pi, pi]
  Eigen::Vector2d t_;
};

}  // namespace whiteout::geometry
