#include "core/geometry/se2.h"

#include <doctest/doctest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <random>

namespace whiteout::geometry {
namespace {

TEST_CASE("SE2 exp/log round trip near 0, at random and near pi") {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    double theta = std::numbers::pi * u(rng) * 0.999999;
    if (i % 3 == 1) theta = std::pow(10.0, -2.0 - 10.0 * (i % 30) / 30.0);
    if (i % 3 == 2) theta = std::numbers::pi - std::pow(10.0, -2.0 - 6.0 * (i % 30) / 30.0);
    const Eigen::Vector3d xi(10.0 * u(rng), 10.0 * u(rng), theta);
    const SE2 T = SE2::Exp(xi);
    CHECK((T.Log() - xi).norm() < 1e-8);
    CHECK((SE2::Exp(T.Log()).Matrix() - T.Matrix()).norm() < 1e-10);
  }
}

TEST_CASE("SE2 matches the planar SE3 it embeds into") {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const SE2 A = SE2::Exp(a), B = SE2::Exp(b);
    CHECK(((A * B).Matrix() - A.Matrix() * B.Matrix()).norm() < 1e-12);
    CHECK((A.Inverse().Matrix() - A.Matrix().inverse()).norm() < 1e-12);
    const SE3 A3 = A.ToSE3();
    CHECK(((A * B).ToSE3().Matrix() - (A3 * B.ToSE3()).Matrix()).norm() < 1e-12);
    CHECK((SE2::FromSE3(A3).Matrix() - A.Matrix()).norm() < 1e-12);
    CHECK((SE2::FromMatrix(A.Matrix()).Matrix() - A.Matrix()).norm() < 1e-12);
    // Adjoint: A Exp(b) A^-1 = Exp(Ad(A) b).
    const Eigen::Vector3d small = 0.2 * b;
    CHECK(((A * SE2::Exp(small) * A.Inverse()).Matrix() - SE2::Exp(A.Adjoint() * small).Matrix())
              .norm() < 1e-10);
    // Odot swaps hat's operands.
    const Eigen::Vector3d p(u(rng), u(rng), 1.0);
    CHECK((SE2::Hat(a) * p - SE2::Odot(p) * a).norm() < 1e-13);
    CHECK((SE2::Vee(SE2::Hat(a)) - a).norm() == 0.0);
  }
}

TEST_CASE("SE2 left Jacobian against numeric differentiation") {
  const double h = 1e-6;
  for (double theta : {0.0, 1e-6, 0.3, -1.2, 2.9}) {
    const Eigen::Vector3d xi(1.5, -0.7, theta);
    Eigen::Matrix3d numeric;
    const SE2 T_inv = SE2::Exp(xi).Inverse();
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[k] = h;
      numeric.col(k) =
          ((SE2::Exp(xi + d) * T_inv).Log() - (SE2::Exp(xi - d) * T_inv).Log()) / (2 * h);
    }
    const Eigen::Matrix3d J = SE2::LeftJacobian(xi);
    CHECK((J - numeric).norm() < 1e-7);
    CHECK((SE2::LeftJacobianInverse(xi) * J - Eigen::Matrix3d::Identity()).norm() < 1e-10);
  }
}

}  // namespace
}  // namespace whiteout::geometry
