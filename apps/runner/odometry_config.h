// Everything one odometry run is configured by: the sensor's preprocessing, CT-ICP and
// the running map. Defaults are the paper's configuration for that sensor.
#pragma once

#include "core/base/result.h"
#include "core/estimation/ct_icp.h"
#include "sensors/lidar/lidar_preprocess_config.h"
#include "sensors/radar/radar_detect_config.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::runner {

// The running map CT-ICP associates against, in the odometry frame. Nearest-neighbour
// search covers one voxel around the query, so voxel_size_m bounds the association
// distance; min_point_spacing_m is the map's density (the paper: lidar 0.3 m, radar 1 m).
struct OdometryMapConfig {
  double voxel_size_m = 1.0;
  double min_point_spacing_m = 0.3;
  int max_points_per_voxel = 20;
  double max_distance_m = 100.0;  // voxels farther than this from the robot are dropped
  // A scan joins the map only once the robot has moved this far (or turned this much)
  // since the last scan that did, as a teach-and-repeat keyframe would; 0 adds every scan.
  // While standing still, every scan would otherwise add its fresh noise detections until
  // the voxels near the robot are full of them.
  double min_insert_distance_m = 0.0;
  double min_insert_rotation_deg = 0.0;
};

struct OdometryConfig {
  sensors::Sensor sensor = sensors::Sensor::kLidar;
  lidar::LidarPreprocessConfig lidar;
  radar::RadarDetectConfig radar;
  estimation::CtIcpConfig ct_icp = estimation::CtIcpConfig::Lidar();
  OdometryMapConfig map;
  // Ablation switch: false treats every point as taken at its scan's stamp (no
  // undistortion: rigid ICP with the motion prior), as a pipeline without CT-ICP would.
  bool motion_compensation = true;

  static OdometryConfig Lidar();
  static OdometryConfig Radar();
};

Status ValidateOdometryConfig(const OdometryConfig& config);

}  // namespace whiteout::runner

#include <filesystem>
#include <optional>
#include <string>

namespace whiteout::runner {

// The sensor's defaults, overridden by the YAML file's sections `lidar_preprocess`,
// `radar_detect`, `ct_icp`, `map` and `odometry` when a path is given.
Result<OdometryConfig> LoadOdometryConfig(sensors::Sensor sensor,
                                          const std::optional<std::filesystem::path>& yaml);
// The effective configuration as YAML (same sections), as written next to results.
std::string OdometryConfigYaml(const OdometryConfig& config);

}  // namespace whiteout::runner
