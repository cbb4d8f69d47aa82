#include "sensors/sequence/mulran_folder.h"

#include <cstdio>
#include <numbers>
#include <system_error>

#include "sensors/boreas/calib_file.h"
#include "sensors/formats/float_cloud_bin.h"
#include "sensors/model/sensors_yaml.h"
#include "sensors/mulran/global_pose_csv.h"
#include "sensors/mulran/mulran_polar_png.h"
#include "sensors/sequence/internal/list_stamps.h"

namespace whiteout::sensors {

namespace fs = std::filesystem;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

int64_t NsToUs(int64_t ns) { return (ns + 500) / 1000; }

std::vector<boreas::PoseRecord> PosesAt(std::span<const mulran::GlobalPose> poses,
                                        std::span<const int64_t> frames_ns,
                                        std::span<const int64_t> frames_us, const geometry::SE3& T_base_sensor) {
  std::vector<boreas::PoseRecord> out;
  for (size_t i = 0; i < frames_ns.size(); ++i) {
    auto T = mulran::InterpolateGlobalPose(poses, frames_ns[i]);
    if (!T) return {};
    boreas::PoseRecord r;
    r.t_us = frames_us[i];
    r.T_enu_sensor = *T * T_base_sensor;
    out.push_back(r);
  }
  return out;
}

}  // namespace

LidarModel MulranLidarModel() {
  LidarModel m = SpinningLidarModel("Ouster OS1-64 (MulRan)", 64, 100000, 0.0);
  m.source = "MulRan: OS1-64, 10 Hz; stamp assumed at the start of the sweep (Ouster ROS driver)";
  m.max_range_m = 132.0;
  return m;
}

geometry::SE3 MulranDefaultBaseFromLidar() {
  const geometry::SO3 C = geometry::SO3::RotZ(179.6654 * kDeg) * geometry::SO3::RotY(0.0003 * kDeg) *
                          geometry::SO3::RotX(0.0001 * kDeg);
  return geometry::SE3(C, Eigen::Vector3d(1.7042, -0.021, 1.8047));
}

geometry::SE3 MulranDefaultBaseFromRadar() {
  // MulRan's radar frame is z up; the Navtech's clockwise azimuths are the Boreas radar
  // frame's (z down): a half turn about x between them.
  const geometry::SO3 C = geometry::SO3::RotZ(0.9 * kDeg) * geometry::SO3::RotX(std::numbers::pi);
  return geometry::SE3(C, Eigen::Vector3d(1.50, -0.04, 1.97));
}

bool MulranFolder::Detect(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "sensor_data/radar/polar", ec) || fs::is_directory(dir / "sensor_data/Ouster", ec);
}

Result<std::unique_ptr<MulranFolder>> MulranFolder::Open(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Error{dir.string() + ": not a sequence folder"};
  std::unique_ptr<MulranFolder> seq(new MulranFolder());
  seq->dir_ = dir;
  const fs::path normal = dir.lexically_normal();
  seq->name_ = (normal.has_filename() ? normal : normal.parent_path()).filename().string();

  auto models = ReadSensorsYamlIfPresent(dir);
  if (!models.ok()) return models.error();
  seq->radar_model_ = models->radar ? *models->radar : MulranRadarModel();
  seq->lidar_model_ = models->lidar ? *models->lidar : MulranLidarModel();

  auto radar = internal::ListStamps(dir / "sensor_data/radar/polar", ".png");
  if (!radar.ok()) return radar.error();
  seq->radar_ns_ = std::move(radar).value();
  auto lidar = internal::ListStamps(dir / "sensor_data/Ouster", ".bin");
  if (!lidar.ok()) return lidar.error();
  seq->lidar_ns_ = std::move(lidar).value();
  if (seq->radar_ns_.empty() && seq->lidar_ns_.empty())
    return Error{dir.string() + ": no sensor_data/radar/polar/<t_ns>.png or sensor_data/Ouster/<t_ns>.bin scans"};
  for (int64_t t : seq->radar_ns_) seq->radar_times_.push_back(NsToUs(t));
  for (int64_t t : seq->lidar_ns_) seq->lidar_times_.push_back(NsToUs(t));

  geometry::SE3 T_base_lidar = MulranDefaultBaseFromLidar(), T_base_radar = MulranDefaultBaseFromRadar();
  for (auto [file, out] : {std::pair{"T_base_lidar.txt", &T_base_lidar}, std::pair{"T_base_radar.txt", &T_base_radar}}) {
    const fs::path path = dir / "calib" / file;
    if (!fs::exists(path, ec)) {
      seq->warnings_.push_back(path.string() + " absent: using MulRan's published extrinsic (" +
                               (out == &T_base_lidar ? "base to Ouster" : "base to radar") +
                               "); add the file (4x4, the sensor in base_link) to override it");
      continue;
    }
    auto T = boreas::ReadTransform(path);
    if (!T.ok()) return T.error();
    *out = *T;
  }
  seq->calib_ = boreas::CalibrationFromVehicle(T_base_lidar, T_base_radar);

  const fs::path gt = dir / "global_pose.csv";
  if (fs::exists(gt, ec)) {
    auto poses = mulran::ReadGlobalPoseCsv(gt);
    if (!poses.ok()) return poses.error();
    seq->lidar_gt_ = PosesAt(*poses, seq->lidar_ns_, seq->lidar_times_, T_base_lidar);
    seq->radar_gt_ = PosesAt(*poses, seq->radar_ns_, seq->radar_times_, T_base_radar);
    for (auto [name, frames, got] : {std::tuple{"Ouster", &seq->lidar_ns_, &seq->lidar_gt_},
                                     std::tuple{"radar", &seq->radar_ns_, &seq->radar_gt_}}) {
      if (!frames->empty() && got->empty())
        seq->warnings_.push_back(gt.string() + " does not span every " + name + " frame: no " + name +
                                 " ground truth");
    }
  }
  for (const std::string& w : seq->warnings_) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return seq;
}

std::span<const int64_t> MulranFolder::FrameTimes(Sensor sensor) const {
  return sensor == Sensor::kLidar ? lidar_times_ : radar_times_;
}

std::span<const boreas::PoseRecord> MulranFolder::GroundTruth(Sensor sensor) const {
  return sensor == Sensor::kLidar ? lidar_gt_ : radar_gt_;
}

Result<boreas::LidarScan> MulranFolder::Lidar(size_t index) const {
  if (index >= lidar_times_.size()) {
    return Error{dir_.string() + ": lidar frame " + std::to_string(index) + " out of range (" +
                 std::to_string(lidar_times_.size()) + " frames)"};
  }
  const fs::path path = dir_ / "sensor_data/Ouster" / (std::to_string(lidar_ns_[index]) + ".bin");
  return ReadFloatCloudBin(path, lidar_times_[index], FloatCloudLayout::kInterleaved, lidar_model_);
}

Result<boreas::RadarScan> MulranFolder::Radar(size_t index) const {
  if (index >= radar_times_.size()) {
    return Error{dir_.string() + ": radar frame " + std::to_string(index) + " out of range (" +
                 std::to_string(radar_times_.size()) + " frames)"};
  }
  const fs::path path = dir_ / "sensor_data/radar/polar" / (std::to_string(radar_ns_[index]) + ".png");
  return mulran::ReadMulranPolarPng(path, radar_times_[index], radar_model_);
}

}  // namespace whiteout::sensors
