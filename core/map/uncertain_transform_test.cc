#include "core/map/uncertain_transform.h"

#include <doctest/doctest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>
#include <string>

namespace whiteout::map {
namespace {

using geometry::Matrix6d;
using geometry::SE3;
using geometry::Vector6d;

Vector6d Sample(const Matrix6d& L, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vector6d z;
  for (int i = 0; i < 6; ++i) z[i] = n(rng);
  return L * z;
}

Matrix6d RandomCovariance(std::mt19937& rng, double trans_std, double rot_std) {
  std::normal_distribution<double> n(0.0, 1.0);
  Matrix6d A;
  for (int i = 0; i < 36; ++i) A(i / 6, i % 6) = n(rng);
  Matrix6d S = Vector6d(trans_std, trans_std, trans_std, rot_std, rot_std, rot_std).asDiagonal();
  // Correlated, and diagonal-dominant enough to be well conditioned.
  Matrix6d C = S * (0.3 * A * A.transpose() / 6.0 + Matrix6d::Identity()) * S;
  return 0.5 * (C + C.transpose());
}

double RelativeError(const Matrix6d& a, const Matrix6d& b) { return (a - b).norm() / b.norm(); }

TEST_CASE("Compose: covariance matches 20k Monte-Carlo samples of two perturbed edges") {
  std::mt19937 rng(42);
  Vector6d xi_ab, xi_bc;
  xi_ab << 8.0, 1.5, -0.3, 0.05, -0.02, 0.4;
  xi_bc << 9.0, -2.0, 0.2, -0.03, 0.04, -0.3;
  const UncertainTransform ab{SE3::Exp(xi_ab), RandomCovariance(rng, 0.05, 0.005)};
  const UncertainTransform bc{SE3::Exp(xi_bc), RandomCovariance(rng, 0.08, 0.008)};
  const UncertainTransform ac = Compose(ab, bc);
  CHECK((ac.T.Matrix() - (ab.T * bc.T).Matrix()).norm() < 1e-12);

  const Matrix6d L_ab = ab.covariance.llt().matrixL();
  const Matrix6d L_bc = bc.covariance.llt().matrixL();
  const SE3 T_ac_inv = ac.T.Inverse();
  constexpr int kSamples = 20000;
  Matrix6d sample_cov = Matrix6d::Zero();
  Vector6d mean = Vector6d::Zero();
  for (int i = 0; i < kSamples; ++i) {
    const SE3 T = SE3::Exp(Sample(L_ab, rng)) * ab.T * SE3::Exp(Sample(L_bc, rng)) * bc.T;
    const Vector6d e = (T * T_ac_inv).Log();  // left perturbation of the sample
    sample_cov += e * e.transpose();
    mean += e;
  }
  sample_cov /= kSamples;
  mean /= kSamples;
  // 20k samples: ~1% sampling error on the entries; first-order terms dominate here.
  CHECK(RelativeError(sample_cov, ac.covariance) < 0.04);
  CHECK(mean.norm() < 0.01);
  // The adjoint matters: naively summing the two covariances is far off.
  CHECK(RelativeError(sample_cov, ab.covariance + bc.covariance) > 0.3);
}

TEST_CASE("Compose: closed form for pure translation edges and a pure rotation") {
  // A yaw of 90 deg followed by an uncertain translation of 10 m along x: the second edge's
  // x uncertainty shows up as the composed y uncertainty.
  UncertainTransform ab{SE3(geometry::SO3::RotZ(M_PI / 2), Eigen::Vector3d::Zero()),
                        Matrix6d::Zero()};
  Matrix6d S_bc = Matrix6d::Zero();
  S_bc(0, 0) = 0.04;
  UncertainTransform bc{SE3(geometry::SO3(), Eigen::Vector3d(10, 0, 0)), S_bc};
  const UncertainTransform ac = Compose(ab, bc);
  Matrix6d expected = Matrix6d::Zero();
  expected(1, 1) = 0.04;
  CHECK((ac.covariance - expected).norm() < 1e-12);

  // Heading uncertainty of the first edge turns into lateral uncertainty d^2 sigma^2 at the
  // end of a 10 m second edge.
  Matrix6d S_yaw = Matrix6d::Zero();
  S_yaw(5, 5) = 1e-4;
  const UncertainTransform yaw{SE3(), S_yaw};
  const UncertainTransform ahead{SE3(geometry::SO3(), Eigen::Vector3d(10, 0, 0)),
                                 Matrix6d::Zero()};
  // T_ac = T_ab T_bc with T_ab uncertain: a left perturbation of T_ab stays in frame a.
  const UncertainTransform end = Invert(Compose(yaw, ahead));
  // In the end frame, the origin of a is at (-10, 0, 0) with lateral variance 100 * 1e-4.
  CHECK(end.covariance(1, 1) == doctest::Approx(100 * 1e-4).epsilon(1e-9));
  CHECK(end.covariance(5, 5) == doctest::Approx(1e-4).epsilon(1e-9));
}

TEST_CASE("Invert: covariance matches Monte-Carlo and inverting twice gives the original") {
  std::mt19937 rng(7);
  Vector6d xi;
  xi << 20.0, -15.0, 3.0, 0.3, -0.2, 1.1;  // long lever arm: rotation leaks into translation
  const UncertainTransform ab{SE3::Exp(xi), RandomCovariance(rng, 0.1, 0.01)};
  const UncertainTransform ba = Invert(ab);
  CHECK((ba.T.Matrix() - ab.T.Inverse().Matrix()).norm() < 1e-12);
  const UncertainTransform back = Invert(ba);
  CHECK((back.covariance - ab.covariance).norm() < 1e-12 * ab.covariance.norm());

  const Matrix6d L = ab.covariance.llt().matrixL();
  const SE3 T_ba_inv = ba.T.Inverse();
  constexpr int kSamples = 20000;
  Matrix6d sample_cov = Matrix6d::Zero();
  for (int i = 0; i < kSamples; ++i) {
    const SE3 T = (SE3::Exp(Sample(L, rng)) * ab.T).Inverse();
    const Vector6d e = (T * T_ba_inv).Log();
    sample_cov += e * e.transpose();
  }
  sample_cov /= kSamples;
  CHECK(RelativeError(sample_cov, ba.covariance) < 0.04);
  // Not the same matrix as the forward covariance (the adjoint mixes rotation in).
  CHECK(RelativeError(sample_cov, ab.covariance) > 0.3);
}

TEST_CASE("CheckCovariance accepts PSD and rejects asymmetric, indefinite and non-finite") {
  Matrix6d good = Matrix6d::Identity() * 1e-4;
  CHECK(CheckCovariance(good).ok());
  CHECK(CheckCovariance(Matrix6d::Zero()).ok());
  Matrix6d asym = good;
  asym(0, 1) = 1e-5;
  CHECK(!CheckCovariance(asym).ok());
  CHECK(CheckCovariance(asym).error().message.find("symmetric") != std::string::npos);
  Matrix6d indefinite = good;
  indefinite(2, 2) = -1e-4;
  CHECK(!CheckCovariance(indefinite).ok());
  Matrix6d nan = good;
  nan(3, 3) = std::nan("");
  CHECK(!CheckCovariance(nan).ok());
  CHECK(!CheckTransform(SE3(geometry::SO3(), Eigen::Vector3d(0, INFINITY, 0))).ok());
}

}  // namespace
}  // namespace whiteout::map
