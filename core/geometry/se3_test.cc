#include "core/geometry/se3.h"

#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <random>

namespace whiteout::geometry {
namespace {

Vector6d RandomXi(std::mt19937& rng, double angle, double translation) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  Vector6d xi;
  xi << translation * Eigen::Vector3d(n(rng), n(rng), n(rng)), angle * axis;
  return xi;
}

// Columns of d/dd Log(Exp(xi + d) Exp(xi)^-1) at d = 0, by central differences.
Matrix6d NumericLeftJacobian(const Vector6d& xi) {
  const double h = 1e-6;
  Matrix6d J;
  const SE3 T_inv = SE3::Exp(xi).Inverse();
  for (int k = 0; k < 6; ++k) {
    Vector6d d = Vector6d::Zero();
    d[k] = h;
    J.col(k) = ((SE3::Exp(xi + d) * T_inv).Log() - (SE3::Exp(xi - d) * T_inv).Log()) / (2 * h);
  }
  return J;
}

TEST_CASE("SE3 exp/log round trip, including tiny and near-pi rotations") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(0.0, std::numbers::pi - 1e-6);
  for (int i = 0; i < 2000; ++i) {
    double theta = angle(rng);
    if (i % 3 == 1) theta = std::pow(10.0, -2.0 - 10.0 * (i % 30) / 30.0);
    if (i % 3 == 2) theta = std::numbers::pi - std::pow(10.0, -2.0 - 5.0 * (i % 30) / 30.0);
    const Vector6d xi = RandomXi(rng, theta, 5.0);
    const SE3 T = SE3::Exp(xi);
    const Vector6d back = T.Log();
    CHECK((SE3::Exp(back).Matrix() - T.Matrix()).norm() < 1e-9);
    if (theta < 3.0) CHECK((back - xi).norm() < 1e-9);
  }
}

TEST_CASE("SE3 exp equals the matrix exponential of the hat") {
  std::mt19937 rng(9);
  for (int i = 0; i < 50; ++i) {
    const Vector6d xi = RandomXi(rng, 1.7, 3.0);
    // Truncated power series of the 4x4 matrix exponential.
    Eigen::Matrix4d sum = Eigen::Matrix4d::Identity(), term = Eigen::Matrix4d::Identity();
    for (int k = 1; k < 40; ++k) {
      term = term * SE3::Hat(xi) / k;
      sum += term;
    }
    CHECK((SE3::Exp(xi).Matrix() - sum).norm() < 1e-10);
    CHECK((SE3::Vee(SE3::Hat(xi)) - xi).norm() == 0.0);
  }
}

TEST_CASE("SE3 compose, inverse and action agree with 4x4 products") {
  std::mt19937 rng(21);
  for (int i = 0; i < 100; ++i) {
    const SE3 A = SE3::Exp(RandomXi(rng, 2.0, 10.0)), B = SE3::Exp(RandomXi(rng, 0.5, 2.0));
    CHECK(((A * B).Matrix() - A.Matrix() * B.Matrix()).norm() < 1e-12);
    CHECK((A.Inverse().Matrix() - A.Matrix().inverse()).norm() < 1e-12);
    const Eigen::Vector3d p(1.0, -2.0, 0.5);
    CHECK(((A * p) - (A.Matrix() * p.homogeneous()).head<3>()).norm() < 1e-12);
    CHECK((SE3::FromMatrix(A.Matrix()).Matrix() - A.Matrix()).norm() < 1e-12);
  }
}

TEST_CASE("SE3 adjoint: T Exp(xi) T^-1 = Exp(Ad(T) xi)") {
  std::mt19937 rng(4);
  for (int i = 0; i < 50; ++i) {
    const SE3 T = SE3::Exp(RandomXi(rng, 2.5, 8.0));
    const Vector6d xi = RandomXi(rng, 0.4, 1.0);
    const SE3 lhs = T * SE3::Exp(xi) * T.Inverse();
    CHECK((lhs.Matrix() - SE3::Exp(T.Adjoint() * xi).Matrix()).norm() < 1e-10);
  }
}

TEST_CASE("SE3 odot swaps the operands of hat") {
  std::mt19937 rng(6);
  const Vector6d xi = RandomXi(rng, 0.8, 2.0);
  const Eigen::Vector4d p(0.4, -3.0, 2.2, 0.7);
  CHECK((SE3::Hat(xi) * p - SE3::Odot(p) * xi).norm() < 1e-14);
  const Eigen::Vector3d q(0.4, -3.0, 2.2);
  CHECK(((SE3::Hat(xi) * q.homogeneous()).head<3>() - SE3::Odot(q) * xi).norm() < 1e-14);
}

TEST_CASE("SE3 curly hat is the Lie bracket") {
  std::mt19937 rng(8);
  const Vector6d a = RandomXi(rng, 0.8, 2.0), b = RandomXi(rng, 0.3, 1.0);
  const Eigen::Matrix4d bracket = SE3::Hat(a) * SE3::Hat(b) - SE3::Hat(b) * SE3::Hat(a);
  CHECK((SE3::Vee(bracket) - SE3::CurlyHat(a) * b).norm() < 1e-13);
}

TEST_CASE("SE3 left Jacobian and inverse against numeric differentiation") {
  std::mt19937 rng(13);
  for (double theta : {0.0, 1e-8, 1e-4, 0.01, 0.019, 0.021, 0.5, 2.0, 3.0}) {
    const Vector6d xi = RandomXi(rng, theta, 3.0);
    const Matrix6d J = SE3::LeftJacobian(xi);
    CHECK((J - NumericLeftJacobian(xi)).norm() < 1e-6);
    CHECK((SE3::LeftJacobianInverse(xi) * J - Matrix6d::Identity()).norm() < 1e-9);
  }
}

}  // namespace
}  // namespace whiteout::geometry
