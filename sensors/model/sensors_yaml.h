// sensors.yaml: the sensor description file a sequence folder may carry beside its data,
// declaring its radar and lidar models (either section may be absent):
//
//   radar:
//     name: Navtech CIR304-H
//     resolution_m: 0.0596      # required
//     range_offset_m: -0.31     # default 0
//     azimuths: 400             # default 0 (not checked)
//     range_bins: 3360          # default 0 (not checked)
//     encoder_ticks: 5600
//     sweep_hz: 4
//   lidar:
//     name: Velodyne HDL-32E
//     rings: 32                 # default 0 (not checked)
//     rotation_hz: 10
//     point_time: from_azimuth  # or stored
//     stamp_fraction: 1.0       # where in the turn the frame stamp falls
//     clockwise: true
//     min_sweep_fraction: 0.5
//     max_range_m: 330          # default: Alpha-Prime 300 m + 10 %
//     max_intensity: 255        # default: one byte of reflectivity
//
// Unknown keys are errors (a misspelt key must not silently fall back to a default).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "core/base/result.h"
#include "sensors/model/sensor_model.h"

namespace whiteout::sensors {

inline constexpr const char* kSensorsYaml = "sensors.yaml";

struct SensorModels {
  std::optional<RadarModel> radar;
  std::optional<LidarModel> lidar;
};

// Parses the file; every error names the file and the key.
Result<SensorModels> ReadSensorsYaml(const std::filesystem::path& path);
// `dir`/sensors.yaml when present, else no models.
Result<SensorModels> ReadSensorsYamlIfPresent(const std::filesystem::path& dir);
// The text ReadSensorsYaml parses back to the same models.
std::string SensorsYamlText(const SensorModels& models);

}  // namespace whiteout::sensors
