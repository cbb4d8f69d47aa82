// Lidar and radar odometry on a simulated window of the real drive with traffic: cars both
// ways (those in the drive's own lane queueing with it), pedestrians and cyclists, in the
// scans as on a real street. The paper's method must still run and keep a sane drift.
#include <doctest/doctest.h>
#include <fmt/core.h>

#include "apps/runner/simulated_odometry.h"
#include "sim/sequence/simulated_sequence.h"
#include "tests/support/simulated_window.h"

namespace whiteout {
namespace {

sim::SimulationOptions WithTraffic(bool lidar) {
  sim::SimulationOptions o;
  o.with_lidar = lidar;
  o.with_radar = !lidar;
  o.traffic = true;
  return o;
}

// Moving agents on the road within 60 m of the drive at the window's middle.
int AgentsNearby(const sim::SimulatedSequence& seq) {
  const auto* traffic = seq.traffic();
  REQUIRE(traffic != nullptr);
  const auto& times = seq.FrameTimes(seq.options().with_lidar ? sensors::Sensor::kLidar : sensors::Sensor::kRadar);
  const double t = times[times.size() / 2] * 1e-6;
  const double s_ego = traffic->EgoArcLength(t);
  int n = 0;
  for (const auto& a : traffic->agents())
    n += traffic->OnRoad(a, t) && std::abs(traffic->ArcLengthAt(a, t) - s_ego) < 60.0;
  return n;
}

// Odometry over a window with traffic: no frame fails, drift within the given bounds.
void CheckOdometryWithTraffic(bool with_lidar, const runner::OdometryRunConfig& config,
                              const char* name, double max_t_err_percent, double max_r_err) {
  const auto seq = testing::SimulatedWindow(600.0, 130.0, WithTraffic(with_lidar));
  const int nearby = AgentsNearby(*seq);
  auto score = runner::ScoreOdometry(*seq, config);
  REQUIRE_MESSAGE(score.ok(), score.error().message);
  const auto& e = score->metric.error;
  fmt::print("{} with traffic ({} agents within 60 m mid-window): {} frames, {} failed, {:.3f} % "
             "{:.4f} deg/100m over {} segments\n",
             name, nearby, score->num_frames, score->num_failed, e.t_err_percent,
             e.r_err_deg_per_100m(), e.num_segments);
  CHECK(nearby >= 2);
  CHECK(score->num_failed == 0);
  CHECK(e.num_segments > 0);
  CHECK(e.t_err_percent < max_t_err_percent);
  CHECK(e.r_err_deg_per_100m() < max_r_err);
}

TEST_CASE("lidar odometry with traffic on a simulated window of the real drive") {
  CheckOdometryWithTraffic(true, runner::OdometryRunConfig::Lidar(), "lidar", 2.0, 1.0);
}

TEST_CASE("radar odometry with traffic on a simulated window of the real drive") {
  CheckOdometryWithTraffic(false, runner::OdometryRunConfig::Radar(), "radar", 3.0, 1.5);
}

}  // namespace
}  // namespace whiteout
