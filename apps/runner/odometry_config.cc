#include "apps/runner/odometry_config.h"

#include <string>

#include "apps/runner/config_binders.h"
#include "apps/runner/config_yaml.h"
#include "sensors/lidar/lidar_preprocess.h"
#include "sensors/radar/radar_detect.h"

namespace whiteout::runner {

OdometryConfig OdometryConfig::Lidar() { return OdometryConfig{}; }

OdometryConfig OdometryConfig::Radar() {
  OdometryConfig c;
  c.sensor = sensors::Sensor::kRadar;
  c.ct_icp = estimation::CtIcpConfig::Radar();
  // Pairing distance 5 m needs 5 m voxels for the search; map density stays at 1 m.
  c.map.voxel_size_m = 5.0;
  c.map.min_point_spacing_m = 1.0;
  c.map.max_points_per_voxel = 30;
  c.map.max_distance_m = 120.0;
  // Radar detections repeat in the sensor frame while standing still (and on walls parallel
  // to the road): adding every such scan fills the map with copies that hold the next
  // registrations at zero motion. Inserting at 0.5 m / 2 deg keyframes took a 1 km simulated
  // window with two long stops from 44 % to 22 % drift.
  c.map.min_insert_distance_m = 0.5;
  c.map.min_insert_rotation_deg = 2.0;
  return c;
}

std::string LossName(estimation::LossKind kind) {
  switch (kind) {
    case estimation::LossKind::kL2: return "l2";
    case estimation::LossKind::kHuber: return "huber";
    case estimation::LossKind::kCauchy: return "cauchy";
    case estimation::LossKind::kGemanMcClure: return "geman_mcclure";
    case estimation::LossKind::kTruncatedLeastSquares: return "truncated";
  }
  return "l2";
}

bool ParseLossName(const std::string& name, estimation::LossKind* kind) {
  for (auto k : {estimation::LossKind::kL2, estimation::LossKind::kHuber,
                 estimation::LossKind::kCauchy, estimation::LossKind::kGemanMcClure,
                 estimation::LossKind::kTruncatedLeastSquares}) {
    if (LossName(k) == name) {
      *kind = k;
      return true;
    }
  }
  return false;
}

Status ValidateOdometryConfig(const OdometryConfig& c) {
  if (c.map.voxel_size_m <= 0.0) return Error{"map.voxel_size_m must be positive"};
  if (c.map.max_points_per_voxel < 1) return Error{"map.max_points_per_voxel must be >= 1"};
  if (c.map.max_distance_m <= c.map.voxel_size_m)
    return Error{"map.max_distance_m must exceed map.voxel_size_m"};
  if (c.map.min_insert_distance_m < 0.0 || c.map.min_insert_rotation_deg < 0.0)
    return Error{"map.min_insert_distance_m and map.min_insert_rotation_deg must be >= 0"};
  if (c.ct_icp.max_iterations < 1) return Error{"ct_icp.max_iterations must be >= 1"};
  if (c.ct_icp.coarse_num_steps < 0 || c.ct_icp.coarse_stride < 1)
    return Error{"ct_icp.coarse_num_steps must be >= 0 and ct_icp.coarse_stride >= 1"};
  if (c.ct_icp.gates.max_pairing_dist_m > c.map.voxel_size_m + 1e-9)
    return Error{"ct_icp.max_pairing_dist_m (" + std::to_string(c.ct_icp.gates.max_pairing_dist_m) +
                 ") exceeds map.voxel_size_m (" + std::to_string(c.map.voxel_size_m) +
                 "): neighbours beyond one voxel are never searched"};
  for (int i = 0; i < 6; ++i)
    if (!(c.ct_icp.qc_diag[i] > 0.0)) return Error{"ct_icp.qc_diag entries must be positive"};
  // The sensor's preprocessing too, so a bad value is reported at load time with the file.
  const Status pre = c.sensor == sensors::Sensor::kLidar ? lidar::ValidateConfig(c.lidar)
                                                         : radar::ValidateConfig(c.radar);
  if (!pre.ok()) return pre.error();
  return Ok{};
}

namespace {
auto Binder = [](auto& v, auto& config) { BindFields(v, config); };
}  // namespace

Result<OdometryConfig> LoadOdometryConfig(sensors::Sensor sensor,
                                          const std::optional<std::filesystem::path>& yaml) {
  OdometryConfig c =
      sensor == sensors::Sensor::kLidar ? OdometryConfig::Lidar() : OdometryConfig::Radar();
  if (yaml) {
    auto doc = ConfigDocument::Load(*yaml);
    if (!doc.ok()) return doc.error();
    doc->Read("lidar_preprocess", c.lidar, Binder);
    doc->Read("radar_detect", c.radar, Binder);
    doc->Read("ct_icp", c.ct_icp, Binder);
    doc->Read("map", c.map, Binder);
    doc->Read("odometry", c, Binder);
    const Status s = doc->Finish();
    if (!s.ok()) return s.error();
  }
  const Status valid = ValidateOdometryConfig(c);
  if (!valid.ok())
    return Error{(yaml ? yaml->string() + ": " : std::string()) + valid.error().message};
  return c;
}

std::string OdometryConfigYaml(const OdometryConfig& c) {
  EffectiveConfig eff;
  if (c.sensor == sensors::Sensor::kLidar)
    eff.Add("lidar_preprocess", c.lidar, Binder);
  else
    eff.Add("radar_detect", c.radar, Binder);
  eff.Add("ct_icp", c.ct_icp, Binder);
  eff.Add("map", c.map, Binder);
  eff.Add("odometry", c, Binder);
  return eff.ToYaml();
}

}  // namespace whiteout::runner
