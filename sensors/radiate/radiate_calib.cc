#include "sensors/radiate/radiate_calib.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>

namespace whiteout::radiate {

namespace {

using geometry::SE3;
using geometry::SO3;

Result<Eigen::Vector3d> Triple(const YAML::Node& section, const char* key, const std::string& where) {
  const YAML::Node v = section[key];
  if (!v || !v.IsSequence() || v.size() != 3)
    return Error{where + "." + key + ": expected three numbers [a, b, c]"};
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    try {
      out[i] = v[i].as<double>();
    } catch (const YAML::Exception&) {
      return Error{where + "." + key + ": element " + std::to_string(i + 1) + " is not a number"};
    }
    if (!std::isfinite(out[i])) return Error{where + "." + key + ": not finite"};
  }
  return out;
}

// The sensor's pose in the reference frame: T, then roll/pitch/yaw about the reference axes,
// then the sensor's own axis convention.
Result<SE3> SensorPose(const YAML::Node& root, const char* section, const std::string& file,
                       const Eigen::Matrix3d& axes) {
  const std::string where = file + ": " + section;
  const YAML::Node s = root[section];
  if (!s || !s.IsMap()) return Error{where + ": missing section"};
  auto T = Triple(s, "T", where);
  if (!T.ok()) return T.error();
  auto R = Triple(s, "R", where);
  if (!R.ok()) return R.error();
  const SO3 C = SO3::RotZ((*R)[2]) * SO3::RotY((*R)[1]) * SO3::RotX((*R)[0]);
  return SE3(SO3::FromMatrix(C.Matrix() * axes), *T);
}

}  // namespace

Result<boreas::Calibration> ReadRadiateCalibration(const std::filesystem::path& yaml) {
  const std::string file = yaml.string();
  std::error_code ec;
  if (!std::filesystem::exists(yaml, ec)) {
    return Error{file + ": missing; a RADIATE folder needs the SDK's config/default-calib.yaml "
                        "copied beside its sensor folders (the lidar-radar extrinsic)"};
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    return Error{file + ": cannot read: " + e.what()};
  }
  Eigen::Matrix3d lidar_axes, radar_axes;
  lidar_axes << 0, 1, 0, -1, 0, 0, 0, 0, 1;  // lidar x right, y forward
  radar_axes << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // radar y right, z down
  auto T_ref_lidar = SensorPose(root, "lidar_calib", file, lidar_axes);
  if (!T_ref_lidar.ok()) return T_ref_lidar.error();
  SE3 T_ref_radar(SO3::FromMatrix(radar_axes), Eigen::Vector3d::Zero());
  if (root["radar_calib"]) {
    auto r = SensorPose(root, "radar_calib", file, radar_axes);
    if (!r.ok()) return r.error();
    T_ref_radar = *r;
  }
  return boreas::CalibrationFromVehicle(*T_ref_lidar, T_ref_radar);
}

}  // namespace whiteout::radiate
