#include "eval/internal/block_tridiagonal.h"

#include <Eigen/Cholesky>
#include <string>

namespace whiteout::eval::internal {

Result<std::vector<Vector6>> SolveBlockTridiagonal(const std::vector<Matrix6>& D,
                                                   const std::vector<Matrix6>& U,
                                                   const std::vector<Vector6>& b) {
  const size_t n = D.size();
  if (n == 0 || U.size() + 1 != n || b.size() != n) return Error{"block sizes do not match"};
  // Forward: C[k] = M[k]^-1 U[k], d[k] = M[k]^-1 (b[k] - U[k-1]^T d[k-1]),
  // M[k] = D[k] - U[k-1]^T C[k-1].
  std::vector<Matrix6> C(n);
  std::vector<Vector6> d(n);
  for (size_t k = 0; k < n; ++k) {
    Matrix6 M = D[k];
    Vector6 r = b[k];
    if (k > 0) {
      M -= U[k - 1].transpose() * C[k - 1];
      r -= U[k - 1].transpose() * d[k - 1];
    }
    const Eigen::LLT<Matrix6> llt(M);
    if (llt.info() != Eigen::Success) {
      return Error{"pivot block " + std::to_string(k) + " is not positive definite"};
    }
    if (k + 1 < n) C[k] = llt.solve(U[k]);
    d[k] = llt.solve(r);
  }
  std::vector<Vector6> x(n);
  x[n - 1] = d[n - 1];
  for (size_t k = n - 1; k-- > 0;) x[k] = d[k] - C[k] * x[k + 1];
  return x;
}

}  // namespace whiteout::eval::internal
