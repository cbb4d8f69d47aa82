#include "sensors/model/sensor_model.h"

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "sensors/model/sensors_yaml.h"
#include "tests/support/test_dir.h"

namespace whiteout::sensors {
namespace {

using testing::Contains;

boreas::RadarScan FullRadarScan(const RadarModel& m) {
  boreas::RadarScan s;
  s.num_bins = m.num_bins;
  s.resolution_m = m.resolution_m;
  for (int a = 0; a < m.num_azimuths; ++a) {
    s.azimuth_times_us.push_back(1000000 + a * m.sweep_period_us / m.num_azimuths);
    // A sweep starting mid-turn wraps past zero once, as real ones do.
    s.encoder.push_back(static_cast<uint16_t>((a * 14 + 2800) % 5600));
    s.azimuths_rad.push_back(s.encoder.back() / 5600.0 * 2 * std::numbers::pi);
    s.valid.push_back(255);
  }
  s.stamp_us = s.azimuth_times_us[m.num_azimuths / 2 - 1];
  s.power.assign(size_t(m.num_azimuths) * m.num_bins, 7);
  return s;
}

// A 10 Hz sweep of `n` points in firing order (clockwise), t relative to mid-sweep.
boreas::LidarScan FullLidarScan(int n, int rings) {
  boreas::LidarScan s;
  s.stamp_us = 5000000;
  for (int i = 0; i < n; ++i) {
    const double frac = double(i) / n;
    const double az = 2.5 - 2 * std::numbers::pi * frac;  // clockwise from 2.5 rad
    boreas::LidarPoint p;
    p.x = float(10 * std::cos(az));
    p.y = float(10 * std::sin(az));
    p.laser_id = float(i % rings);
    p.t = float((frac - 0.5) * 0.1);
    s.points.push_back(p);
  }
  return s;
}

TEST_CASE("a whole Boreas radar sweep passes its model; missing rows, bad encoders do not") {
  const RadarModel m = BoreasRadarModelByDate(1628170000000000);  // 2021-08-05
  CHECK(m.resolution_m == 0.0596);
  CHECK(Contains(m.source, "by date"));
  boreas::RadarScan scan = FullRadarScan(m);
  CHECK(CheckRadarScan(scan, m, "f.png").ok());

  boreas::RadarScan missing = scan;  // 10 azimuth rows dropped
  missing.azimuth_times_us.resize(390);
  missing.encoder.resize(390);
  missing.azimuths_rad.resize(390);
  missing.valid.resize(390);
  missing.power.resize(390 * size_t(m.num_bins));
  auto r = CheckRadarScan(missing, m, "f.png");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "f.png"));
  CHECK(Contains(r.error().message, "390 azimuth rows"));

  boreas::RadarScan big = scan;
  big.encoder[17] = 5600;
  r = CheckRadarScan(big, m, "g.png");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "g.png: row 17: encoder value 5600 outside 0..5599"));

  boreas::RadarScan shuffled = scan;
  std::swap(shuffled.encoder[10], shuffled.encoder[300]);
  r = CheckRadarScan(shuffled, m, "h.png");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "do not turn once round"));

  boreas::RadarScan other = scan;  // RADIATE-sized rows read as Boreas
  other.num_bins = 576;
  other.power.resize(400 * 576);
  r = CheckRadarScan(other, m, "i.png");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "576 range bins"));
}

TEST_CASE("a lidar sweep truncated on a point boundary is an error naming the file") {
  const LidarModel m = AlphaPrimeLidarModel();
  boreas::LidarScan scan = FullLidarScan(20000, 128);
  CHECK(CheckLidarScan(scan, m, "a.bin").ok());
  boreas::LidarScan cut = scan;
  cut.points.resize(1000);
  auto r = CheckLidarScan(cut, m, "a.bin");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "a.bin"));
  CHECK(Contains(r.error().message, "cut short"));
  boreas::LidarScan bad_ring = scan;
  bad_ring.points[5].laser_id = 128;
  r = CheckLidarScan(bad_ring, m, "b.bin");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "laser id 128"));
  boreas::LidarScan two_turns = scan;
  for (auto& p : two_turns.points) p.t *= 2.5f;
  CHECK_FALSE(CheckLidarScan(two_turns, m, "c.bin").ok());
}

TEST_CASE("per-point time from azimuth recovers a clockwise sweep's times") {
  LidarModel m = SpinningLidarModel("HDL-32E", 32, 100000, 0.5);
  const boreas::LidarScan truth = FullLidarScan(3200, 32);
  boreas::LidarScan scan = truth;
  for (auto& p : scan.points) p.t = 0;
  AssignPointTimesFromAzimuth(m, &scan);
  for (size_t i = 0; i < scan.points.size(); ++i)
    REQUIRE(scan.points[i].t == doctest::Approx(truth.points[i].t).epsilon(0).scale(1).epsilon(1e-5));
  CHECK(CheckLidarScan(scan, m, "x.csv").ok());
  // Stamp at the end of the turn: every point is before it.
  m.stamp_fraction = 1.0;
  AssignPointTimesFromAzimuth(m, &scan);
  CHECK(scan.points.front().t == doctest::Approx(-0.1));
  CHECK(scan.points.back().t <= 0.0f);
  // A truncated file covers a small azimuth range, hence a short sweep.
  scan.points.resize(300);
  AssignPointTimesFromAzimuth(m, &scan);
  CHECK_FALSE(CheckLidarScan(scan, m, "x.csv").ok());
}

TEST_CASE("sensors.yaml round-trips and rejects bad or unknown keys with the file name") {
  const auto dir = testing::FreshTestDir("sensors_yaml");
  SensorModels models;
  models.radar = RadiateRadarModel();
  models.lidar = SpinningLidarModel("Velodyne HDL-32E", 32, 100000, 1.0);
  models.lidar->max_range_m = 120.0;
  models.lidar->max_intensity = 100.0;
  {
    std::ofstream(dir / kSensorsYaml) << SensorsYamlText(models);
  }
  auto back = ReadSensorsYamlIfPresent(dir);
  REQUIRE(back.ok());
  REQUIRE(back->radar);
  REQUIRE(back->lidar);
  CHECK(back->radar->resolution_m == models.radar->resolution_m);
  CHECK(back->radar->num_bins == 576);
  CHECK(back->radar->num_azimuths == 400);
  CHECK(back->radar->sweep_period_us == 250000);
  CHECK(back->lidar->num_rings == 32);
  CHECK(back->lidar->point_time == LidarPointTime::kFromAzimuth);
  CHECK(back->lidar->stamp_fraction == 1.0);
  CHECK(back->lidar->max_range_m == 120.0);
  CHECK(back->lidar->max_intensity == 100.0);
  CHECK(Contains(back->radar->source, "sensors.yaml"));

  auto write = [&](const std::string& text) {
    std::ofstream(dir / kSensorsYaml) << text;
    return ReadSensorsYaml(dir / kSensorsYaml);
  };
  auto typo = write("radar:\n  resolution_m: 0.05\n  azimuth: 400\n");
  REQUIRE_FALSE(typo.ok());
  CHECK(Contains(typo.error().message, "sensors.yaml: radar: unknown key \"azimuth\""));
  auto no_res = write("radar:\n  azimuths: 400\n");
  REQUIRE_FALSE(no_res.ok());
  CHECK(Contains(no_res.error().message, "radar.resolution_m is required"));
  CHECK_FALSE(write("radar:\n  resolution_m: -1\n").ok());
  CHECK_FALSE(write("radar:\n  resolution_m: abc\n").ok());
  CHECK_FALSE(write("lidar:\n  point_time: sometimes\n").ok());
  CHECK_FALSE(write("lidar:\n  max_range_m: 0\n").ok());
  CHECK_FALSE(write("lidar:\n  max_intensity: -1\n").ok());
  CHECK_FALSE(write("camera:\n  x: 1\n").ok());
  CHECK_FALSE(write("radar: [1, 2\n").ok());
  auto none = ReadSensorsYamlIfPresent(dir / "nowhere");
  REQUIRE(none.ok());
  CHECK_FALSE(none->radar);
}

}  // namespace
}  // namespace whiteout::sensors
