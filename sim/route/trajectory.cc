#include "sim/route/trajectory.h"

#include <algorithm>
#include <string>

#include "core/geometry/boreas_convention.h"
#include "core/geometry/so3.h"

namespace whiteout::sim {

using geometry::SE3;
using geometry::SO3;

Result<Trajectory> Trajectory::FromSamples(std::vector<TrajectorySample> samples) {
  if (samples.size() < 2)
    return Error{"trajectory: needs at least two samples, got " + std::to_string(samples.size())};
  for (size_t i = 1; i < samples.size(); ++i) {
    if (samples[i].t_us <= samples[i - 1].t_us)
      return Error{"trajectory: sample times not strictly increasing at index " +
                   std::to_string(i) + " (t_us " + std::to_string(samples[i].t_us) + ")"};
  }
  Trajectory t;
  t.samples_ = std::move(samples);
  return t;
}

SensorState Trajectory::LidarStateAt(int64_t t_us) const {
  t_us = std::clamp(t_us, begin_us(), end_us());
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t_us,
                             [](int64_t t, const TrajectorySample& s) { return t < s.t_us; });
  size_t i1 = static_cast<size_t>(it - samples_.begin());
  if (i1 >= samples_.size()) i1 = samples_.size() - 1;
  const size_t i0 = i1 - 1;
  const TrajectorySample& a = samples_[i0];
  const TrajectorySample& b = samples_[i1];
  const double h = (b.t_us - a.t_us) * 1e-6;
  const double s = (t_us - a.t_us) * 1e-6 / h;

  // Cubic Hermite basis and derivatives (d/ds).
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1;
  const double d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;

  const Eigen::Vector3d& p0 = a.T_enu_lidar.Translation();
  const Eigen::Vector3d& p1 = b.T_enu_lidar.Translation();
  const Eigen::Vector3d p = h00 * p0 + h10 * h * a.velocity_enu + h01 * p1 + h11 * h * b.velocity_enu;
  const Eigen::Vector3d v =
      (d00 * p0 + d10 * h * a.velocity_enu + d01 * p1 + d11 * h * b.velocity_enu) / h;

  // Rotation: C(s) = C0 Exp(phi(s)), phi(0) = 0, phi(1) = Log(C0^T C1); the tangents
  // map body rates through the inverse right Jacobian (J_r(phi) = J_l(-phi)).
  const SO3& C0 = a.T_enu_lidar.Rotation();
  const Eigen::Vector3d phi1 = (C0.Inverse() * b.T_enu_lidar.Rotation()).Log();
  const Eigen::Vector3d m0 = h * a.angular_velocity_lidar;
  const Eigen::Vector3d m1 = SO3::LeftJacobianInverse(-phi1) * (h * b.angular_velocity_lidar);
  const Eigen::Vector3d phi = h10 * m0 + h01 * phi1 + h11 * m1;
  const Eigen::Vector3d dphi = (d10 * m0 + d01 * phi1 + d11 * m1) / h;
  SensorState out;
  out.T_enu_sensor = SE3(C0 * SO3::Exp(phi), p);
  out.velocity_enu = v;
  out.angular_velocity_sensor = SO3::LeftJacobian(-phi) * dphi;
  return out;
}

SensorState Trajectory::StateAt(int64_t t_us, const SE3& T_lidar_sensor) const {
  const SensorState l = LidarStateAt(t_us);
  SensorState out;
  out.T_enu_sensor = l.T_enu_sensor * T_lidar_sensor;
  const Eigen::Vector3d lever_lidar = T_lidar_sensor.Translation();
  out.velocity_enu =
      l.velocity_enu + l.T_enu_sensor.Rotation() * l.angular_velocity_sensor.cross(lever_lidar);
  out.angular_velocity_sensor = T_lidar_sensor.Rotation().Inverse() * l.angular_velocity_sensor;
  return out;
}

boreas::PoseRecord Trajectory::RecordAt(int64_t t_us, const SE3& T_lidar_sensor) const {
  const SensorState s = StateAt(t_us, T_lidar_sensor);
  boreas::PoseRecord r;
  r.t_us = t_us;
  const geometry::RollPitchYaw rpy =
      geometry::BoreasRollPitchYawFromRotation(s.T_enu_sensor.Rotation());
  r.roll_rad = rpy.roll_rad;
  r.pitch_rad = rpy.pitch_rad;
  r.yaw_rad = rpy.yaw_rad;
  // Store the pose the angles describe, so a written and re-read CSV gives this record.
  r.T_enu_sensor =
      geometry::PoseFromBoreas(s.T_enu_sensor.Translation(), rpy.roll_rad, rpy.pitch_rad, rpy.yaw_rad);
  r.velocity_enu = s.velocity_enu;
  r.angular_velocity_sensor = s.angular_velocity_sensor;
  return r;
}

std::vector<double> Trajectory::CumulativeDistanceM() const {
  std::vector<double> d(samples_.size(), 0.0);
  for (size_t i = 1; i < samples_.size(); ++i)
    d[i] = d[i - 1] +
           (samples_[i].T_enu_lidar.Translation() - samples_[i - 1].T_enu_lidar.Translation()).norm();
  return d;
}

}  // namespace whiteout::sim
