// A RADIATE sequence folder as a Sequence, read as the dataset ships it:
//   Navtech_Polar.txt, Navtech_Polar/NNNNNN.png   radar (576 x 400 polar, 4 Hz)
//   velo_lidar.txt, velo_lidar/NNNNNN.csv         lidar (HDL-32E x,y,z,intensity,ring, 10 Hz)
//   default-calib.yaml                            extrinsics (the SDK's config file)
//   sensors.yaml                                  optional: overrides the sensor models
// Either sensor may be absent (not both). RADIATE has no ground truth poses here.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "sensors/model/sensor_model.h"
#include "sensors/radiate/radiate_radar_folder.h"
#include "sensors/radiate/radiate_timestamps.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::radiate {

// Const methods only read files: safe to call from several threads.
class RadiateFolder final : public sensors::Sequence {
 public:
  // Reads the timestamp files and default-calib.yaml; scans are read on demand and checked
  // against their models. Errors name the file.
  static Result<std::unique_ptr<RadiateFolder>> Open(const std::filesystem::path& dir);
  // True when `dir` looks like a RADIATE folder (a Navtech_Polar.txt or velo_lidar.txt).
  static bool Detect(const std::filesystem::path& dir);

  std::string Name() const override { return name_; }
  const boreas::Calibration& Calibration() const override { return calib_; }
  std::span<const int64_t> FrameTimes(sensors::Sensor sensor) const override;
  Result<boreas::LidarScan> Lidar(size_t index) const override;
  Result<boreas::RadarScan> Radar(size_t index) const override;
  std::span<const boreas::PoseRecord> GroundTruth(sensors::Sensor) const override { return {}; }

  const sensors::RadarModel& RadarModel() const { return radar_model_; }
  const sensors::LidarModel& LidarModel() const { return lidar_model_; }
  std::filesystem::path LidarPath(size_t index) const;

 private:
  RadiateFolder() = default;

  std::filesystem::path dir_;
  std::string name_;
  boreas::Calibration calib_;
  sensors::RadarModel radar_model_;
  sensors::LidarModel lidar_model_;
  std::optional<RadiateRadarFolder> radar_;
  std::vector<FrameTime> lidar_frames_;
  std::vector<int64_t> lidar_times_, radar_times_;
};

}  // namespace whiteout::radiate
