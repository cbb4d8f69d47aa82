#include "sensors/radiate/radiate_folder.h"

#include <cstdio>
#include <system_error>

#include "sensors/model/sensors_yaml.h"
#include "sensors/radiate/radiate_calib.h"
#include "sensors/radiate/radiate_lidar_csv.h"
#include "sensors/radiate/radiate_polar_scan.h"

namespace whiteout::radiate {

namespace fs = std::filesystem;

bool RadiateFolder::Detect(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "Navtech_Polar.txt", ec) ||
         fs::is_regular_file(dir / "velo_lidar.txt", ec);
}

Result<std::unique_ptr<RadiateFolder>> RadiateFolder::Open(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Error{dir.string() + ": not a sequence folder"};
  if (!Detect(dir)) {
    return Error{dir.string() + ": not a RADIATE folder (no Navtech_Polar.txt or velo_lidar.txt)"};
  }
  std::unique_ptr<RadiateFolder> seq(new RadiateFolder());
  seq->dir_ = dir;
  const fs::path normal = dir.lexically_normal();
  seq->name_ = (normal.has_filename() ? normal : normal.parent_path()).filename().string();

  auto models = sensors::ReadSensorsYamlIfPresent(dir);
  if (!models.ok()) return models.error();
  seq->radar_model_ = models->radar ? *models->radar : sensors::RadiateRadarModel();
  seq->lidar_model_ = models->lidar ? *models->lidar : RadiateLidarModel();
  if (!models->radar) seq->radar_model_.source = "RADIATE default (no sensors.yaml): " + seq->radar_model_.source;

  auto calib = ReadRadiateCalibration(dir / "default-calib.yaml");
  if (!calib.ok()) return calib.error();
  seq->calib_ = *calib;

  if (fs::is_regular_file(dir / "Navtech_Polar.txt", ec)) {
    auto radar = RadiateRadarFolder::Open(dir);
    if (!radar.ok()) return radar.error();
    seq->radar_ = std::move(radar).value();
    for (size_t i = 0; i < seq->radar_->size(); ++i) seq->radar_times_.push_back(seq->radar_->StampUs(i));
  }
  if (fs::is_regular_file(dir / "velo_lidar.txt", ec)) {
    auto frames = ReadFrameTimes(dir / "velo_lidar.txt");
    if (!frames.ok()) return frames.error();
    seq->lidar_frames_ = std::move(frames).value();
    for (const FrameTime& f : seq->lidar_frames_) seq->lidar_times_.push_back((f.time_ns + 500) / 1000);
  }
  return seq;
}

std::span<const int64_t> RadiateFolder::FrameTimes(sensors::Sensor sensor) const {
  return sensor == sensors::Sensor::kLidar ? lidar_times_ : radar_times_;
}

fs::path RadiateFolder::LidarPath(size_t index) const {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.csv", lidar_frames_.at(index).frame);
  return dir_ / "velo_lidar" / name;
}

Result<boreas::LidarScan> RadiateFolder::Lidar(size_t index) const {
  if (index >= lidar_times_.size()) {
    return Error{dir_.string() + ": lidar frame " + std::to_string(index) + " out of range (" +
                 std::to_string(lidar_times_.size()) + " frames)"};
  }
  return ReadVeloCsv(LidarPath(index), lidar_times_[index], lidar_model_);
}

Result<boreas::RadarScan> RadiateFolder::Radar(size_t index) const {
  if (index >= radar_times_.size()) {
    return Error{dir_.string() + ": radar frame " + std::to_string(index) + " out of range (" +
                 std::to_string(radar_times_.size()) + " frames)"};
  }
  auto scan = radar_->Scan(index);
  if (!scan.ok()) return scan;
  scan->resolution_m = radar_model_.resolution_m;
  scan->range_offset_m = radar_model_.range_offset_m;
  const std::string file = radar_->PngPath(index).string();
  if (Status s = sensors::CheckRadarScan(*scan, radar_model_, file); !s.ok()) return s.error();
  return scan;
}

}  // namespace whiteout::radiate
