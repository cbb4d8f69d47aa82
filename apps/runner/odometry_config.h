// Everything one odometry run over a sequence is configured by: the sensor, its
// preprocessing (sensors/) and the pipeline's odometry (core/pipeline). Defaults are the
// paper's configuration for that sensor.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "core/base/result.h"
#include "core/pipeline/odometry_config.h"
#include "sensors/lidar/lidar_preprocess_config.h"
#include "sensors/radar/radar_detect_config.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::runner {

struct OdometryRunConfig {
  sensors::Sensor sensor = sensors::Sensor::kLidar;
  lidar::LidarPreprocessConfig lidar;
  radar::RadarDetectConfig radar;
  pipeline::OdometryConfig odometry = pipeline::OdometryConfig::Lidar();

  static OdometryRunConfig Lidar();
  static OdometryRunConfig Radar();
  static OdometryRunConfig For(sensors::Sensor sensor);
};

// The odometry's and the sensor preprocessing's checks; errors name the field.
Status ValidateOdometryRunConfig(const OdometryRunConfig& config);

// The sensor's defaults, overridden by the YAML file's sections `lidar_preprocess`,
// `radar_detect`, `ct_icp`, `map` and `odometry` when a path is given.
Result<OdometryRunConfig> LoadOdometryConfig(sensors::Sensor sensor,
                                             const std::optional<std::filesystem::path>& yaml);
// The effective configuration as YAML (same sections), as written next to results.
std::string OdometryConfigYaml(const OdometryRunConfig& config);

class ConfigDocument;
class EffectiveConfig;
// The odometry's sections of a configuration document, for commands that read more.
void ReadOdometrySections(ConfigDocument& doc, OdometryRunConfig& config);
void AddOdometrySections(EffectiveConfig& eff, const OdometryRunConfig& config);

}  // namespace whiteout::runner
