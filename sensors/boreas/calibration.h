// The extrinsics of a Boreas sequence (calib/*.txt).
#pragma once

#include "core/geometry/se3.h"

namespace whiteout::boreas {

struct Calibration {
  geometry::SE3 T_applanix_lidar;
  geometry::SE3 T_radar_lidar;  // radar z points down
  bool has_radar_lidar = false;
};

}  // namespace whiteout::boreas
