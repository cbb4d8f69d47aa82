// The Boreas / Applanix attitude convention (pyboreas `yawPitchRollToRot`):
// C_enu_sensor = R1(roll) * R2(pitch) * R3(yaw), with frame-rotation (transposed)
// elementary matrices R1(r) = [[1,0,0],[0,c,s],[0,-s,c]] and so on.
#pragma once

#include <Eigen/Core>

#include "core/geometry/se3.h"

namespace whiteout::geometry {

// Elementary frame rotations as the devkit spells them.
Eigen::Matrix3d BoreasR1(double roll_rad);
Eigen::Matrix3d BoreasR2(double pitch_rad);
Eigen::Matrix3d BoreasR3(double yaw_rad);

SO3 RotationFromBoreasRollPitchYaw(double roll_rad, double pitch_rad, double yaw_rad);
// T_enu_sensor from a pose CSV row's position and attitude.
SE3 PoseFromBoreas(const Eigen::Vector3d& position_enu, double roll_rad, double pitch_rad,
                   double yaw_rad);

struct RollPitchYaw {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
};
// Inverse of RotationFromBoreasRollPitchYaw (pitch in [-pi/2, pi/2]); used by writers.
RollPitchYaw BoreasRollPitchYawFromRotation(const SO3& C_enu_sensor);

}  // namespace whiteout::geometry
