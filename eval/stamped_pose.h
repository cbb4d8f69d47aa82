// A pose with its time stamp, in the devkit's odometry convention: T_vi maps points
// from the fixed (inertial) frame i to the sensor/vehicle frame v at time t_us.
#pragma once

#include <cstdint>

#include "core/geometry/se3.h"

namespace whiteout::eval {

struct StampedPose {
  int64_t t_us = 0;
  geometry::SE3 T_vi;
};

}  // namespace whiteout::eval
