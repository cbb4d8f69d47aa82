// A repeat against a map it never meets must localize nothing and say why, frame by frame,
// for lidar-to-lidar, radar-to-radar and radar-to-lidar. The map: 40 m of a simulated
// window of the real 2021-08-05 drive from 250 m; the repeat: 40 m of the same drive from
// 4000 m, 2.2 km from every point of the map (its own streets). The repeat assumes it
// starts at the map's first vertex, so every scan is compared with a place it is not.
#include <doctest/doctest.h>
#include <fmt/core.h>

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "apps/runner/repeat_runner.h"
#include "apps/runner/teach_runner.h"
#include "core/pipeline/localizer.h"
#include "sim/sequence/simulated_sequence.h"
#include "tests/support/simulated_window.h"

namespace whiteout {
namespace {

using sensors::Sensor;

constexpr double kWindowM = 40.0;  // a map vertex every ~10 m; >= 15 radar frames at 8 m/s
// A lost lidar scan costs the repeat a search of seconds (8-12 s a frame on 2 loaded cores),
// so the lidar repeat drives the first 8 m of the far window: ~10 frames at 8 m/s.
constexpr double kLidarRepeatM = 8.0;

// The closest the two drives' lidar frames come to each other, horizontally.
double ClosestApproachM(const sensors::Sequence& a, const sensors::Sequence& b) {
  double best = 1e18;
  for (const auto& p : a.GroundTruth(Sensor::kLidar))
    for (const auto& q : b.GroundTruth(Sensor::kLidar))
      best = std::min(best, (p.T_enu_sensor.Translation() - q.T_enu_sensor.Translation())
                                .head<2>()
                                .norm());
  return best;
}

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The map's window, its lidar and radar maps, and the far repeat window, built once.
struct Drives {
  std::unique_ptr<sim::SimulatedSequence> teach, repeat, lidar_repeat;
  map::PoseGraph lidar_map, radar_map;
};

const Drives& Built() {
  static const Drives* drives = [] {
    auto* d = new Drives;
    const auto t0 = std::chrono::steady_clock::now();
    d->teach = testing::SimulatedWindow(250.0, kWindowM);
    d->repeat = testing::SimulatedWindow(4000.0, kWindowM);
    d->lidar_repeat = testing::SimulatedWindow(4000.0, kLidarRepeatM);
    const double apart_m = ClosestApproachM(*d->teach, *d->repeat);
    fmt::print("the repeat passes no closer than {:.0f} m to the map\n", apart_m);
    REQUIRE(apart_m > 2000.0);
    auto lidar = runner::RunTeach(*d->teach, runner::TeachRunConfig::Lidar());
    REQUIRE_MESSAGE(lidar.ok(), lidar.error().message);
    auto radar = runner::RunTeach(*d->teach, runner::TeachRunConfig::Radar());
    REQUIRE_MESSAGE(radar.ok(), radar.error().message);
    d->lidar_map = std::move(lidar->graph);
    d->radar_map = std::move(radar->graph);
    fmt::print("maps: lidar {} vertices, radar {} vertices ({:.0f} s)\n",
               d->lidar_map.num_vertices(), d->radar_map.num_vertices(), SecondsSince(t0));
    // The maps are real: a vertex every ~10 m.
    REQUIRE(d->lidar_map.num_vertices() >= 3);
    REQUIRE(d->radar_map.num_vertices() >= 3);
    return d;
  }();
  return *drives;
}

// Repeats the far drive against `map` with the `live` sensor; every frame must say why it
// is not localized.
void ExpectNothingLocalized(const char* name, const map::PoseGraph& map, Sensor live) {
  const Drives& d = Built();
  const sim::SimulatedSequence& repeat = live == Sensor::kLidar ? *d.lidar_repeat : *d.repeat;
  const auto t0 = std::chrono::steady_clock::now();
  auto config = runner::RepeatRunConfig::For(live, map.sensor()->name);
  REQUIRE_MESSAGE(config.ok(), config.error().message);
  auto r = runner::RunRepeat(repeat, map, *config);
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  std::map<std::string, std::pair<int, std::string>> statuses;  // count, first reason
  for (const auto& l : r->localizations) {
    auto& [n, reason] = statuses[pipeline::LocalizationStatusName(l.status)];
    if (n++ == 0) reason = l.reason;
  }
  fmt::print("{}: {} of {} frames localized ({:.0f} s)\n", name, r->num_localized, r->num_frames,
             SecondsSince(t0));
  for (const auto& [status, count] : statuses)
    fmt::print("  {}: {} (\"{}\")\n", status, count.first, count.second);
  // What a scan reported as localized here showed the acceptance tests.
  for (const auto& l : r->localizations)
    if (l.localized())
      fmt::print("  localized: matched {:.2f}, on structure {:.2f}, weakest sigma {:.3f} m, "
                 "prior chi2 {:.2f}\n",
                 l.matched_fraction, l.structure_matched_fraction, l.weakest_sigma_m, l.prior_chi2);

  REQUIRE(r->num_frames == repeat.FrameTimes(live).size());
  CHECK(r->num_frames >= (live == Sensor::kLidar ? 8u : 15u));
  CHECK(r->num_localized == 0);
  CHECK(r->estimates.empty());
  // Every frame has its status, and each says why it is not localized.
  REQUIRE(r->localizations.size() == r->num_frames);
  int unexplained = 0;
  for (const pipeline::Localization& l : r->localizations)
    unexplained += l.status == pipeline::LocalizationStatus::kLocalized || l.reason.empty();
  CHECK(unexplained == 0);
}

TEST_CASE("lidar-to-lidar: a repeat on a drive that never meets the map localizes nothing") {
  ExpectNothingLocalized("lidar-to-lidar", Built().lidar_map, Sensor::kLidar);
}

// Before a search result had to match 87 % of its points: 19 of 20 radar scans reported
// localized against the radar map, every one >= 2.2 km wrong (24 of 25 over 50 m).
TEST_CASE("radar-to-radar: a repeat on a drive that never meets the map localizes nothing") {
  ExpectNothingLocalized("radar-to-radar", Built().radar_map, Sensor::kRadar);
}

// Before a search result had to match 45 % of its points: 3 of 20 radar scans reported
// localized against the lidar map, >= 2.2 km wrong (9 of 25 over 50 m).
TEST_CASE("radar-to-lidar: a repeat on a drive that never meets the map localizes nothing") {
  ExpectNothingLocalized("radar-to-lidar", Built().lidar_map, Sensor::kRadar);
}

}  // namespace
}  // namespace whiteout
