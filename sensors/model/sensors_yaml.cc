#include "sensors/model/sensors_yaml.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <system_error>

namespace whiteout::sensors {

namespace {

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// Reads one section's scalars; remembers which keys were used to reject the rest.
class Section {
 public:
  Section(const YAML::Node& node, std::string where) : node_(node), where_(std::move(where)) {}

  template <typename T>
  Status Get(const char* key, T* out) {
    used_.insert(key);
    const YAML::Node v = node_[key];
    if (!v) return Ok{};
    try {
      *out = v.as<T>();
    } catch (const YAML::Exception&) {
      return Error{where_ + "." + key + ": bad value \"" + (v.IsScalar() ? v.Scalar() : "?") +
                   "\""};
    }
    return Ok{};
  }
  bool Has(const char* key) const { return bool(node_[key]); }

  Status NoOtherKeys() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (!used_.count(key)) return Error{where_ + ": unknown key \"" + key + "\""};
    }
    return Ok{};
  }
  const std::string& where() const { return where_; }

 private:
  YAML::Node node_;
  std::string where_;
  std::set<std::string> used_;
};

Result<RadarModel> ParseRadar(const YAML::Node& node, const std::string& file) {
  if (!node.IsMap()) return Error{file + ": radar: expected a mapping"};
  Section s(node, file + ": radar");
  if (!s.Has("resolution_m")) return Error{file + ": radar.resolution_m is required"};
  RadarModel m;
  m.name = "radar";
  m.source = file;
  double hz = 4.0;
  for (Status st : {s.Get("name", &m.name), s.Get("resolution_m", &m.resolution_m),
                    s.Get("range_offset_m", &m.range_offset_m), s.Get("azimuths", &m.num_azimuths),
                    s.Get("range_bins", &m.num_bins), s.Get("encoder_ticks", &m.encoder_ticks),
                    s.Get("sweep_hz", &hz), s.NoOtherKeys()})
    if (!st.ok()) return st.error();
  if (!(hz > 0.0) || !std::isfinite(hz)) return Error{file + ": radar.sweep_hz must be positive"};
  m.sweep_period_us = std::llround(1e6 / hz);
  if (Status v = ValidateRadarModel(m, file); !v.ok()) return v.error();
  return m;
}

Result<LidarModel> ParseLidar(const YAML::Node& node, const std::string& file) {
  if (!node.IsMap()) return Error{file + ": lidar: expected a mapping"};
  Section s(node, file + ": lidar");
  LidarModel m;
  m.name = "lidar";
  m.source = file;
  double hz = 10.0;
  std::string point_time = "stored";
  for (Status st : {s.Get("name", &m.name), s.Get("rings", &m.num_rings), s.Get("rotation_hz", &hz),
                    s.Get("point_time", &point_time), s.Get("stamp_fraction", &m.stamp_fraction),
                    s.Get("clockwise", &m.clockwise),
                    s.Get("min_sweep_fraction", &m.min_sweep_fraction),
                    s.Get("max_range_m", &m.max_range_m), s.Get("max_intensity", &m.max_intensity),
                    s.NoOtherKeys()})
    if (!st.ok()) return st.error();
  if (!(hz > 0.0) || !std::isfinite(hz)) return Error{file + ": lidar.rotation_hz must be positive"};
  m.rotation_period_us = std::llround(1e6 / hz);
  if (point_time == "stored") {
    m.point_time = LidarPointTime::kStored;
  } else if (point_time == "from_azimuth") {
    m.point_time = LidarPointTime::kFromAzimuth;
  } else {
    return Error{file + ": lidar.point_time must be \"stored\" or \"from_azimuth\", got \"" +
                 point_time + "\""};
  }
  if (Status v = ValidateLidarModel(m, file); !v.ok()) return v.error();
  return m;
}

}  // namespace

Result<SensorModels> ReadSensorsYaml(const std::filesystem::path& path) {
  const std::string file = path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    return Error{file + ": cannot read sensor description: " + e.what()};
  }
  if (!root.IsMap()) return Error{file + ": expected sections radar: and/or lidar:"};
  SensorModels out;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key == "radar") {
      auto r = ParseRadar(kv.second, file);
      if (!r.ok()) return r.error();
      out.radar = *r;
    } else if (key == "lidar") {
      auto l = ParseLidar(kv.second, file);
      if (!l.ok()) return l.error();
      out.lidar = *l;
    } else {
      return Error{file + ": unknown section \"" + key + "\" (expected radar or lidar)"};
    }
  }
  return out;
}

Result<SensorModels> ReadSensorsYamlIfPresent(const std::filesystem::path& dir) {
  std::error_code ec;
  const std::filesystem::path path = dir / kSensorsYaml;
  if (!std::filesystem::exists(path, ec)) return SensorModels{};
  return ReadSensorsYaml(path);
}

std::string SensorsYamlText(const SensorModels& models) {
  std::ostringstream o;
  if (models.radar) {
    const RadarModel& r = *models.radar;
    o << "radar:\n  name: \"" << r.name << "\"\n  resolution_m: " << Num(r.resolution_m)
      << "\n  range_offset_m: " << Num(r.range_offset_m) << "\n  azimuths: " << r.num_azimuths
      << "\n  range_bins: " << r.num_bins << "\n  encoder_ticks: " << r.encoder_ticks
      << "\n  sweep_hz: " << Num(1e6 / r.sweep_period_us) << "\n";
  }
  if (models.lidar) {
    const LidarModel& l = *models.lidar;
    o << "lidar:\n  name: \"" << l.name << "\"\n  rings: " << l.num_rings
      << "\n  rotation_hz: " << Num(1e6 / l.rotation_period_us) << "\n  point_time: "
      << (l.point_time == LidarPointTime::kStored ? "stored" : "from_azimuth")
      << "\n  stamp_fraction: " << Num(l.stamp_fraction)
      << "\n  clockwise: " << (l.clockwise ? "true" : "false")
      << "\n  min_sweep_fraction: " << Num(l.min_sweep_fraction)
      << "\n  max_range_m: " << Num(l.max_range_m) << "\n  max_intensity: " << Num(l.max_intensity)
      << "\n";
  }
  return o.str();
}

}  // namespace whiteout::sensors
