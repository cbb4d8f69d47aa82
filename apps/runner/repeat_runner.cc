#include "apps/runner/repeat_runner.h"

#include <string>
#include <utility>

namespace whiteout::runner {

Result<RepeatRunConfig> RepeatRunConfig::For(sensors::Sensor live, const std::string& map_sensor) {
  auto localization = pipeline::LocalizationConfig::For(SensorName(live), map_sensor);
  if (!localization.ok()) return localization.error();
  return RepeatRunConfig{OdometryRunConfig::For(live), *localization};
}

Result<RepeatResult> RunRepeat(const sensors::Sequence& seq, const map::PoseGraph& map,
                               const RepeatRunConfig& config, const ProgressCallback& progress) {
  const sensors::Sensor sensor = config.odometry.sensor;
  auto end = FrameRangeEnd(seq, sensor, 0, 0);
  if (!end.ok()) return end.error();
  auto T_rs = RobotFromSensor(seq, sensor);
  if (!T_rs.ok()) return T_rs.error();
  auto repeat = pipeline::Repeat::Create(config.odometry.odometry, config.localization, map,
                                         {SensorName(sensor), *T_rs});
  if (!repeat.ok()) return repeat.error();
  FeatureSource features(seq, config.odometry);
  RepeatResult out;
  for (size_t i = 0; i < *end; ++i) {
    auto scan = features.Frame(i);
    if (!scan.ok()) return scan.error();
    auto frame = repeat->Push(std::move(*scan));
    if (!frame.ok())
      return Error{seq.Name() + " " + SensorName(sensor) + " frame " + std::to_string(i) + ": " +
                   frame.error().message};
    out.odometry.frames.push_back(frame->odometry);
    const pipeline::Localization& loc = frame->localization;
    if (loc.localized()) {
      eval::LocalizationEstimate e;
      e.t_test_us = frame->odometry.stamp_us;
      e.t_ref_us = loc.vertex_stamp_us;
      e.T_s1_s2 = loc.T_s1_s2;
      out.estimates.push_back(e);
    }
    out.localizations.push_back(loc);
    if (progress) progress({i + 1, *end});
  }
  out.num_frames = *end;
  out.num_localized = repeat->num_localized();
  out.seconds_localization = repeat->localization_seconds();
  Summarize(repeat->odometry(), features, &out.odometry);
  return out;
}

}  // namespace whiteout::runner
