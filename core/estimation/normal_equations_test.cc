#include "core/estimation/normal_equations.h"

#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <random>

namespace whiteout::estimation {
namespace {

TEST_CASE("accumulated normal equations solve a weighted linear least-squares problem") {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Matrix<double, 4, 1> x_true(1.0, -2.0, 0.5, 3.0);
  NormalEquations<4> a, b;
  Eigen::MatrixXd A(60, 4);
  Eigen::VectorXd y(60);
  for (int i = 0; i < 30; ++i) {
    Eigen::Matrix<double, 2, 4> J;
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 4; ++c) J(r, c) = n(rng);
    const Eigen::Vector2d e = -J * x_true + 0.01 * Eigen::Vector2d(n(rng), n(rng));
    A.middleRows<2>(2 * i) = J;
    y.segment<2>(2 * i) = -e;
    (i % 2 ? a : b).Add(J, e, Eigen::Matrix2d::Identity());
  }
  a += b;
  CHECK(a.num_residuals == 30);
  Eigen::Matrix4d cov;
  const auto dx = a.Solve(&cov);
  REQUIRE(dx.has_value());
  const Eigen::Vector4d ls = A.colPivHouseholderQr().solve(y);
  CHECK((*dx - ls).norm() < 1e-9);
  CHECK((cov * a.H - Eigen::Matrix4d::Identity()).norm() < 1e-9);

  // Locking dimensions 1 and 3: they stay at zero and get the locked variance.
  const auto dl = a.Solve({true, false, true, false}, &cov, 1e-6);
  REQUIRE(dl.has_value());
  CHECK((*dl)[1] == 0.0);
  CHECK((*dl)[3] == 0.0);
  CHECK(cov(1, 1) == 1e-6);
  CHECK(cov(0, 1) == 0.0);
}

TEST_CASE("a rank-deficient system is reported, not solved") {
  NormalEquations<2> ne;
  ne.Add(Eigen::RowVector2d(1.0, 1.0), Eigen::Matrix<double, 1, 1>(1.0),
         Eigen::Matrix<double, 1, 1>(1.0));
  CHECK_FALSE(ne.Solve().has_value());
  CHECK(ne.Solve({true, false}).has_value());
}

}  // namespace
}  // namespace whiteout::estimation
