// Realism check against real Navtech data: simulated RADIATE-configuration scans over a
// procedural street versus the ten real RADIATE fog scans (fog_6_0): distribution of
// 8-bit power values (percentiles, Kolmogorov-Smirnov distance) and BFAR target counts.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <vector>

#include "sensors/radar/radar_detect.h"
#include "sensors/radiate/radiate_radar_folder.h"
#include "sim/radar/radar_simulator.h"
#include "sim/radar/world_radar_scene.h"
#include "sim/route/route.h"
#include "sim/world/world.h"
#include "tests/support/shared_data.h"

namespace whiteout::sim {
namespace {

using Histogram = std::array<double, 256>;

void Add(Histogram* h, const boreas::RadarScan& s) {
  for (uint8_t v : s.power) (*h)[v] += 1;
}
Histogram Normalized(Histogram h) {
  double n = 0;
  for (double v : h) n += v;
  for (double& v : h) v /= n;
  return h;
}
int Percentile(const Histogram& h, double p) {
  double acc = 0;
  for (int v = 0; v < 256; ++v) {
    acc += h[v];
    if (acc >= p) return v;
  }
  return 255;
}
double KsDistance(const Histogram& a, const Histogram& b) {
  double ca = 0, cb = 0, d = 0;
  for (int v = 0; v < 256; ++v) {
    ca += a[v];
    cb += b[v];
    d = std::max(d, std::abs(ca - cb));
  }
  return d;
}

TEST_CASE("simulated RADIATE-configuration scans look like the real RADIATE scans") {
  // Real scans.
  Histogram real{};
  std::vector<size_t> real_targets;
  radar::RadarDetectConfig det = radar::ScaledToResolution({}, 0.173611);
  det.max_range_m = 95.0;
  auto folder = radiate::RadiateRadarFolder::Open(testing::SharedDataPath("radiate-fog"));
  REQUIRE_MESSAGE(folder.ok(), folder.error().message);
  REQUIRE(folder->size() == 10);
  for (size_t i = 0; i < folder->size(); ++i) {
    auto scan = folder->Scan(i);
    REQUIRE_MESSAGE(scan.ok(), scan.error().message);
    REQUIRE(scan->num_bins == 576);
    Add(&real, *scan);
    auto targets = radar::DetectRadarTargets(*scan, det);
    REQUIRE(targets.ok());
    real_targets.push_back(targets->size());
  }

  // Simulated: a street with buildings, trees, parked cars, poles (the World), urban speed.
  auto calib = LoadBoreasCalibration(testing::SharedDataPath("boreas-calib"));
  REQUIRE(calib.ok());
  SyntheticRouteConfig rc;
  rc.waypoints_en = {{0, 0}, {60, 0}, {120, 10}, {180, 10}};
  rc.cruise_speed_mps = 6;
  rc.calibration = *calib;
  auto route = MakeSyntheticRoute(rc);
  REQUIRE(route.ok());
  WorldConfig wc;
  wc.centerline_enu = route->centerline_enu;
  wc.origin_enu = route->centerline_enu.front();
  wc.seed = 11;
  auto world = World::Build(wc);
  REQUIRE_MESSAGE(world.ok(), world.error().message);
  WorldRadarScene scene(**world);
  auto sim = RadarSimulator::Create(RadarConfig::RadiateCts350x());
  REQUIRE(sim.ok());
  const geometry::SE3 T_lidar_radar = route->T_lidar_radar();
  const geometry::SE3 T_local_enu(geometry::SO3(), -wc.origin_enu);
  RadarMotionFn motion = [&](int64_t t) {
    const SensorState s = route->trajectory.StateAt(t, T_lidar_radar);
    return RadarMotion{T_local_enu * s.T_enu_sensor, s.velocity_enu};
  };
  Histogram simulated{};
  std::vector<size_t> sim_targets;
  const size_t n = route->radar_times_us.size();
  for (size_t k = 0; k < 10; ++k) {
    const auto scan = sim->Simulate(scene, motion, route->radar_times_us[(k + 1) * n / 12], 100 + k);
    Add(&simulated, scan);
    auto targets = radar::DetectRadarTargets(scan, det);
    REQUIRE(targets.ok());
    sim_targets.push_back(targets->size());
  }

  const Histogram r = Normalized(real), s = Normalized(simulated);
  const double ks = KsDistance(r, s);
  std::string report = "percentile  real  sim\n";
  for (double p : {0.05, 0.25, 0.5, 0.75, 0.9, 0.99, 0.999}) {
    report += "  p" + std::to_string(p * 100).substr(0, 4) + "      " +
              std::to_string(Percentile(r, p)) + "    " + std::to_string(Percentile(s, p)) + "\n";
  }
  double mr = 0, ms = 0;
  for (size_t v : real_targets) mr += v / 10.0;
  for (size_t v : sim_targets) ms += v / 10.0;
  report += "KS distance " + std::to_string(ks) + "; BFAR targets per scan real " +
            std::to_string(mr) + " sim " + std::to_string(ms);
  MESSAGE(report);
  // Measured (seed 11 street, 10 scans each): KS 0.088; p5/p25/p50 5/16/24 vs 3/14/23;
  // p99/p99.9 95/122 vs 96/126; BFAR 1.1k vs 2.5k targets a scan. The noise floor and
  // the strong-target tail match; the middle (p75-p90: 31-41 vs 35-54) and the BFAR count
  // are short because the procedural street is sparser than RADIATE's city centre (the
  // real scans' far range, where the scene thins out, has p75/p90 of 28/36).
  // Bounds leave room for the world's content to change, not for a broken signal chain:
  // a noise floor off by 3 dB moves p50 by 9 counts; a missing strong-target chain (SNR,
  // saturation) moves p99 by more than 20.
  CHECK(ks < 0.2);
  CHECK(std::abs(Percentile(s, 0.25) - Percentile(r, 0.25)) <= 4);
  CHECK(std::abs(Percentile(s, 0.5) - Percentile(r, 0.5)) <= 4);
  CHECK(std::abs(Percentile(s, 0.99) - Percentile(r, 0.99)) <= 20);
  CHECK(Percentile(s, 0.9) < Percentile(r, 0.9));  // the known gap: scene density
  CHECK(ms > 0.25 * mr);
  CHECK(ms < 1.5 * mr);
}

}  // namespace
}  // namespace whiteout::sim
