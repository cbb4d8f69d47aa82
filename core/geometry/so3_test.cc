#include "core/geometry/so3.h"

#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

namespace whiteout::geometry {
namespace {

Eigen::Vector3d RandomAxis(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

TEST_CASE("SO3 exp/log round trip over random, tiny and near-pi angles") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0.0, std::numbers::pi - 1e-9);
  for (int i = 0; i < 2000; ++i) {
    double theta = angle(rng);
    if (i % 4 == 1) theta = std::pow(10.0, -2.0 - 10.0 * (i % 40) / 40.0);  // near 0
    if (i % 4 == 2) theta = std::numbers::pi - std::pow(10.0, -1.0 - 8.0 * (i % 40) / 40.0);
    const Eigen::Vector3d phi = theta * RandomAxis(rng);
    const SO3 C = SO3::Exp(phi);
    CHECK((C.Matrix() * C.Matrix().transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(C.Matrix().determinant() == doctest::Approx(1.0).epsilon(1e-12));
    const Eigen::Vector3d back = C.Log();
    CHECK((back - phi).norm() < 1e-9 * std::max(1.0, 1.0 / (std::numbers::pi - theta + 1e-3)));
    CHECK((SO3::Exp(back).Matrix() - C.Matrix()).norm() < 1e-12);
  }
}

TEST_CASE("SO3 exp matches Eigen's angle-axis and log at exactly pi is a valid rotation") {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 3).normalized();
  const Eigen::Matrix3d ref = Eigen::AngleAxisd(0.7, axis).toRotationMatrix();
  CHECK((SO3::Exp(0.7 * axis).Matrix() - ref).norm() < 1e-14);
  const SO3 C = SO3::Exp(std::numbers::pi * axis);
  const Eigen::Vector3d phi = C.Log();
  CHECK(phi.norm() == doctest::Approx(std::numbers::pi).epsilon(1e-12));
  CHECK(std::abs(std::abs(phi.normalized().dot(axis)) - 1.0) < 1e-12);
  CHECK((SO3::Exp(phi).Matrix() - C.Matrix()).norm() < 1e-12);
  CHECK(SO3().Log().norm() == 0.0);
}

TEST_CASE("hat and vee are inverse and hat is the cross product") {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.5, 0.1, 0.7);
  CHECK((Hat(a) * b - a.cross(b)).norm() < 1e-15);
  CHECK((Vee(Hat(a)) - a).norm() == 0.0);
}

TEST_CASE("SO3 composition and inverse agree with matrix products") {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    const SO3 A = SO3::Exp(2.0 * RandomAxis(rng)), B = SO3::Exp(1.0 * RandomAxis(rng));
    CHECK(((A * B).Matrix() - A.Matrix() * B.Matrix()).norm() < 1e-14);
    CHECK(((A * A.Inverse()).Matrix() - Eigen::Matrix3d::Identity()).norm() < 1e-14);
  }
}

TEST_CASE("SO3 left Jacobian matches numeric differentiation, and its inverse inverts it") {
  std::mt19937 rng(11);
  const double h = 1e-6;
  for (double theta : {0.0, 1e-7, 1e-5, 1e-3, 0.3, 1.5, 3.0, 3.1}) {
    const Eigen::Vector3d phi = theta * RandomAxis(rng);
    Eigen::Matrix3d numeric;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[k] = h;
      // Exp(phi + d) * Exp(phi)^-1 = Exp(J d).
      const Eigen::Vector3d plus = (SO3::Exp(phi + d) * SO3::Exp(phi).Inverse()).Log();
      const Eigen::Vector3d minus = (SO3::Exp(phi - d) * SO3::Exp(phi).Inverse()).Log();
      numeric.col(k) = (plus - minus) / (2.0 * h);
    }
    const Eigen::Matrix3d J = SO3::LeftJacobian(phi);
    CHECK((J - numeric).norm() < 1e-7);
    CHECK((SO3::LeftJacobianInverse(phi) * J - Eigen::Matrix3d::Identity()).norm() < 1e-9);
  }
}

TEST_CASE("SO3 projection of a perturbed matrix is a rotation") {
  Eigen::Matrix3d m = SO3::Exp(Eigen::Vector3d(0.1, 0.2, 0.3)).Matrix();
  m(0, 1) += 1e-4;
  const SO3 C = SO3::FromMatrix(m);
  CHECK((C.Matrix() * C.Matrix().transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK((C.Matrix() - m).norm() < 2e-4);
}

}  // namespace
}  // namespace whiteout::geometry
