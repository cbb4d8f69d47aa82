#include "sensors/sequence/oxford_folder.h"

#include <system_error>

#include "sensors/boreas/calib_file.h"
#include "sensors/boreas/internal/file_io.h"
#include "sensors/boreas/radar_png.h"
#include "sensors/formats/float_cloud_bin.h"
#include "sensors/model/sensors_yaml.h"
#include "sensors/sequence/internal/list_stamps.h"

namespace whiteout::sensors {

namespace fs = std::filesystem;

LidarModel OxfordLidarModel() {
  LidarModel m = SpinningLidarModel("Velodyne HDL-32E (Oxford Radar RobotCar)", 32, 100000, 1.0);
  m.source = "Oxford Radar RobotCar: HDL-32E, 10 Hz; stamp assumed at the end of the sweep";
  m.max_range_m = 120.0;  // HDL-32E datasheet: up to 100 m; + 20 %
  return m;
}

bool OxfordFolder::Detect(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "velodyne_left", ec) || fs::is_regular_file(dir / "radar.timestamps", ec);
}

Result<std::unique_ptr<OxfordFolder>> OxfordFolder::Open(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Error{dir.string() + ": not a sequence folder"};
  std::unique_ptr<OxfordFolder> seq(new OxfordFolder());
  seq->dir_ = dir;
  const fs::path normal = dir.lexically_normal();
  seq->name_ = (normal.has_filename() ? normal : normal.parent_path()).filename().string();

  auto models = ReadSensorsYamlIfPresent(dir);
  if (!models.ok()) return models.error();
  seq->radar_model_ = models->radar ? *models->radar : OxfordRadarModel();
  seq->lidar_model_ = models->lidar ? *models->lidar : OxfordLidarModel();

  auto radar = internal::ListStamps(dir / "radar", ".png");
  if (!radar.ok()) return radar.error();
  seq->radar_times_ = std::move(radar).value();
  auto lidar = internal::ListStamps(dir / "velodyne_left", ".bin");
  if (!lidar.ok()) return lidar.error();
  seq->lidar_times_ = std::move(lidar).value();
  if (seq->radar_times_.empty() && seq->lidar_times_.empty())
    return Error{dir.string() + ": no radar/<t>.png or velodyne_left/<t>.bin scans"};

  // Extrinsics relative to the vehicle; a sensor without one cannot be used.
  geometry::SE3 T_vehicle_lidar, T_vehicle_radar;
  for (auto [present, file, out] :
       {std::tuple{!seq->lidar_times_.empty(), "T_vehicle_lidar.txt", &T_vehicle_lidar},
        std::tuple{!seq->radar_times_.empty(), "T_vehicle_radar.txt", &T_vehicle_radar}}) {
    const fs::path path = dir / "calib" / file;
    if (!present && !fs::exists(path, ec)) continue;
    if (!fs::exists(path, ec)) {
      return Error{path.string() + ": missing; add it (4x4, row major: the sensor in the vehicle " +
                   "frame, x forward, y left, z up) to use this folder's " +
                   (out == &T_vehicle_lidar ? "lidar" : "radar")};
    }
    auto T = boreas::ReadTransform(path);
    if (!T.ok()) return T.error();
    *out = *T;
  }
  seq->calib_ = boreas::CalibrationFromVehicle(T_vehicle_lidar, T_vehicle_radar);
  return seq;
}

std::span<const int64_t> OxfordFolder::FrameTimes(Sensor sensor) const {
  return sensor == Sensor::kLidar ? lidar_times_ : radar_times_;
}

Result<boreas::LidarScan> OxfordFolder::Lidar(size_t index) const {
  if (index >= lidar_times_.size()) {
    return Error{dir_.string() + ": lidar frame " + std::to_string(index) + " out of range (" +
                 std::to_string(lidar_times_.size()) + " frames)"};
  }
  const fs::path path =
      dir_ / "velodyne_left" / boreas::internal::FileNameForStamp(lidar_times_[index], ".bin");
  return ReadFloatCloudBin(path, lidar_times_[index], FloatCloudLayout::kPlanar, lidar_model_);
}

Result<boreas::RadarScan> OxfordFolder::Radar(size_t index) const {
  if (index >= radar_times_.size()) {
    return Error{dir_.string() + ": radar frame " + std::to_string(index) + " out of range (" +
                 std::to_string(radar_times_.size()) + " frames)"};
  }
  const fs::path path = dir_ / "radar" / boreas::internal::FileNameForStamp(radar_times_[index], ".png");
  return boreas::ReadRadarPng(path, radar_model_);
}

}  // namespace whiteout::sensors
