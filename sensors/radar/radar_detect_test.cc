#include "sensors/radar/radar_detect.h"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace whiteout::radar {
namespace {

boreas::RadarScan QuietScan(int m, int n, std::mt19937& rng) {
  boreas::RadarScan scan;
  scan.stamp_us = 1'600'000'000'000'000;
  scan.num_bins = n;
  scan.resolution_m = 0.0596;
  scan.range_offset_m = -0.31;
  std::normal_distribution<double> noise(40, 4);
  for (int i = 0; i < m; ++i) {
    // 4 Hz sweep; the stamp is the time of azimuth m/2 - 1, as in Boreas.
    scan.azimuth_times_us.push_back(scan.stamp_us + (i - (m / 2 - 1)) * 250000 / m);
    scan.encoder.push_back(static_cast<uint16_t>(i * 5600 / m));
    scan.azimuths_rad.push_back(scan.encoder.back() / 5600.0 * 2.0 * std::numbers::pi);
    scan.valid.push_back(255);
  }
  scan.power.resize(size_t(m) * n);
  for (auto& v : scan.power) v = static_cast<uint8_t>(std::clamp(std::lround(noise(rng)), 0L, 255L));
  return scan;
}

int BinOf(const boreas::RadarScan& s, double range_m) {
  return static_cast<int>(std::lround((range_m - s.range_offset_m) / s.resolution_m));
}

TEST_CASE("targets land at their polar position, with their azimuth's time") {
  std::mt19937 rng(3);
  boreas::RadarScan scan = QuietScan(40, 3360, rng);
  struct Target { int azimuth; double range_m; };
  const Target targets[] = {{0, 10.0}, {7, 25.3}, {20, 47.9}, {39, 79.0}};
  for (const Target& t : targets) scan.power[size_t(t.azimuth) * scan.num_bins + BinOf(scan, t.range_m)] = 220;

  auto cloud = DetectRadarTargets(scan);
  REQUIRE(cloud.ok());
  CHECK(cloud->stamp_us == scan.stamp_us);
  REQUIRE(cloud->size() == 4);
  for (size_t k = 0; k < 4; ++k) {
    const auto& p = cloud->points[k];
    const Target& t = targets[k];
    const double az = scan.azimuths_rad[t.azimuth];
    CHECK(std::abs(p.position.x() - t.range_m * std::cos(az)) < 0.04);
    CHECK(std::abs(p.position.y() - t.range_m * std::sin(az)) < 0.04);
    CHECK(p.position.z() == 0.0f);
    CHECK(p.score == 1.0f);
    CHECK(p.intensity == doctest::Approx(220.0 / 255.0));
    CHECK(p.dt_s == doctest::Approx((scan.azimuth_times_us[t.azimuth] - scan.stamp_us) * 1e-6));
  }
  CHECK(cloud->points[0].dt_s < -0.11);  // the first azimuth is half a sweep early
}

TEST_CASE("detections outside [min_range_m, max_range_m] are dropped") {
  std::mt19937 rng(5);
  boreas::RadarScan scan = QuietScan(4, 3360, rng);
  for (double r : {1.2, 30.0, 85.0, 150.0}) scan.power[BinOf(scan, r)] = 220;
  auto cloud = DetectRadarTargets(scan);
  REQUIRE(cloud.ok());
  REQUIRE(cloud->size() == 1);
  CHECK(cloud->points[0].position.norm() == doctest::Approx(30.0).epsilon(0.002));

  RadarDetectConfig wide;
  wide.min_range_m = 1.0;
  wide.max_range_m = 190.0;
  auto all = DetectRadarTargets(scan, wide);
  REQUIRE(all.ok());
  CHECK(all->size() == 4);
}

TEST_CASE("invalid azimuths are skipped and the detector can be reused") {
  std::mt19937 rng(9);
  boreas::RadarScan scan = QuietScan(8, 1000, rng);
  scan.power[size_t(2) * 1000 + BinOf(scan, 20.0)] = 220;
  scan.power[size_t(5) * 1000 + BinOf(scan, 20.0)] = 220;
  scan.valid[5] = 0;
  RadarDetector detector;
  for (int rep = 0; rep < 3; ++rep) {
    auto cloud = detector.Detect(scan);
    REQUIRE(cloud.ok());
    CHECK(cloud->size() == 1);
  }
}

TEST_CASE("bad scans and configs are errors, not crashes") {
  std::mt19937 rng(1);
  boreas::RadarScan empty;
  auto r = DetectRadarTargets(empty);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("empty") != std::string::npos);

  boreas::RadarScan short_power = QuietScan(4, 100, rng);
  short_power.power.pop_back();
  auto r2 = DetectRadarTargets(short_power);
  REQUIRE_FALSE(r2.ok());
  CHECK(r2.error().message.find("power") != std::string::npos);

  boreas::RadarScan ok_scan = QuietScan(4, 100, rng);
  RadarDetectConfig bad;
  bad.max_range_m = 1.0;
  CHECK_FALSE(DetectRadarTargets(ok_scan, bad).ok());
  bad = RadarDetectConfig{};
  bad.window_bins = 1;
  CHECK_FALSE(DetectRadarTargets(ok_scan, bad).ok());
}

TEST_CASE("the detector applies the window in metres to each scan's own bins") {
  // RADIATE-sized bins: a target 4.3 m (25 bins) beyond a wide clutter plateau. The paper's
  // 101-bin window taken as bins would reach 17.5 m on these bins, into the plateau, and
  // raise the threshold over the target; in metres (35 bins) it does not.
  std::mt19937 rng(5);
  boreas::RadarScan scan = QuietScan(8, 576, rng);
  scan.resolution_m = 0.173611;
  scan.range_offset_m = 0.0;
  for (int a = 0; a < 8; ++a) {
    uint8_t* row = scan.power.data() + size_t(a) * 576;
    for (int b = 150; b < 216; ++b) row[b] = 200;  // clutter plateau 26..37.5 m
    row[240] = 150;                                  // target at 41.7 m
  }
  auto has_target = [](const cloud::PointCloud& c) {
    for (const auto& p : c.points)
      if (std::abs(p.position.norm() - 240 * 0.173611) < 0.5) return true;
    return false;
  };
  const auto scaled = DetectRadarTargets(scan);  // defaults: lengths of the paper in metres
  REQUIRE(scaled.ok());
  const auto explicit_scaled = DetectRadarTargets(scan, ScaledToResolution(RadarDetectConfig{}, 0.173611));
  REQUIRE(explicit_scaled.ok());
  CHECK(scaled->size() == explicit_scaled->size());  // scaling once, never twice
  CHECK(has_target(*scaled));
  RadarDetectConfig as_bins;
  as_bins.window_resolution_m = 0.0;
  const auto unscaled = DetectRadarTargets(scan, as_bins);
  REQUIRE(unscaled.ok());
  CHECK_FALSE(has_target(*unscaled));
  // On the Boreas bins the paper's values apply unchanged.
  CHECK(ScaledToResolution(RadarDetectConfig{}, kReferenceResolutionM).window_bins == 101);
  RadarDetectConfig bad;
  bad.window_resolution_m = -1;
  CHECK_FALSE(DetectRadarTargets(scan, bad).ok());
}

}  // namespace
}  // namespace whiteout::radar
