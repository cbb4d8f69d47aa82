// A continuous vehicle trajectory: pose, velocity and angular velocity of the lidar
// frame at any time, from timestamped samples that carry their own velocities.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/base/result.h"
#include "core/geometry/se3.h"
#include "sensors/boreas/pose.h"

namespace whiteout::sim {

// One trajectory sample in the lidar frame (the Boreas ground truth's reference sensor).
struct TrajectorySample {
  int64_t t_us = 0;
  geometry::SE3 T_enu_lidar;
  Eigen::Vector3d velocity_enu = Eigen::Vector3d::Zero();          // of the lidar origin
  Eigen::Vector3d angular_velocity_lidar = Eigen::Vector3d::Zero();  // body rates, lidar frame
};

// Motion of one sensor at one instant.
struct SensorState {
  geometry::SE3 T_enu_sensor;
  Eigen::Vector3d velocity_enu = Eigen::Vector3d::Zero();             // sensor origin
  Eigen::Vector3d angular_velocity_sensor = Eigen::Vector3d::Zero();  // sensor frame
};

class Trajectory {
 public:
  Trajectory() = default;
  // Samples must be strictly increasing in time and at least two.
  static Result<Trajectory> FromSamples(std::vector<TrajectorySample> samples);

  int64_t begin_us() const { return samples_.front().t_us; }
  int64_t end_us() const { return samples_.back().t_us; }
  const std::vector<TrajectorySample>& samples() const { return samples_; }

  // Lidar state at t_us, clamped to [begin_us, end_us]. Position is the cubic Hermite
  // through the samples' positions and velocities; rotation is C0 * Exp(phi(s)) with
  // phi a cubic Hermite in the tangent space at C0 that matches both samples' body
  // rates, so the returned velocities are the derivatives of the returned pose.
  SensorState LidarStateAt(int64_t t_us) const;
  // State of a sensor rigidly mounted at T_lidar_sensor.
  SensorState StateAt(int64_t t_us, const geometry::SE3& T_lidar_sensor) const;
  // The ground-truth CSV row for that sensor at t_us (exactly the pose StateAt returns).
  boreas::PoseRecord RecordAt(int64_t t_us, const geometry::SE3& T_lidar_sensor) const;

  // Arc length (metres) along the sampled positions up to each sample.
  std::vector<double> CumulativeDistanceM() const;

 private:
  std::vector<TrajectorySample> samples_;
};

}  // namespace whiteout::sim
