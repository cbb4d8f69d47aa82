#include "sim/route/trajectory.h"

#include <doctest/doctest.h>

#include <cmath>

#include "core/geometry/so3.h"

namespace whiteout::sim {
namespace {

using geometry::SE3;
using geometry::SO3;

// A helix-like motion with known closed form: constant yaw rate and forward speed.
TrajectorySample Truth(int64_t t_us) {
  const double t = t_us * 1e-6, w = 0.4, v = 10.0;
  TrajectorySample s;
  s.t_us = t_us;
  const double psi = w * t;
  s.T_enu_lidar = SE3(SO3::RotZ(psi) * SO3::RotX(0.05), {v / w * std::sin(psi),
                                                         v / w * (1 - std::cos(psi)), 0.3 * t});
  s.velocity_enu = {v * std::cos(psi), v * std::sin(psi), 0.3};
  // Body rate of RotZ(wt) * RotX(c): C^T dC = RotX(c)^T [0,0,w]^ RotX(c).
  s.angular_velocity_lidar = SO3::RotX(0.05).Inverse() * Eigen::Vector3d(0, 0, w);
  return s;
}

Trajectory Sampled(int64_t step_us) {
  std::vector<TrajectorySample> v;
  for (int64_t t = 0; t <= 4000000; t += step_us) v.push_back(Truth(t));
  return *Trajectory::FromSamples(v);
}

TEST_CASE("interpolation reproduces the samples and a smooth motion between them") {
  const Trajectory tr = Sampled(100000);
  for (int64_t t : {0LL, 300000LL, 4000000LL}) {
    const SensorState s = tr.LidarStateAt(t);
    const TrajectorySample e = Truth(t);
    CHECK((s.T_enu_sensor.Translation() - e.T_enu_lidar.Translation()).norm() < 1e-9);
    CHECK((s.T_enu_sensor.Rotation().Inverse() * e.T_enu_lidar.Rotation()).Log().norm() < 1e-9);
  }
  double max_p = 0, max_r = 0, max_v = 0, max_w = 0;
  for (int64_t t = 13000; t < 4000000; t += 37000) {
    const SensorState s = tr.LidarStateAt(t);
    const TrajectorySample e = Truth(t);
    max_p = std::max(max_p, (s.T_enu_sensor.Translation() - e.T_enu_lidar.Translation()).norm());
    max_r = std::max(max_r, (s.T_enu_sensor.Rotation().Inverse() * e.T_enu_lidar.Rotation()).Log().norm());
    max_v = std::max(max_v, (s.velocity_enu - e.velocity_enu).norm());
    max_w = std::max(max_w, (s.angular_velocity_sensor - e.angular_velocity_lidar).norm());
  }
  // Hermite error ~ h^4 |p''''| / 384: 1e-4 * 10 * 0.4^3 ... well under a millimetre.
  CHECK(max_p < 1e-4);
  CHECK(max_r < 1e-6);
  CHECK(max_v < 2e-3);
  CHECK(max_w < 1e-4);
}

TEST_CASE("returned velocities are the derivatives of the returned pose") {
  const Trajectory tr = Sampled(250000);
  for (int64_t t = 50000; t < 3900000; t += 123457) {
    const SensorState a = tr.LidarStateAt(t - 500), b = tr.LidarStateAt(t + 500);
    const SensorState m = tr.LidarStateAt(t);
    const Eigen::Vector3d v_fd = (b.T_enu_sensor.Translation() - a.T_enu_sensor.Translation()) / 1e-3;
    const Eigen::Vector3d w_fd = (a.T_enu_sensor.Rotation().Inverse() * b.T_enu_sensor.Rotation()).Log() / 1e-3;
    CHECK((v_fd - m.velocity_enu).norm() < 1e-3);
    CHECK((w_fd - m.angular_velocity_sensor).norm() < 1e-4);
  }
}

TEST_CASE("a mounted sensor gets the lever-arm velocity and rotated body rates") {
  const Trajectory tr = Sampled(100000);
  const SE3 T_lidar_radar(SO3::RotX(M_PI), {0.3, -0.2, 0.21});
  const int64_t t = 1234567;
  const SensorState s = tr.StateAt(t, T_lidar_radar);
  const SensorState a = tr.StateAt(t - 500, T_lidar_radar), b = tr.StateAt(t + 500, T_lidar_radar);
  const Eigen::Vector3d v_fd = (b.T_enu_sensor.Translation() - a.T_enu_sensor.Translation()) / 1e-3;
  CHECK((v_fd - s.velocity_enu).norm() < 1e-3);
  const Eigen::Vector3d w_fd = (a.T_enu_sensor.Rotation().Inverse() * b.T_enu_sensor.Rotation()).Log() / 1e-3;
  CHECK((w_fd - s.angular_velocity_sensor).norm() < 1e-4);
  // The ground-truth record is exactly that pose.
  const boreas::PoseRecord r = tr.RecordAt(t, T_lidar_radar);
  CHECK(r.t_us == t);
  CHECK((r.T_enu_sensor.Matrix() - s.T_enu_sensor.Matrix()).norm() < 1e-9);
}

TEST_CASE("bad sample lists are errors") {
  CHECK_FALSE(Trajectory::FromSamples({Truth(0)}).ok());
  CHECK_FALSE(Trajectory::FromSamples({Truth(100), Truth(100)}).ok());
}

}  // namespace
}  // namespace whiteout::sim
