#include "apps/runner/feature_source.h"

#include <chrono>
#include <string>

namespace whiteout::runner {

using geometry::SE3;

SE3 ApplanixFromVehicle() {
  Eigen::Matrix3d C;
  C << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  return SE3(geometry::SO3::FromMatrix(C), Eigen::Vector3d::Zero());
}

Result<SE3> RobotFromSensor(const sensors::Sequence& seq, sensors::Sensor sensor) {
  const auto& calib = seq.Calibration();
  const SE3 T_vehicle_lidar = ApplanixFromVehicle().Inverse() * calib.T_applanix_lidar;
  if (sensor == sensors::Sensor::kLidar) return T_vehicle_lidar;
  if (!calib.has_radar_lidar)
    return Error{seq.Name() + ": calib/T_radar_lidar.txt is needed for radar odometry"};
  return T_vehicle_lidar * calib.T_radar_lidar.Inverse();
}

const char* SensorName(sensors::Sensor sensor) {
  return sensor == sensors::Sensor::kLidar ? "lidar" : "radar";
}

Result<cloud::PointCloud> FeatureSource::Frame(size_t index) {
  const auto t0 = std::chrono::steady_clock::now();
  Result<cloud::PointCloud> out = Error{""};
  if (sensor_ == sensors::Sensor::kLidar) {
    auto scan = seq_.Lidar(index);
    if (!scan.ok()) return scan.error();
    out = lidar_.Process(*scan);
  } else {
    auto scan = seq_.Radar(index);
    if (!scan.ok()) return scan.error();
    out = radar_.Detect(*scan);
  }
  preprocess_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!out.ok())
    return Error{seq_.Name() + " " + SensorName(sensor_) + " frame " + std::to_string(index) +
                 ": " + out.error().message};
  return out;
}

std::string RunName(const sensors::Sequence& seq) {
  std::string name = seq.Name();
  for (char& c : name)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
  return name == "-" || name.empty() ? "_" : name;
}

}  // namespace whiteout::runner
