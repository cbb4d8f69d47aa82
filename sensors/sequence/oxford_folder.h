// An Oxford Radar RobotCar sequence folder as a Sequence:
//   radar/<t_us>.png              Navtech CTS350-X, the Oxford/Boreas polar PNG layout
//                                 (3768 bins of 0.0438 m, 400 azimuths, 4 Hz)
//   velodyne_left/<t_us>.bin      HDL-32E, planar float32 x..., y..., z..., intensity...
//                                 (the dataset's binary form), no per-point time
//   calib/T_vehicle_radar.txt     4x4 (whiteout's calib format): radar in the vehicle
//   calib/T_vehicle_lidar.txt     frame (x forward, y left, z up); the dataset's SDK gives
//                                 its extrinsics as x y z roll pitch yaw to its stereo
//                                 camera, so these are written once by the user
//   sensors.yaml                  optional: overrides the models
// Either sensor may be absent; each present sensor needs its calib file. No ground truth.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "sensors/model/sensor_model.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::sensors {

class OxfordFolder final : public Sequence {
 public:
  // Errors name the file: a missing calib file (and which to add), bad scan names, a bad
  // sensors.yaml. Scans are read on demand and checked against their models.
  static Result<std::unique_ptr<OxfordFolder>> Open(const std::filesystem::path& dir);
  // True when `dir` has a velodyne_left/ folder or a radar.timestamps file.
  static bool Detect(const std::filesystem::path& dir);

  std::string Name() const override { return name_; }
  const boreas::Calibration& Calibration() const override { return calib_; }
  std::span<const int64_t> FrameTimes(Sensor sensor) const override;
  Result<boreas::LidarScan> Lidar(size_t index) const override;
  Result<boreas::RadarScan> Radar(size_t index) const override;
  std::span<const boreas::PoseRecord> GroundTruth(Sensor) const override { return {}; }

  const sensors::RadarModel& RadarModel() const { return radar_model_; }
  const sensors::LidarModel& LidarModel() const { return lidar_model_; }

 private:
  OxfordFolder() = default;

  std::filesystem::path dir_;
  std::string name_;
  boreas::Calibration calib_;
  sensors::RadarModel radar_model_;
  sensors::LidarModel lidar_model_;
  std::vector<int64_t> lidar_times_, radar_times_;
};

// The Oxford Radar RobotCar HDL-32E: 32 rings, 10 Hz, clockwise; its binary clouds carry
// no time, and the stamp is taken as the end of the sweep (assumed as for RADIATE;
// a sensors.yaml stamp_fraction overrides it).
LidarModel OxfordLidarModel();

}  // namespace whiteout::sensors
