#include "apps/runner/teach_runner.h"

#include <string>
#include <utility>

namespace whiteout::runner {

TeachRunConfig TeachRunConfig::Lidar() {
  return {OdometryRunConfig::Lidar(), pipeline::TeachConfig::Lidar()};
}

TeachRunConfig TeachRunConfig::Radar() {
  return {OdometryRunConfig::Radar(), pipeline::TeachConfig::Radar()};
}

Result<TeachResult> RunTeach(const sensors::Sequence& seq, const TeachRunConfig& config,
                             const ProgressCallback& progress) {
  const sensors::Sensor sensor = config.odometry.sensor;
  auto end = FrameRangeEnd(seq, sensor, 0, 0);
  if (!end.ok()) return end.error();
  auto T_rs = RobotFromSensor(seq, sensor);
  if (!T_rs.ok()) return T_rs.error();
  auto teach = pipeline::Teach::Create(config.odometry.odometry, config.teach,
                                       {SensorName(sensor), *T_rs});
  if (!teach.ok()) return Error{seq.Name() + ": " + teach.error().message};
  FeatureSource features(seq, config.odometry);
  TeachResult out;
  for (size_t i = 0; i < *end; ++i) {
    auto scan = features.Frame(i);
    if (!scan.ok()) return scan.error();
    auto frame = teach->Push(std::move(*scan));
    if (!frame.ok())
      return Error{seq.Name() + " " + SensorName(sensor) + " frame " + std::to_string(i) + ": " +
                   frame.error().message};
    out.odometry.frames.push_back(frame->odometry);
    if (progress) progress({i + 1, *end});
  }
  if (Status registered = teach->CheckRegistered(); !registered.ok())
    return Error{seq.Name() + ": " + registered.error().message + "; no map"};
  out.graph = teach->Snapshot();
  out.graph.SetRunInfo(map::kTeachRun, {RunName(seq), *out.graph.sensor()});
  Summarize(teach->odometry(), features, &out.odometry);
  return out;
}

}  // namespace whiteout::runner
