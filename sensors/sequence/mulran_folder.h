// A MulRan sequence folder (e.g. `KAIST01/`) as a Sequence:
//   sensor_data/radar/polar/<t_ns>.png   Navtech CIR204-H polar image: 3360 range rows of
//                                        0.05952 m x 400 azimuth columns, 4 Hz, no metadata
//                                        (sensors/mulran/mulran_polar_png.h)
//   sensor_data/Ouster/<t_ns>.bin        Ouster OS1-64, KITTI-style float32 x y z intensity,
//                                        10 Hz, no per-point time (taken from azimuth)
//   global_pose.csv                      optional ground truth: stamp_ns + 3x4 T_world_base
//   calib/T_base_lidar.txt               optional 4x4 (whiteout's calib format): the Ouster /
//   calib/T_base_radar.txt               the radar (Boreas radar frame: x forward, y right,
//                                        z down) in base_link (x forward, y left, z up)
//   sensors.yaml                         optional: overrides the models
// The file names are the stamps; sensor_data/data_stamp.csv (the player's interleaving of
// all sensors) adds nothing and is not needed. Without calib files the extrinsics MulRan
// publishes are used, with a warning (MulRanDefault* below).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/geometry/se3.h"
#include "sensors/model/sensor_model.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::sensors {

class MulranFolder final : public Sequence {
 public:
  // Errors name the file: bad scan names, a bad calib file, a bad global_pose.csv, a bad
  // sensors.yaml, no scans. Scans are read on demand and checked against their models.
  static Result<std::unique_ptr<MulranFolder>> Open(const std::filesystem::path& dir);
  // True when `dir` has sensor_data/radar/polar/ or sensor_data/Ouster/.
  static bool Detect(const std::filesystem::path& dir);

  std::string Name() const override { return name_; }
  const boreas::Calibration& Calibration() const override { return calib_; }
  std::span<const int64_t> FrameTimes(Sensor sensor) const override;
  Result<boreas::LidarScan> Lidar(size_t index) const override;
  Result<boreas::RadarScan> Radar(size_t index) const override;
  // T_world_sensor at each frame (global_pose.csv interpolated, composed with the
  // extrinsic); empty when the file is absent or does not span every frame of the sensor.
  std::span<const boreas::PoseRecord> GroundTruth(Sensor sensor) const override;

  const sensors::RadarModel& RadarModel() const { return radar_model_; }
  const sensors::LidarModel& LidarModel() const { return lidar_model_; }
  // What was assumed rather than read (default extrinsics, ground truth not spanning the
  // frames), one line each.
  const std::vector<std::string>& Warnings() const { return warnings_; }

 private:
  MulranFolder() = default;

  std::filesystem::path dir_;
  std::string name_;
  boreas::Calibration calib_;
  sensors::RadarModel radar_model_;
  sensors::LidarModel lidar_model_;
  std::vector<int64_t> lidar_ns_, radar_ns_;      // file stamps
  std::vector<int64_t> lidar_times_, radar_times_;  // the same in microseconds
  std::vector<boreas::PoseRecord> lidar_gt_, radar_gt_;
  std::vector<std::string> warnings_;
};

// The Ouster OS1-64 of MulRan: 64 rings, 10 Hz, clockwise; the stamp is taken as the
// start of the sweep (the Ouster ROS driver stamps a scan with its first column's time;
// a sensors.yaml stamp_fraction overrides it). OS1 datasheet range 120 m, + 10 %.
LidarModel MulranLidarModel();

// The extrinsics MulRan publishes (its file player's calib_base2ouster / base2radar):
// Ouster at (1.7042, -0.021, 1.8047) m, roll 0.0001, pitch 0.0003, yaw 179.6654 deg;
// radar at (1.50, -0.04, 1.97) m, yaw 0.9 deg (z up; turned to the Boreas z-down radar
// frame here).
geometry::SE3 MulranDefaultBaseFromLidar();
geometry::SE3 MulranDefaultBaseFromRadar();

}  // namespace whiteout::sensors
