// End-to-end odometry speed on simulated 128-beam sweeps and Navtech scans of a real
// route window: frames are rendered first (not timed), then the runner's own timers
// measure preprocessing + CT-ICP + map update per frame.
#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <ctime>
#include <string>

#include "apps/runner/cached_sequence.h"
#include "core/base/data_root.h"
#include "apps/runner/odometry_runner.h"
#include "sim/route/route.h"
#include "sim/sequence/simulated_sequence.h"

namespace {

using namespace whiteout;

int Run(const std::string& data_root) {
  auto route = sim::LoadBoreasRoute(data_root + "/boreas-gt/boreas-2021-08-05-13-34",
                                    data_root + "/boreas-calib", 1000.0, 120.0);
  if (!route.ok()) {
    fmt::print(stderr, "odometry_bench: {}\n", route.error().message);
    return 1;
  }
  auto seq = sim::SimulatedSequence::Create(std::move(*route), sim::SimulationOptions{});
  if (!seq.ok()) {
    fmt::print(stderr, "odometry_bench: {}\n", seq.error().message);
    return 1;
  }
  const runner::CachingSequence cached(**seq, true, true);
  fmt::print("odometry on a simulated 120 m window of boreas-2021-08-05-13-34 (1000 m in)\n");
  fmt::print("| sensor | frames | features a frame | preprocess ms | CT-ICP ms | map ms | "
             "frames/s | CT-ICP iterations a frame | CPU ms a frame |\n|---|---|---|---|---|---|---|---|---|\n");
  std::string bootstrap_lines;
  for (const bool lidar : {true, false}) {
    const auto sensor = lidar ? sensors::Sensor::kLidar : sensors::Sensor::kRadar;
    const size_t n = std::min<size_t>(lidar ? 100 : 60, cached.FrameTimes(sensor).size());
    for (size_t i = 0; i < n; ++i) {  // render once, outside the timed runs
      if (lidar ? !cached.Lidar(i).ok() : !cached.Radar(i).ok()) return 1;
    }
    const auto config = lidar ? runner::OdometryRunConfig::Lidar() : runner::OdometryRunConfig::Radar();
    double best = 1e9, best_cpu = 0.0;
    runner::OdometryRun kept;
    for (int repeat = 0; repeat < 3; ++repeat) {  // best of 3: the machine is shared
      const std::clock_t c0 = std::clock();
      auto run = runner::RunOdometry(cached, config, 0, n);
      const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      if (!run.ok()) {
        fmt::print(stderr, "odometry_bench: {}\n", run.error().message);
        return 1;
      }
      const double total = run->seconds_preprocess + run->seconds_icp + run->seconds_map;
      if (total < best) {
        best = total;
        best_cpu = cpu;
        kept = std::move(*run);
      }
    }
    // The second frame bootstraps the velocity (several registrations): its share of the
    // CT-ICP column is a start-up cost that a long drive amortizes away.
    double bootstrap_ms = 0.0;
    if (n > 2) {
      auto two = runner::RunOdometry(cached, config, 0, 2);
      if (two.ok()) bootstrap_ms = two->seconds_icp * 1e3;
    }
    size_t features = 0;
    size_t iterations = 0;
    for (const auto& f : kept.frames) {
      features += f.num_features;
      iterations += static_cast<size_t>(f.iterations);
    }
    const double per = 1e3 / static_cast<double>(n);
    // CPU time over all threads (includes fetching the cached frames): how much of the
    // two cores the stages leave idle, e.g. for overlapping one frame's preprocessing
    // with the previous frame's CT-ICP.
    fmt::print("| {} | {} | {} | {:.1f} | {:.1f} | {:.1f} | {:.1f} | {:.2f} | {:.1f} |\n",
               lidar ? "lidar" : "radar", n, features / n, kept.seconds_preprocess * per,
               kept.seconds_icp * per, kept.seconds_map * per, static_cast<double>(n) / best,
               static_cast<double>(iterations) / static_cast<double>(n > 1 ? n - 1 : 1),
               best_cpu * per);
    bootstrap_lines += fmt::format("{} bootstrap (second frame) CT-ICP: {:.1f} ms, {:.1f} ms of each frame's "
                                   "CT-ICP figure above\n",
                                   lidar ? "lidar" : "radar", bootstrap_ms, bootstrap_ms / static_cast<double>(n));
  }
  fmt::print("{}", bootstrap_lines);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return Run(whiteout::BenchDataRoot(argc, argv).string()); }
