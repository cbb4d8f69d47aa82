// The extrinsics of a Boreas sequence (calib/*.txt).
#pragma once

#include <Eigen/Core>

#include "core/geometry/se3.h"

namespace whiteout::boreas {

struct Calibration {
  geometry::SE3 T_applanix_lidar;
  geometry::SE3 T_radar_lidar;  // radar z points down
  bool has_radar_lidar = false;
};

// T_applanix_vehicle: the Applanix frame is x right, y forward, z up; the vehicle frame
// x forward, y left, z up.
inline geometry::SE3 ApplanixFromVehicleFrame() {
  Eigen::Matrix3d C;
  C << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  return geometry::SE3(geometry::SO3::FromMatrix(C), Eigen::Vector3d::Zero());
}

// The Boreas form of a dataset whose extrinsics are given relative to the vehicle (x
// forward, y left, z up), e.g. RADIATE's: the pipeline recovers T_vehicle_lidar and
// T_vehicle_radar from it exactly.
inline Calibration CalibrationFromVehicle(const geometry::SE3& T_vehicle_lidar,
                                          const geometry::SE3& T_vehicle_radar) {
  Calibration c;
  c.T_applanix_lidar = ApplanixFromVehicleFrame() * T_vehicle_lidar;
  c.T_radar_lidar = T_vehicle_radar.Inverse() * T_vehicle_lidar;
  c.has_radar_lidar = true;
  return c;
}

}  // namespace whiteout::boreas
