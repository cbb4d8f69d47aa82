// One row of a Boreas applanix/*_poses.csv, converted to SE(3).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "core/geometry/se3.h"

namespace whiteout::boreas {

struct PoseRecord {
  int64_t t_us = 0;                  // GPSTime column, always microseconds here
  geometry::SE3 T_enu_sensor;        // rotation by the devkit's roll/pitch/yaw convention
  Eigen::Vector3d velocity_enu = Eigen::Vector3d::Zero();          // vel_east, vel_north, vel_up
  Eigen::Vector3d angular_velocity_sensor = Eigen::Vector3d::Zero();  // (x, y, z) in sensor frame
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;  // as stored
};

}  // namespace whiteout::boreas
