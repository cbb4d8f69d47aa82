// Solves a symmetric positive-definite block-tridiagonal system of 6x6 blocks,
// H x = b with H = tridiag(U[k-1]^T, D[k], U[k]), by block elimination in O(n).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/base/result.h"

namespace whiteout::eval::internal {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// D has n blocks, U has n - 1 (U[k] couples x[k] and x[k+1]); an error when a pivot
// block is not positive definite.
Result<std::vector<Vector6>> SolveBlockTridiagonal(const std::vector<Matrix6>& D,
                                                   const std::vector<Matrix6>& U,
                                                   const std::vector<Vector6>& b);

}  // namespace whiteout::eval::internal
