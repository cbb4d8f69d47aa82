#include "apps/runner/odometry_runner.h"

#include <algorithm>
#include <string>

namespace whiteout::runner {

using geometry::SE3;

Result<size_t> FrameRangeEnd(const sensors::Sequence& seq, sensors::Sensor sensor, size_t first,
                             size_t count) {
  const size_t n = seq.FrameTimes(sensor).size();
  if (first >= n)
    return Error{seq.Name() + ": no " + SensorName(sensor) + " frames from index " +
                 std::to_string(first)};
  return count == 0 ? n : std::min(n, first + count);
}

void Summarize(const pipeline::Odometry& odometry, const FeatureSource& features,
               OdometryRun* run) {
  run->num_failed = odometry.num_failed();
  run->T_rs = odometry.T_robot_sensor();
  run->seconds_preprocess = features.preprocess_seconds();
  run->seconds_icp = odometry.timings().icp_s;
  run->seconds_map = odometry.timings().map_s;
}

Result<OdometryRun> RunOdometry(const sensors::Sequence& seq, const OdometryRunConfig& config,
                                size_t first, size_t count, const ProgressCallback& progress) {
  auto end = FrameRangeEnd(seq, config.sensor, first, count);
  if (!end.ok()) return end.error();
  auto T_rs = RobotFromSensor(seq, config.sensor);
  if (!T_rs.ok()) return T_rs.error();
  auto odometry = pipeline::Odometry::Create(config.odometry, *T_rs);
  if (!odometry.ok()) return odometry.error();
  FeatureSource features(seq, config);
  OdometryRun run;
  for (size_t i = first; i < *end; ++i) {
    auto scan = features.Frame(i);
    if (!scan.ok()) return scan.error();
    auto out = odometry->Push(std::move(*scan));
    if (!out.ok())
      return Error{seq.Name() + " " + SensorName(config.sensor) + " frame " + std::to_string(i) +
                   ": " + out.error().message};
    run.frames.push_back(out->estimate);
    if (progress) progress({i - first + 1, *end - first});
  }
  Summarize(*odometry, features, &run);
  return run;
}

std::vector<eval::StampedPose> ToDevkitPoses(const OdometryRun& run, sensors::Sensor sensor) {
  // Lidar (SE3): T_applanix_0 = T_applanix_vehicle T_r0. Radar (SE2): T_radar_0 = T_sr T_r0.
  const SE3 T_v_r =
      sensor == sensors::Sensor::kLidar ? ApplanixFromVehicle() : run.T_rs.Inverse();
  std::vector<eval::StampedPose> out;
  out.reserve(run.frames.size());
  for (const auto& f : run.frames) out.push_back({f.stamp_us, T_v_r * f.T_r0});
  return out;
}

}  // namespace whiteout::runner
