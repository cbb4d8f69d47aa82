// The shape of a vehicle node without ROS: a Boreas folder is played in real time (each
// frame delivered at its own stamp, as a driver would publish it) into core/pipeline, one
// scan at a time, and each frame's latency is printed: from its arrival to the pose (and,
// with --map, the localization) being available.
//
//   bazel run -c opt //apps/examples:realtime_node -- --sequence DIR --sensor lidar
//       [--map MAP_DIR] [--speed 1.0] [--max-frames N] [--latency-csv FILE]
//
// In a ROS 2 node, OnScan would be the subscription callback and the printed line a
// published pose; everything between is this file's ~30 lines of library calls.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "apps/cli_args.h"
#include "apps/runner/feature_source.h"
#include "core/map/map_io.h"
#include "core/pipeline/odometry.h"
#include "core/pipeline/repeat.h"
#include "sensors/lidar/lidar_preprocess.h"
#include "sensors/radar/radar_detect.h"
#include "sensors/sequence/open_sequence.h"

namespace whiteout::apps {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// What a node holds: the preprocessing and either odometry alone or a repeat on a map.
class TeachRepeatNode {
 public:
  TeachRepeatNode(sensors::Sensor sensor, std::variant<pipeline::Odometry, pipeline::Repeat> p)
      : sensor_(sensor), pipeline_(std::move(p)) {}

  // One frame, as a callback would receive it. Returns the line to publish.
  Result<std::string> OnScan(const sensors::Sequence& seq, size_t index) {
    Result<cloud::PointCloud> features = Error{""};
    if (sensor_ == sensors::Sensor::kLidar) {
      auto scan = seq.Lidar(index);
      if (!scan.ok()) return scan.error();
      features = lidar_.Process(*scan);
    } else {
      auto scan = seq.Radar(index);
      if (!scan.ok()) return scan.error();
      features = radar_.Detect(*scan);
    }
    if (!features.ok()) return features.error();
    if (auto* odometry = std::get_if<pipeline::Odometry>(&pipeline_)) {
      auto out = odometry->Push(std::move(*features));
      if (!out.ok()) return out.error();
      const Eigen::Vector3d p = out->estimate.T_r0.Inverse().Translation();
      return fmt::format("odometry x {:.2f} y {:.2f} m{}", p.x(), p.y(),
                         out->estimate.registered ? "" : " (not registered)");
    }
    auto& repeat = std::get<pipeline::Repeat>(pipeline_);
    auto out = repeat.Push(std::move(*features));
    if (!out.ok()) return out.error();
    const pipeline::Localization& l = out->localization;
    if (!l.localized())
      return fmt::format("not localized: {} ({})", pipeline::LocalizationStatusName(l.status),
                         l.reason);
    const Eigen::Vector3d p = l.T_rm.T.Inverse().Translation();
    return fmt::format("localized to vertex {} at x {:.2f} y {:.2f} m", l.vertex, p.x(), p.y());
  }

 private:
  sensors::Sensor sensor_;
  lidar::LidarPreprocessor lidar_{lidar::LidarPreprocessConfig{}};
  radar::RadarDetector radar_{radar::RadarDetectConfig{}};
  std::variant<pipeline::Odometry, pipeline::Repeat> pipeline_;
};

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

int Run(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"sequence", true, true, "Boreas sequence folder to play"},
      {"sensor", true, true, "lidar | radar"},
      {"map", true, false, "map directory (whiteout teach): localize against it"},
      {"speed", true, false, "playback rate, 1 = real time, 0 = as fast as possible (default 1)"},
      {"max-frames", true, false, "stop after this many frames (default: all)"},
      {"latency-csv", true, false, "write index,stamp_us,latency_ms,processing_ms a frame"},
  };
  auto args = CliArgs::Parse(argc, argv, specs);
  if (!args.ok()) {
    fmt::print(stderr, "{}\n", args.error().message);
    return 2;
  }
  if (args->help_requested()) {
    fmt::print("{}", CliArgs::Usage("realtime_node", specs));
    return 0;
  }
  const std::string sensor_name = *args->Get("sensor");
  if (sensor_name != "lidar" && sensor_name != "radar") {
    fmt::print(stderr, "realtime_node: --sensor must be lidar or radar, not '{}'\n", sensor_name);
    return 2;
  }
  const auto sensor = sensor_name == "lidar" ? sensors::Sensor::kLidar : sensors::Sensor::kRadar;
  auto speed = args->GetDouble("speed", 1.0);
  auto max_frames = args->GetInt("max-frames", 0);
  if (!speed.ok() || !max_frames.ok() || *speed < 0.0 || *max_frames < 0) {
    fmt::print(stderr, "realtime_node: --speed and --max-frames must be numbers >= 0\n");
    return 2;
  }
  auto seq = sensors::OpenSequence(*args->Get("sequence"));
  if (!seq.ok()) {
    fmt::print(stderr, "realtime_node: {}\n", seq.error().message);
    return 1;
  }
  auto T_rs = runner::RobotFromSensor(**seq, sensor);
  if (!T_rs.ok()) {
    fmt::print(stderr, "realtime_node: {}\n", T_rs.error().message);
    return 1;
  }
  const pipeline::OdometryConfig odometry_config = sensor == sensors::Sensor::kLidar
                                                       ? pipeline::OdometryConfig::Lidar()
                                                       : pipeline::OdometryConfig::Radar();
  std::optional<TeachRepeatNode> node;
  if (auto map_dir = args->Get("map")) {
    auto graph = map::LoadMap(*map_dir);
    if (!graph.ok()) {
      fmt::print(stderr, "realtime_node: {}\n", graph.error().message);
      return 1;
    }
    const std::string map_sensor = graph->sensor() ? graph->sensor()->name : "unknown";
    auto localization = pipeline::LocalizationConfig::For(sensor_name, map_sensor);
    if (!localization.ok()) {
      fmt::print(stderr, "realtime_node: {}\n", localization.error().message);
      return 1;
    }
    auto repeat = pipeline::Repeat::Create(odometry_config, *localization, std::move(*graph),
                                           {sensor_name, *T_rs});
    if (!repeat.ok()) {
      fmt::print(stderr, "realtime_node: {}\n", repeat.error().message);
      return 1;
    }
    node.emplace(sensor, std::move(*repeat));
  } else {
    auto odometry = pipeline::Odometry::Create(odometry_config, *T_rs);
    if (!odometry.ok()) {
      fmt::print(stderr, "realtime_node: {}\n", odometry.error().message);
      return 1;
    }
    node.emplace(sensor, std::move(*odometry));
  }

  const auto stamps = (*seq)->FrameTimes(sensor);
  size_t n = stamps.size();
  if (*max_frames > 0) n = std::min<size_t>(n, static_cast<size_t>(*max_frames));
  std::vector<double> latency_ms, processing_ms;
  std::string csv = "index,stamp_us,latency_ms,processing_ms\n";
  const Clock::time_point start = Clock::now();
  for (size_t i = 0; i < n; ++i) {
    // The frame "arrives" at its stamp relative to the first, scaled by the playback rate.
    Clock::time_point arrival = Clock::now();
    if (*speed > 0.0) {
      arrival = start + std::chrono::microseconds(
                            static_cast<int64_t>((stamps[i] - stamps[0]) / *speed));
      std::this_thread::sleep_until(arrival);
    }
    const Clock::time_point begin = Clock::now();  // later than arrival when running behind
    auto line = node->OnScan(**seq, i);
    const Clock::time_point done = Clock::now();
    if (!line.ok()) {
      fmt::print(stderr, "realtime_node: frame {}: {}\n", i, line.error().message);
      return 1;
    }
    latency_ms.push_back(Ms(done - arrival));
    processing_ms.push_back(Ms(done - begin));
    csv += fmt::format("{},{},{:.3f},{:.3f}\n", i, stamps[i], latency_ms.back(),
                       processing_ms.back());
    fmt::print("{} {} latency {:.1f} ms: {}\n", i, stamps[i], latency_ms.back(), *line);
  }
  fmt::print("{} frames: latency median {:.1f} ms, p99 {:.1f} ms; processing median {:.1f} ms, "
             "p99 {:.1f} ms (read, preprocess, pipeline)\n",
             n, Percentile(latency_ms, 0.5), Percentile(latency_ms, 0.99),
             Percentile(processing_ms, 0.5), Percentile(processing_ms, 0.99));
  if (auto path = args->Get("latency-csv")) {
    std::ofstream out(*path);
    out << csv;
    if (!out) {
      fmt::print(stderr, "realtime_node: cannot write {}\n", *path);
      return 1;
    }
  }
  return 0;
}

}  // namespace
}  // namespace whiteout::apps

int main(int argc, char** argv) { return whiteout::apps::Run(argc, argv); }
