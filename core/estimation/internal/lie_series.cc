#include "core/estimation/internal/lie_series.h"

#include <array>

namespace whiteout::estimation::internal {
namespace {

using geometry::Matrix6d;
using geometry::SE3;
using geometry::Vector6d;

constexpr int kTerms = 24;

// f(xi) = sum_n c_n (xi^curly)^n v. With u_N = c_N v, u_k = c_k v + X u_{k+1}:
// D_k = X D_{k+1} - u_{k+1}^curly, because d(X u)/dxi = X du/dxi - u^curly.
// envelope[n] bounds |c_n|. Terms are dropped once the bound on the derivative of the
// n-th term, n e_n (phi^(n-1) + n rho phi^(n-2)), falls below 1e-17 (rho enters X
// nilpotently, so its powers stay linear).
Matrix6d SeriesDerivative(const std::array<double, kTerms>& c,
                          const std::array<double, kTerms>& envelope, const Vector6d& xi,
                          const Vector6d& v) {
  const double rho = xi.head<3>().norm();
  const double phi = xi.tail<3>().norm();
  int terms = 2;
  double phi_pow = 1.0;  // phi^(n-2)
  for (; terms < kTerms; ++terms) {
    const double n = static_cast<double>(terms);
    const double bound = n * envelope[terms] * (phi_pow * phi + n * rho * phi_pow);
    if (bound < 1e-17) break;
    phi_pow *= phi;
  }
  const Matrix6d X = SE3::CurlyHat(xi);
  Vector6d u = c[terms - 1] * v;
  Matrix6d D = Matrix6d::Zero();
  for (int k = terms - 2; k >= 0; --k) {
    D = X * D - SE3::CurlyHat(u);
    u = c[k] * v + X * u;
  }
  return D;
}

std::array<double, kTerms> JacobianCoefficients() {
  std::array<double, kTerms> c{};
  double factorial = 1.0;  // (n+1)!
  for (int n = 0; n < kTerms; ++n) {
    factorial *= static_cast<double>(n + 1);
    c[n] = 1.0 / factorial;
  }
  return c;
}

std::array<double, kTerms> InverseJacobianCoefficients() {
  // B_n / n! with Bernoulli numbers B_1 = -1/2 (J^-1 = sum B_n/n! X^n).
  const double bernoulli[kTerms] = {1.0,
                                    -0.5,
                                    1.0 / 6.0,
                                    0.0,
                                    -1.0 / 30.0,
                                    0.0,
                                    1.0 / 42.0,
                                    0.0,
                                    -1.0 / 30.0,
                                    0.0,
                                    5.0 / 66.0,
                                    0.0,
                                    -691.0 / 2730.0,
                                    0.0,
                                    7.0 / 6.0,
                                    0.0,
                                    -3617.0 / 510.0,
                                    0.0,
                                    43867.0 / 798.0,
                                    0.0,
                                    -174611.0 / 330.0,
                                    0.0,
                                    854513.0 / 138.0,
                                    0.0};
  std::array<double, kTerms> c{};
  double factorial = 1.0;  // n!
  for (int n = 0; n < kTerms; ++n) {
    if (n > 0) factorial *= static_cast<double>(n);
    c[n] = bernoulli[n] / factorial;
  }
  return c;
}

std::array<double, kTerms> InverseJacobianEnvelope() {
  // |B_n / n!| <= 2.2 / (2 pi)^n for n >= 2 (B_n/n! ~ 2/(2 pi)^n for even n).
  std::array<double, kTerms> e{};
  double p = 1.0;
  for (int n = 0; n < kTerms; ++n) {
    e[n] = 2.2 * p;
    p /= 2.0 * 3.14159265358979323846;
  }
  return e;
}

}  // namespace

Matrix6d LeftJacobianTimesVectorDerivative(const Vector6d& xi, const Vector6d& v) {
  static const std::array<double, kTerms> c = JacobianCoefficients();
  return SeriesDerivative(c, c, xi, v);
}

Matrix6d LeftJacobianInverseTimesVectorDerivative(const Vector6d& xi, const Vector6d& v) {
  static const std::array<double, kTerms> c = InverseJacobianCoefficients();
  static const std::array<double, kTerms> e = InverseJacobianEnvelope();
  return SeriesDerivative(c, e, xi, v);
}

}  // namespace whiteout::estimation::internal
