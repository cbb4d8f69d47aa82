#include "eval/internal/block_tridiagonal.h"

#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <random>

namespace whiteout::eval::internal {
namespace {

TEST_CASE("block elimination matches a dense solve") {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  const size_t n = 5;
  // H = J^T J + I from a random banded J, so it is SPD and block tridiagonal.
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(12 * (n - 1), 6 * n);
  for (size_t k = 0; k + 1 < n; ++k)
    for (int r = 0; r < 12; ++r)
      for (int c = 0; c < 12; ++c) J(12 * k + r, 6 * k + c) = g(rng);
  const Eigen::MatrixXd H = J.transpose() * J + Eigen::MatrixXd::Identity(6 * n, 6 * n);
  Eigen::VectorXd b(6 * n);
  for (auto& v : b) v = g(rng);
  std::vector<Matrix6> D(n), U(n - 1);
  std::vector<Vector6> bb(n);
  for (size_t k = 0; k < n; ++k) {
    D[k] = H.block<6, 6>(6 * k, 6 * k);
    if (k + 1 < n) U[k] = H.block<6, 6>(6 * k, 6 * k + 6);
    bb[k] = b.segment<6>(6 * k);
  }
  const auto x = SolveBlockTridiagonal(D, U, bb);
  REQUIRE(x.ok());
  const Eigen::VectorXd dense = H.ldlt().solve(b);
  for (size_t k = 0; k < n; ++k) CHECK(((*x)[k] - dense.segment<6>(6 * k)).norm() < 1e-9);

  D[2] = -Matrix6::Identity() * 1e3;
  CHECK_FALSE(SolveBlockTridiagonal(D, U, bb).ok());
}

}  // namespace
}  // namespace whiteout::eval::internal
