// Radar odometry at a standstill (issue 11): the first 5 m of the real 2021-08-05 drive,
// simulated: the vehicle stands about 10 s, then pulls away (51 radar frames). The radar
// odometry's path length must match the truth's within 0.5 m (measured 3.98 m for 4.25). Before the standstill test
// it reported 6.19 m for the truth's 4.25 (the first registration's noise, 0.4 m/s
// forward, 0.24 m/s sideways and 0.03 rad/s, carried on by the prior through the stop).
#include <doctest/doctest.h>
#include <fmt/core.h>

#include <cmath>
#include <string>

#include "apps/runner/odometry_runner.h"
#include "apps/runner/teach_runner.h"
#include "sim/sequence/simulated_sequence.h"
#include "tests/support/simulated_window.h"

namespace whiteout {
namespace {


// Path length of the sequence's ground truth and of an odometry run, frame to frame.
double TruthPathLength(const sensors::Sequence& seq, sensors::Sensor sensor) {
  const auto gt = seq.GroundTruth(sensor);
  double s = 0.0;
  for (size_t i = 1; i < gt.size(); ++i)
    s += (gt[i].T_enu_sensor.Translation() - gt[i - 1].T_enu_sensor.Translation()).norm();
  return s;
}

double RunPathLength(const runner::OdometryRun& run) {
  double s = 0.0;
  for (size_t i = 1; i < run.frames.size(); ++i)
    s += (run.frames[i].T_r0.Inverse().Translation() -
          run.frames[i - 1].T_r0.Inverse().Translation())
             .norm();
  return s;
}

TEST_CASE("radar odometry at a standstill reports the distance actually travelled") {
  const double start_m = 0.0, length_m = 5.0;
  const auto seq = testing::SimulatedWindow(start_m, length_m, false, true);
  const double truth_m = TruthPathLength(*seq, sensors::Sensor::kRadar);
  auto run = runner::RunOdometry(*seq, runner::OdometryRunConfig::Radar());
  REQUIRE_MESSAGE(run.ok(), run.error().message);
  const double odom_m = RunPathLength(*run);
  std::string speeds;
  for (const auto& f : run->frames) speeds += fmt::format(" {:.2f}", f.twist.head<3>().norm());
  fmt::print("radar standstill {:.0f}+{:.0f} m: {} frames, {} failed, truth {:.3f} m, odometry "
             "{:.3f} m\nspeeds (m/s):{}\n",
             start_m, length_m, run->frames.size(), run->num_failed, truth_m, odom_m, speeds);
  CHECK(run->frames.size() > 40);  // the stop is in the window
  CHECK(run->num_failed == 0);
  CHECK(std::abs(odom_m - truth_m) < 0.5);
  // Where it ends, too (measured 3.73 m for 4.22: the pull-away is followed once the scans
  // show it, 0.5 m late).
  const auto gt = seq->GroundTruth(sensors::Sensor::kRadar);
  const double truth_net =
      (gt.back().T_enu_sensor.Translation() - gt.front().T_enu_sensor.Translation()).norm();
  const double odom_net = run->frames.back().T_r0.Inverse().Translation().norm();
  fmt::print("net displacement: truth {:.3f} m, odometry {:.3f} m\n", truth_net, odom_net);
  CHECK(std::abs(odom_net - truth_net) < 0.75);
}

// Issue 11: a radar map taught on a nearly stationary window claimed 7 vertices over 49 m.
// The map's extent must be the distance driven: one vertex (a vertex every 10 m or 30 deg,
// and the truth drives 4.25 m on a straight road).
TEST_CASE("a radar map taught through a standstill holds the distance actually driven") {
  const auto seq = testing::SimulatedWindow(0.0, 5.0, false, true);
  const double truth_m = TruthPathLength(*seq, sensors::Sensor::kRadar);
  auto taught = runner::RunTeach(*seq, runner::TeachRunConfig::Radar());
  REQUIRE_MESSAGE(taught.ok(), taught.error().message);
  const map::PoseGraph& g = taught->graph;
  double edges_m = 0.0;
  for (const auto& e : g.edges()) edges_m += e.T_to_from.Translation().norm();
  fmt::print("radar teach through the standstill: {} vertices, edges {:.3f} m, truth {:.3f} m\n",
             g.num_vertices(), edges_m, truth_m);
  CHECK(g.num_vertices() == 1);
  CHECK(edges_m < truth_m + 0.5);
}

}  // namespace
}  // namespace whiteout
