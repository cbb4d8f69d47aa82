#include "apps/runner/repeat_runner.h"

#include <Eigen/LU>
#include <string>
#include <utility>

namespace whiteout::runner {

Result<RepeatResult> RunRepeat(const sensors::Sequence& seq, const map::PoseGraph& map,
                               const RepeatRunConfig& config, const ProgressCallback& progress) {
  const sensors::Sensor sensor = config.odometry.sensor;
  auto end = FrameRangeEnd(seq, sensor, 0, 0);
  if (!end.ok()) return end.error();
  auto T_rs = RobotFromSensor(seq, sensor);
  if (!T_rs.ok()) return T_rs.error();
  auto repeat = pipeline::Repeat::Create(
      config.odometry.odometry, config.localization, map, {SensorName(sensor), *T_rs},
      config.add_run ? std::optional<pipeline::TeachConfig>(config.run) : std::nullopt);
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
      e.T_s1_s2 = loc.T_s1_s2.T;
      // The devkit's information matrix, where the covariance can be inverted.
      const geometry::Matrix6d info = loc.T_s1_s2.covariance.inverse();
      if (info.allFinite()) e.information = 0.5 * (info + info.transpose());
      out.estimates.push_back(e);
    }
    out.localizations.push_back(loc);
    if (progress) progress({i + 1, *end});
  }
  // The file carries information matrices for all estimates or for none.
  bool all_information = true;
  for (const auto& e : out.estimates) all_information = all_information && e.information;
  if (!all_information)
    for (auto& e : out.estimates) e.information.reset();
  out.num_frames = *end;
  out.num_localized = repeat->num_localized();
  out.seconds_localization = repeat->localization_seconds();
  std::vector<bool> localized;
  std::vector<int64_t> stamps_us;
  for (size_t i = 0; i < out.localizations.size(); ++i) {
    localized.push_back(out.localizations[i].localized());
    stamps_us.push_back(out.odometry.frames[i].stamp_us);
  }
  out.lost = FindLostStretches(localized, stamps_us);
  Summarize(repeat->odometry(), features, &out.odometry);
  if (config.add_run) {
    out.run_vertices = repeat->num_run_vertices();
    out.spatial_edges = repeat->num_spatial_edges();
    auto grown = repeat->GrownMap(RunName(seq));
    if (grown.ok())
      out.grown_map = std::move(*grown);
    else
      out.not_grown_reason = grown.error().message;
  }
  return out;
}

}  // namespace whiteout::runner
