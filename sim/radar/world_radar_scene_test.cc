#include "sim/radar/world_radar_scene.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "sim/radar/radar_simulator.h"
#include "sim/world/sweep_scene.h"
#include "sim/world/traffic.h"

namespace whiteout::sim {
namespace {

using geometry::SE3;
using geometry::SO3;

TEST_CASE("radar Doppler of an oncoming car: its closing speed shifts it farther, by beta v") {
  // A straight open street along +x; the radar stands in the right lane at x = 100 (the
  // ego stopped), 2 m up, z down; cars come towards it in the left lane at ~14 m/s.
  WorldConfig wc;
  for (int i = 0; i <= 150; ++i) wc.centerline_enu.push_back(Eigen::Vector3d(2.0 * i, 0, 2.0));
  wc.origin_enu = Eigen::Vector3d::Zero();
  wc.populate = false;
  auto world = World::Build(wc);
  REQUIRE(world.ok());
  std::vector<EgoSample> ego = {{0.0, {100, 0, 2}}, {60.0, {100, 0, 2}}};
  TrafficConfig tc;
  tc.pedestrians_per_h = tc.cyclists_per_h = 0;
  auto traffic = Traffic::Generate(**world, tc, ego, 0.0, 60.0, 9);
  REQUIRE(traffic.ok());
  const Traffic& T = **traffic;
  // An oncoming car 25-45 m ahead at some sweep.
  const Agent* car = nullptr;
  double t_s = 0;
  for (double t = 1.0; t < 50 && !car; t += 0.25) {
    for (const Agent& a : T.agents()) {
      if (a.kind != AgentKind::kCar || a.follows_ego) continue;
      const double x = T.StateAt(a, t).position_local.x();
      if (x > 125 && x < 145) car = &a, t_s = t;
    }
  }
  REQUIRE(car != nullptr);
  const int64_t stamp = int64_t(std::llround(t_s * 1e6));
  RadarConfig c;
  c.num_bins = 1200;  // 71 m
  c.fan_min_elevation_deg = -3;
  c.fan_max_elevation_deg = 3;
  auto with_doppler = RadarSimulator::Create(c);
  c.doppler_beta_s = 0;
  auto without = RadarSimulator::Create(c);
  REQUIRE(with_doppler.ok());
  REQUIRE(without.ok());
  const SweepScene sweep(**world, &T, (stamp - 125000) * 1e-6, (stamp + 125000) * 1e-6,
                         Eigen::Vector3d(100, 0, 2), 80.0);
  const WorldRadarScene scene(sweep, 0);
  RadarMotionFn still = [](int64_t) { return RadarMotion{SE3(SO3::RotX(M_PI), {100, 0, 2.0}), {0, 0, 0}}; };

  // The car's bearing at the sweep's middle (radar y is scene -y) and its hit velocity.
  const AgentState st = T.StateAt(*car, t_s);
  const Eigen::Vector3d to_car = st.position_local + Eigen::Vector3d(0, 0, 0.7) - Eigen::Vector3d(100, 0, 2);
  std::array<RadarHit, 4> hits;
  const int n = scene.TraceAt(Eigen::Vector3f(100, 0, 2), to_car.normalized().cast<float>(), 80.f, stamp,
                              std::span<RadarHit>(hits.data(), hits.size()));
  REQUIRE(n >= 1);
  CHECK(hits[0].velocity.x() < -12.0f);  // towards the radar
  const double closing = -hits[0].velocity.cast<double>().dot(to_car.normalized());
  const double expected_shift_m = 0.049 * closing;

  const auto a = with_doppler->Simulate(scene, still, stamp, 5);
  const auto b = without->Simulate(scene, still, stamp, 5);
  // The azimuth of the car; its strongest return in each scan near its range.
  const double bearing = std::atan2(-to_car.y(), to_car.x());
  int az = int(std::lround((bearing < 0 ? bearing + 2 * M_PI : bearing) / (2 * M_PI) * 400)) % 400;
  const double R = to_car.head<2>().norm();
  auto peak = [&](const boreas::RadarScan& s) {
    const int lo = int((R - 4 - c.range_offset_m) / c.resolution_m), hi = int((R + 4 - c.range_offset_m) / c.resolution_m);
    const uint8_t* row = s.Row(az);
    return (int(std::max_element(row + lo, row + hi) - row)) * c.resolution_m + c.range_offset_m;
  };
  const double shift = peak(a) - peak(b);
  MESSAGE("oncoming car at " << R << " m closing at " << closing << " m/s: peak moved " << shift
                             << " m, beta v = " << expected_shift_m << " m");
  CHECK(closing > 12.0);
  CHECK(shift > 0);  // farther, as a static target approached by the sensor
  CHECK(shift == doctest::Approx(expected_shift_m).epsilon(0.25));
  // The static road around it does not move (the radar stands still).
  const double road_a = a.Row(az)[200], road_b = b.Row(az)[200];
  CHECK(std::abs(road_a - road_b) < 1e-9);
}

}  // namespace
}  // namespace whiteout::sim
