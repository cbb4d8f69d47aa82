#include <doctest/doctest.h>
#include <fmt/core.h>

#include "apps/runner/simulated_odometry.h"
#include "sim/route/route.h"
#include "sim/sequence/simulated_sequence.h"
#include "tests/support/shared_data.h"

namespace whiteout {
namespace {

using testing::SharedDataPath;

std::unique_ptr<sim::SimulatedSequence> ShortWindow(bool lidar, bool radar) {
  auto route = sim::LoadBoreasRoute(SharedDataPath("boreas-gt/boreas-2021-08-05-13-34"),
                                    SharedDataPath("boreas-calib"), 600.0, 140.0);
  REQUIRE_MESSAGE(route.ok(), route.error().message);
  sim::SimulationOptions options;
  options.with_lidar = lidar;
  options.with_radar = radar;
  auto seq = sim::SimulatedSequence::Create(std::move(*route), options);
  REQUIRE_MESSAGE(seq.ok(), seq.error().message);
  return std::move(*seq);
}

TEST_CASE("lidar odometry on a simulated window of the real drive drifts little") {
  const auto seq = ShortWindow(true, false);
  auto score = runner::ScoreOdometry(*seq, runner::OdometryConfig::Lidar());
  REQUIRE_MESSAGE(score.ok(), score.error().message);
  const auto& e = score->metric.error;
  fmt::print("lidar: {} frames, {} failed, {:.3f} % {:.4f} deg/100m over {} segments\n",
             score->num_frames, score->num_failed, e.t_err_percent, e.r_err_deg_per_100m(),
             e.num_segments);
  CHECK(score->num_failed == 0);
  CHECK(e.num_segments > 0);
  CHECK(e.t_err_percent < 1.0);
  CHECK(e.r_err_deg_per_100m() < 0.5);
}

TEST_CASE("radar odometry on a simulated window of the real drive drifts little") {
  const auto seq = ShortWindow(false, true);
  auto score = runner::ScoreOdometry(*seq, runner::OdometryConfig::Radar());
  REQUIRE_MESSAGE(score.ok(), score.error().message);
  const auto& e = score->metric.error;
  fmt::print("radar: {} frames, {} failed, {:.3f} % {:.4f} deg/100m over {} segments\n",
             score->num_frames, score->num_failed, e.t_err_percent, e.r_err_deg_per_100m(),
             e.num_segments);
  CHECK(score->num_failed == 0);
  CHECK(e.num_segments > 0);
  CHECK(e.t_err_percent < 4.0);
  CHECK(e.r_err_deg_per_100m() < 2.0);
}

}  // namespace
}  // namespace whiteout
