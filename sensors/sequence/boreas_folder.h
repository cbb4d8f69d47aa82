// A Boreas sequence folder on disk as a Sequence: lidar/<t>.bin and radar/<t>.png listed
// and sorted by stamp (read on demand), calib/, and applanix/*_poses.csv as ground truth.
// A folder with poses but no scans (e.g. ../shared/data/boreas-gt/*) is valid.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "sensors/model/sensor_model.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::sensors {

// Const methods only read files and immutable state: safe to call from several threads.
class BoreasFolder final : public Sequence {
 public:
  // Lists the scans, reads the calibration (calib/T_applanix_lidar.txt is required) and
  // every pose file present, and matches each frame to its pose row. The sensor models
  // come from `sensors.yaml` in the folder when present; else the Boreas defaults (the
  // Alpha-Prime; the Navtech by date), which RadarModel().source then says. An explicit
  // `radar_resolution_m` overrides the radar's bin size. Every scan read is checked
  // against its model. An error names the file and the problem (missing calib, bad scan
  // file name, duplicate stamp, bad CSV, a frame with no pose row, a bad sensors.yaml).
  static Result<std::unique_ptr<BoreasFolder>> Open(
      const std::filesystem::path& dir, std::optional<double> radar_resolution_m = std::nullopt);

  std::string Name() const override { return name_; }
  const boreas::Calibration& Calibration() const override { return calib_; }
  std::span<const int64_t> FrameTimes(Sensor sensor) const override;
  Result<boreas::LidarScan> Lidar(size_t index) const override;
  Result<boreas::RadarScan> Radar(size_t index) const override;
  // One row per frame when the folder has that sensor's scans; when it has none (a
  // ground-truth-only folder) the whole pose file.
  std::span<const boreas::PoseRecord> GroundTruth(Sensor sensor) const override;

  const std::filesystem::path& Path() const { return dir_; }
  const sensors::RadarModel& RadarModel() const { return radar_model_; }
  const sensors::LidarModel& LidarModel() const { return lidar_model_; }
  std::filesystem::path LidarPath(size_t index) const;
  std::filesystem::path RadarPath(size_t index) const;
  // applanix/camera_poses.csv in full (the devkit crops odometry to its time span);
  // empty when absent.
  std::span<const boreas::PoseRecord> CameraPoses() const { return camera_poses_; }

 private:
  BoreasFolder() = default;

  std::filesystem::path dir_;
  std::string name_;
  sensors::RadarModel radar_model_;
  sensors::LidarModel lidar_model_;
  boreas::Calibration calib_;
  std::vector<int64_t> lidar_times_, radar_times_;
  std::vector<boreas::PoseRecord> lidar_gt_, radar_gt_, camera_poses_;
};

}  // namespace whiteout::sensors
