// Robust losses as IRLS weights. Each takes the whitened residual norm
// r = sqrt(e^T W e) and returns the weight w(r) = rho'(r) / r that multiplies the
// information of that residual in one Gauss-Newton step.
#pragma once

#include <algorithm>
#include <cmath>

namespace whiteout::estimation {

enum class LossKind { kL2, kHuber, kCauchy, kGemanMcClure, kTruncatedLeastSquares };

struct RobustLoss {
  LossKind kind = LossKind::kL2;
  double k = 1.0;  // scale in the units of r (metres for point residuals)

  static RobustLoss L2() { return {LossKind::kL2, 1.0}; }
  static RobustLoss Huber(double k) { return {LossKind::kHuber, k}; }
  static RobustLoss Cauchy(double k) { return {LossKind::kCauchy, k}; }
  static RobustLoss GemanMcClure(double k) { return {LossKind::kGemanMcClure, k}; }
  static RobustLoss TruncatedLeastSquares(double k) {
    return {LossKind::kTruncatedLeastSquares, k};
  }

  double Weight(double r) const {
    const double a = std::abs(r);
    switch (kind) {
      case LossKind::kL2:
        return 1.0;
      case LossKind::kHuber:  // rho = r^2/2 inside k, k|r| - k^2/2 outside
        return a <= k ? 1.0 : k / a;
      case LossKind::kCauchy: {  // rho = k^2/2 log(1 + r^2/k^2)
        const double u = a / k;
        return 1.0 / (1.0 + u * u);
      }
      case LossKind::kGemanMcClure: {  // rho = (r^2/2) / (k^2 + r^2) * k^2
        const double d = k * k + a * a;
        return (k * k * k * k) / (d * d);
      }
      case LossKind::kTruncatedLeastSquares:  // rho = min(r^2, k^2)/2
        return a <= k ? 1.0 : 0.0;
    }
    return 1.0;
  }

  // The loss itself, rho(r), whose derivative is Weight(r) * r (used by tests and costs).
  double Rho(double r) const {
    const double a = std::abs(r);
    switch (kind) {
      case LossKind::kL2:
        return 0.5 * a * a;
      case LossKind::kHuber:
        return a <= k ? 0.5 * a * a : k * a - 0.5 * k * k;
      case LossKind::kCauchy:
        return 0.5 * k * k * std::log1p((a / k) * (a / k));
      case LossKind::kGemanMcClure:
        return 0.5 * k * k * a * a / (k * k + a * a);
      case LossKind::kTruncatedLeastSquares:
        return 0.5 * std::min(a * a, k * k);
    }
    return 0.5 * a * a;
  }
};

}  // namespace whiteout::estimation
