#include "apps/runner/odometry_config.h"

#include <string>

#include "apps/runner/config_binders.h"
#include "apps/runner/config_yaml.h"
#include "sensors/lidar/lidar_preprocess.h"
#include "sensors/radar/radar_detect.h"

namespace whiteout::runner {

OdometryRunConfig OdometryRunConfig::Lidar() { return OdometryRunConfig{}; }

OdometryRunConfig OdometryRunConfig::Radar() {
  OdometryRunConfig c;
  c.sensor = sensors::Sensor::kRadar;
  c.odometry = pipeline::OdometryConfig::Radar();
  return c;
}

OdometryRunConfig OdometryRunConfig::For(sensors::Sensor sensor) {
  return sensor == sensors::Sensor::kLidar ? Lidar() : Radar();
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

Status ValidateOdometryRunConfig(const OdometryRunConfig& c) {
  if (Status odometry = pipeline::ValidateOdometryConfig(c.odometry); !odometry.ok())
    return odometry.error();
  // The sensor's preprocessing too, so a bad value is reported at load time with the file.
  const Status pre = c.sensor == sensors::Sensor::kLidar ? lidar::ValidateConfig(c.lidar)
                                                         : radar::ValidateConfig(c.radar);
  if (!pre.ok()) return pre.error();
  return Ok{};
}

namespace {
auto Binder = [](auto& v, auto& config) { BindFields(v, config); };
}  // namespace

void ReadOdometrySections(ConfigDocument& doc, OdometryRunConfig& c) {
  doc.Read("lidar_preprocess", c.lidar, Binder);
  doc.Read("radar_detect", c.radar, Binder);
  doc.Read("ct_icp", c.odometry.ct_icp, Binder);
  doc.Read("map", c.odometry.map, Binder);
  doc.Read("odometry", c.odometry, Binder);
}

Result<OdometryRunConfig> LoadOdometryConfig(sensors::Sensor sensor,
                                             const std::optional<std::filesystem::path>& yaml) {
  OdometryRunConfig c = OdometryRunConfig::For(sensor);
  if (yaml) {
    auto doc = ConfigDocument::Load(*yaml);
    if (!doc.ok()) return doc.error();
    ReadOdometrySections(*doc, c);
    const Status s = doc->Finish();
    if (!s.ok()) return s.error();
  }
  const Status valid = ValidateOdometryRunConfig(c);
  if (!valid.ok())
    return Error{(yaml ? yaml->string() + ": " : std::string()) + valid.error().message};
  return c;
}

void AddOdometrySections(EffectiveConfig& eff, const OdometryRunConfig& c) {
  if (c.sensor == sensors::Sensor::kLidar)
    eff.Add("lidar_preprocess", c.lidar, Binder);
  else
    eff.Add("radar_detect", c.radar, Binder);
  eff.Add("ct_icp", c.odometry.ct_icp, Binder);
  eff.Add("map", c.odometry.map, Binder);
  eff.Add("odometry", c.odometry, Binder);
}

std::string OdometryConfigYaml(const OdometryRunConfig& c) {
  EffectiveConfig eff;
  AddOdometrySections(eff, c);
  return eff.ToYaml();
}

}  // namespace whiteout::runner
