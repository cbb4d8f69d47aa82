// A small dense Gauss-Newton normal-equation accumulator: sums J^T W J and J^T W e over
// residual blocks (mergeable, for parallel reduction), then solves H dx = -b for the
// free dimensions only (the others stay at zero) and returns H^-1 as the covariance.
#pragma once

#include <cstddef>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <optional>

namespace whiteout::estimation {

template <int N>
struct NormalEquations {
  using MatrixN = Eigen::Matrix<double, N, N>;
  using VectorN = Eigen::Matrix<double, N, 1>;

  MatrixN H = MatrixN::Zero();
  VectorN b = VectorN::Zero();
  double cost = 0.0;  // 1/2 sum of weighted squared residuals
  size_t num_residuals = 0;

  // Adds a residual block e (M) with Jacobian J (M x N), information W (M x M), IRLS weight.
  template <typename DerivedJ, typename DerivedE, typename DerivedW>
  void Add(const Eigen::MatrixBase<DerivedJ>& J, const Eigen::MatrixBase<DerivedE>& e,
           const Eigen::MatrixBase<DerivedW>& W, double weight = 1.0) {
    const auto JtW = (weight * (J.transpose() * W)).eval();
    H.noalias() += JtW * J;
    b.noalias() += JtW * e;
    cost += 0.5 * weight * e.dot(W * e);
    ++num_residuals;
  }

  NormalEquations& operator+=(const NormalEquations& o) {
    H += o.H;
    b += o.b;
    cost += o.cost;
    num_residuals += o.num_residuals;
    return *this;
  }

  // dx for the free dimensions (mask[i] = true); nullopt when H restricted to them is
  // not positive definite. covariance (optional) gets H^-1 on the free block and
  // locked_variance on the diagonal of the locked dimensions.
  std::optional<VectorN> Solve(const std::array<bool, N>& free, MatrixN* covariance = nullptr,
                               double locked_variance = 1e-9) const {
    std::array<int, N> idx{};
    int n = 0;
    for (int i = 0; i < N; ++i)
      if (free[i]) idx[n++] = i;
    if (n == 0) return VectorN::Zero();
    Eigen::MatrixXd Hr(n, n);
    Eigen::VectorXd br(n);
    for (int r = 0; r < n; ++r) {
      br[r] = b[idx[r]];
      for (int c = 0; c < n; ++c) Hr(r, c) = H(idx[r], idx[c]);
    }
    Eigen::LLT<Eigen::MatrixXd> llt(Hr);
    if (llt.info() != Eigen::Success) return std::nullopt;
    const Eigen::VectorXd dr = llt.solve(-br);
    VectorN dx = VectorN::Zero();
    for (int r = 0; r < n; ++r) dx[idx[r]] = dr[r];
    if (covariance) {
      const Eigen::MatrixXd Pr = llt.solve(Eigen::MatrixXd::Identity(n, n));
      covariance->setZero();
      for (int i = 0; i < N; ++i)
        if (!free[i]) (*covariance)(i, i) = locked_variance;
      for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c) (*covariance)(idx[r], idx[c]) = Pr(r, c);
    }
    return dx;
  }

  std::optional<VectorN> Solve(MatrixN* covariance = nullptr) const {
    std::array<bool, N> all;
    all.fill(true);
    return Solve(all, covariance);
  }
};

// What one pass of a rigid (6-dof) registration sums over the matched points: the normal
// equations, how many matched and their squared distances (a TBB reduction's body).
struct RigidMatchSums {
  NormalEquations<6> ne;
  size_t matched = 0;
  double sq_dist = 0.0;
  RigidMatchSums& operator+=(const RigidMatchSums& o) {
    ne += o.ne;
    matched += o.matched;
    sq_dist += o.sq_dist;
    return *this;
  }
};

}  // namespace whiteout::estimation
