#include "core/estimation/doppler.h"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include "core/estimation/wnoa_trajectory.h"

namespace whiteout::estimation {
namespace {

TEST_CASE("Doppler correction Jacobian matches numeric differentiation") {
  const SE3 T_rs(geometry::SO3::RotZ(0.3), Eigen::Vector3d(0.2, -0.1, 0.5));
  const Matrix6d Ad_sr = T_rs.Inverse().Adjoint();
  const Eigen::Vector3d q(12.0, -7.0, 0.0);
  const Vector6d w = (Vector6d() << -9.0, 0.4, 0.0, 0.0, 0.0, 0.2).finished();
  const DopplerCorrection d = ComputeDopplerCorrection(q, Ad_sr, w, 0.049);
  for (int i = 0; i < 6; ++i) {
    Vector6d h = Vector6d::Zero();
    h[i] = 1e-6;
    const Eigen::Vector3d num = (ComputeDopplerCorrection(q, Ad_sr, w + h, 0.049).dq_s -
                                 ComputeDopplerCorrection(q, Ad_sr, w - h, 0.049).dq_s) /
                                2e-6;
    CHECK((d.ddq_dw.col(i) - num).norm() < 1e-8);
  }
  // The correction lies along the ray.
  CHECK(d.dq_s.normalized().cross(q.normalized()).norm() < 1e-9);
}

TEST_CASE("driving towards a target moves it along the ray by beta times the speed") {
  // Sensor = robot frame, driving forward at 10 m/s; target dead ahead and one at the side.
  const Matrix6d Ad = Matrix6d::Identity();
  Vector6d twist = Vector6d::Zero();
  twist[0] = 10.0;
  const Vector6d w = VarpiFromRobotTwist(twist);
  const auto ahead = ComputeDopplerCorrection(Eigen::Vector3d(30, 0, 0), Ad, w, 0.049);
  CHECK(ahead.dq_s.x() == doctest::Approx(-0.49));
  const auto side = ComputeDopplerCorrection(Eigen::Vector3d(0, 30, 0), Ad, w, 0.049);
  CHECK(side.dq_s.norm() < 1e-12);
  // A pure rotation about the sensor has no radial component.
  Vector6d spin = Vector6d::Zero();
  spin[5] = 0.5;
  CHECK(ComputeDopplerCorrection(Eigen::Vector3d(20, 5, 0), Ad, spin, 0.049).dq_s.norm() < 1e-12);
}

}  // namespace
}  // namespace whiteout::estimation
