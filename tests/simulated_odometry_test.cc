#include <doctest/doctest.h>
#include <fmt/core.h>

#include "apps/runner/simulated_odometry.h"
#include "sim/sequence/simulated_sequence.h"
#include "tests/support/simulated_window.h"

namespace whiteout {
namespace {

using testing::SimulatedWindow;

TEST_CASE("lidar odometry on a simulated window of the real drive drifts little") {
  const auto seq = SimulatedWindow(600.0, 140.0, true, false);
  auto score = runner::ScoreOdometry(*seq, runner::OdometryRunConfig::Lidar());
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

TEST_CASE("lidar odometry starting at 13 m/s on the second drive") {
  // The first sweeps move 1.3 m apart, beyond the running map's 1 m reach, and the street
  // is lined with facades parallel to it: with 10,000 best-scored features (nearly all road
  // and facade) this window drifted 158 %; with the paper's 20,000 it measures 0.02 %.
  const auto seq = SimulatedWindow(1000.0, 150.0, true, false, "boreas-gt/boreas-2021-09-02-11-42");
  auto score = runner::ScoreOdometry(*seq, runner::OdometryRunConfig::Lidar());
  REQUIRE_MESSAGE(score.ok(), score.error().message);
  const auto& e = score->metric.error;
  fmt::print("lidar 09-02: {} frames, {:.3f} % {:.4f} deg/100m over {} segments\n",
             score->num_frames, e.t_err_percent, e.r_err_deg_per_100m(), e.num_segments);
  CHECK(score->num_failed == 0);
  CHECK(e.num_segments > 0);
  CHECK(e.t_err_percent < 0.5);
  CHECK(e.r_err_deg_per_100m() < 0.3);
}

TEST_CASE("radar odometry on a simulated window of the real drive drifts little") {
  const auto seq = SimulatedWindow(600.0, 140.0, false, true);
  auto score = runner::ScoreOdometry(*seq, runner::OdometryRunConfig::Radar());
  REQUIRE_MESSAGE(score.ok(), score.error().message);
  const auto& e = score->metric.error;
  fmt::print("radar: {} frames, {} failed, {:.3f} % {:.4f} deg/100m over {} segments\n",
             score->num_frames, score->num_failed, e.t_err_percent, e.r_err_deg_per_100m(),
             e.num_segments);
  CHECK(score->num_failed == 0);
  CHECK(e.num_segments > 0);
  // Measured 0.51 % / 0.32; the estimator before the bootstrap and convergence fixes
  // gave 6.3 % / 5.1 here.
  CHECK(e.t_err_percent < 1.0);
  CHECK(e.r_err_deg_per_100m() < 0.7);
}

TEST_CASE("radar odometry follows the real drive through a 34 s stop and the restart") {
  // 1290-1410 m: the vehicle brakes from 11 m/s, stands 34 s at a light and accelerates
  // to 19 m/s. A prior too stiff to follow the restart, or a map filled with standstill
  // copies, leaves the odometry behind (27-34 % here); a lateral velocity frozen by the
  // prior at its value from before the stop makes it creep sideways (3.1 % / 1.4).
  const auto seq = SimulatedWindow(1290.0, 120.0, false, true);
  auto score = runner::ScoreOdometry(*seq, runner::OdometryRunConfig::Radar());
  REQUIRE_MESSAGE(score.ok(), score.error().message);
  const auto& e = score->metric.error;
  fmt::print("radar through a stop: {} frames, {} failed, {:.3f} % {:.4f} deg/100m over {} "
             "segments\n",
             score->num_frames, score->num_failed, e.t_err_percent, e.r_err_deg_per_100m(),
             e.num_segments);
  CHECK(score->num_failed == 0);
  CHECK(score->num_frames > 150);  // the stop is in the window
  CHECK(e.num_segments > 0);
  CHECK(e.t_err_percent < 1.5);  // measured 0.51 %
  CHECK(e.r_err_deg_per_100m() < 1.0);  // measured 0.36
}

}  // namespace
}  // namespace whiteout
