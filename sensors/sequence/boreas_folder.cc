#include "sensors/sequence/boreas_folder.h"

#include <algorithm>
#include <system_error>

#include "sensors/boreas/calib_file.h"
#include "sensors/boreas/internal/file_io.h"
#include "sensors/boreas/lidar_bin.h"
#include "sensors/boreas/pose_csv.h"
#include "sensors/boreas/radar_png.h"
#include "sensors/model/sensors_yaml.h"
#include "sensors/sequence/internal/list_stamps.h"
#include "sensors/sequence/internal/match_poses.h"

namespace whiteout::sensors {

namespace fs = std::filesystem;

namespace {

// The pose file, or no rows when it is absent.
Result<std::vector<boreas::PoseRecord>> ReadPosesIfPresent(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::vector<boreas::PoseRecord>{};
  return boreas::ReadPoseCsv(path);
}

}  // namespace

Result<std::unique_ptr<BoreasFolder>> BoreasFolder::Open(const fs::path& dir,
                                                         std::optional<double> radar_resolution_m) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Error{dir.string() + ": not a sequence folder"};
  std::unique_ptr<BoreasFolder> seq(new BoreasFolder());
  seq->dir_ = dir;
  const fs::path normal = dir.lexically_normal();
  seq->name_ = (normal.has_filename() ? normal : normal.parent_path()).filename().string();

  auto calib = boreas::ReadCalibration(dir);
  if (!calib.ok()) return calib.error();
  seq->calib_ = *calib;

  auto lidar_times = internal::ListStamps(dir / "lidar", ".bin");
  if (!lidar_times.ok()) return lidar_times.error();
  seq->lidar_times_ = std::move(lidar_times).value();
  auto radar_times = internal::ListStamps(dir / "radar", ".png");
  if (!radar_times.ok()) return radar_times.error();
  seq->radar_times_ = std::move(radar_times).value();

  auto models = ReadSensorsYamlIfPresent(dir);
  if (!models.ok()) return models.error();
  const int64_t first_stamp = !seq->radar_times_.empty()   ? seq->radar_times_.front()
                              : !seq->lidar_times_.empty() ? seq->lidar_times_.front()
                                                           : 0;
  seq->radar_model_ = models->radar ? *models->radar : BoreasRadarModelByDate(first_stamp);
  seq->lidar_model_ = models->lidar ? *models->lidar : AlphaPrimeLidarModel();
  if (radar_resolution_m) {
    seq->radar_model_.resolution_m = *radar_resolution_m;
    seq->radar_model_.source += "; resolution " + std::to_string(*radar_resolution_m) +
                                " m given explicitly";
    if (Status v = ValidateRadarModel(seq->radar_model_, dir.string()); !v.ok()) return v.error();
  }

  struct Source {
    const char* file;
    const std::vector<int64_t>* frames;
    std::vector<boreas::PoseRecord>* out;
  };
  for (const Source& s : {Source{"lidar_poses.csv", &seq->lidar_times_, &seq->lidar_gt_},
                          Source{"radar_poses.csv", &seq->radar_times_, &seq->radar_gt_},
                          Source{"camera_poses.csv", nullptr, &seq->camera_poses_}}) {
    const fs::path path = dir / "applanix" / s.file;
    auto poses = ReadPosesIfPresent(path);
    if (!poses.ok()) return poses.error();
    if (!s.frames || s.frames->empty() || poses->empty()) {
      *s.out = std::move(poses).value();
      continue;
    }
    auto matched = internal::MatchPosesToFrames(*poses, *s.frames, path.string());
    if (!matched.ok()) return matched.error();
    *s.out = std::move(matched).value();
  }
  return seq;
}

std::span<const int64_t> BoreasFolder::FrameTimes(Sensor sensor) const {
  return sensor == Sensor::kLidar ? lidar_times_ : radar_times_;
}

std::span<const boreas::PoseRecord> BoreasFolder::GroundTruth(Sensor sensor) const {
  return sensor == Sensor::kLidar ? lidar_gt_ : radar_gt_;
}

fs::path BoreasFolder::LidarPath(size_t index) const {
  return dir_ / "lidar" / boreas::internal::FileNameForStamp(lidar_times_.at(index), ".bin");
}

fs::path BoreasFolder::RadarPath(size_t index) const {
  return dir_ / "radar" / boreas::internal::FileNameForStamp(radar_times_.at(index), ".png");
}

Result<boreas::LidarScan> BoreasFolder::Lidar(size_t index) const {
  if (index >= lidar_times_.size()) {
    return Error{dir_.string() + ": lidar frame " + std::to_string(index) + " out of range (" +
                 std::to_string(lidar_times_.size()) + " frames)"};
  }
  const fs::path path = LidarPath(index);
  return boreas::ReadLidarBin(path, lidar_model_);
}

Result<boreas::RadarScan> BoreasFolder::Radar(size_t index) const {
  if (index >= radar_times_.size()) {
    return Error{dir_.string() + ": radar frame " + std::to_string(index) + " out of range (" +
                 std::to_string(radar_times_.size()) + " frames)"};
  }
  const fs::path path = RadarPath(index);
  return boreas::ReadRadarPng(path, radar_model_);
}

}  // namespace whiteout::sensors
