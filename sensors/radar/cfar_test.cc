#include "sensors/radar/cfar.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace whiteout::radar {
namespace {

// Navtech power is log-compressed: the noise floor is close to Gaussian in these units.
std::vector<uint8_t> NoiseProfile(int n, double mean, double sigma, std::mt19937& rng) {
  std::normal_distribution<double> noise(mean, sigma);
  std::vector<uint8_t> p(n);
  for (auto& v : p) v = static_cast<uint8_t>(std::clamp(std::lround(noise(rng)), 0L, 255L));
  return p;
}

std::vector<RangePeak> Detect(const std::vector<uint8_t>& p, const RadarDetectConfig& c, int first = 0,
                              int last = -1) {
  std::vector<int32_t> prefix(p.size() + 1);
  std::vector<RangePeak> peaks;
  DetectProfilePeaks(p.data(), static_cast<int>(p.size()), first, last < 0 ? int(p.size()) - 1 : last, c,
                     prefix.data(), &peaks);
  return peaks;
}

TEST_CASE("a point target above the noise floor is detected at its bin") {
  std::mt19937 rng(7);
  auto p = NoiseProfile(3360, 40, 4, rng);
  p[1500] = 200;  // a bright return one bin wide
  const auto peaks = Detect(p, RadarDetectConfig{});
  REQUIRE(peaks.size() == 1);
  CHECK(peaks[0].bin == doctest::Approx(1500.0));
  CHECK(peaks[0].power == doctest::Approx(200.0 / 255.0));
}

TEST_CASE("a run of detections collapses to its centroid") {
  std::vector<uint8_t> p(800, 30);
  const uint8_t run[] = {120, 180, 220, 160, 130};  // bins 300..304, unequal powers
  for (int k = 0; k < 5; ++k) p[300 + k] = run[k];
  const auto peaks = Detect(p, RadarDetectConfig{});
  REQUIRE(peaks.size() == 1);
  CHECK(peaks[0].bin == doctest::Approx(302.0));
  CHECK(peaks[0].power == doctest::Approx(220.0 / 255.0));

  // Two runs separated by one quiet cell stay two targets.
  p[305] = 30;
  p[306] = 150;
  p[307] = 150;
  const auto two = Detect(p, RadarDetectConfig{});
  REQUIRE(two.size() == 2);
  CHECK(two[1].bin == doctest::Approx(306.5));
}

TEST_CASE("the noise floor alone gives few detections with the BFAR bound, many without") {
  std::mt19937 rng(11);
  int bfar = 0, plain_ca = 0;
  RadarDetectConfig no_bound;
  no_bound.statistic = CfarStatistic::kCellAveraging;
  no_bound.b = 0.0;
  for (int az = 0; az < 100; ++az) {
    const auto p = NoiseProfile(3360, 40, 4, rng);
    bfar += static_cast<int>(Detect(p, RadarDetectConfig{}).size());
    plain_ca += static_cast<int>(Detect(p, no_bound).size());
  }
  // 336,000 noise cells: the 23-count bound sits ~5.7 sigma above the floor.
  CHECK(bfar <= 3);
  // a = 1, b = 0 fires on about half the cells, i.e. hundreds of runs per azimuth.
  CHECK(plain_ca > 100 * 300);
}

TEST_CASE("GO-CFAR suppresses false alarms at a clutter edge where CA-CFAR fires") {
  // Quiet floor (20) then a clutter region (70), like the edge of a wall of rain or grass.
  std::vector<uint8_t> p(1000, 20);
  for (int j = 500; j < 1000; ++j) p[j] = 70;
  RadarDetectConfig ca;
  ca.statistic = CfarStatistic::kCellAveraging;
  RadarDetectConfig go;  // default: greatest-of
  const auto ca_peaks = Detect(p, ca);
  const auto go_peaks = Detect(p, go);
  // CA averages the quiet and cluttered windows: 45 + 23 < 70, so the first clutter
  // cells past the edge are declared targets (one run, just past bin 500).
  REQUIRE(ca_peaks.size() == 1);
  CHECK(ca_peaks[0].bin > 500.0);
  CHECK(ca_peaks[0].bin < 510.0);
  CHECK(go_peaks.empty());

  // A target in the quiet region close to the edge is still found by GO.
  p[480] = 200;
  const auto go_target = Detect(p, go);
  REQUIRE(go_target.size() == 1);
  CHECK(go_target[0].bin == doctest::Approx(480.0));
}

TEST_CASE("only cells in [first_bin, last_bin] are tested; windows clip at the profile ends") {
  std::vector<uint8_t> p(400, 30);
  p[3] = 200;    // near the start: the left window is empty, the right one decides
  p[100] = 200;
  p[396] = 200;  // near the end
  CHECK(Detect(p, RadarDetectConfig{}).size() == 3);
  const auto limited = Detect(p, RadarDetectConfig{}, 50, 300);
  REQUIRE(limited.size() == 1);
  CHECK(limited[0].bin == doctest::Approx(100.0));
  // A run cut by last_bin ends there.
  p[300] = p[301] = 200;
  const auto cut = Detect(p, RadarDetectConfig{}, 50, 300);
  REQUIRE(cut.size() == 2);
  CHECK(cut[1].bin == doctest::Approx(300.0));
}

TEST_CASE("window scaling keeps window and guard lengths in metres") {
  const RadarDetectConfig radiate = ScaledToResolution(RadarDetectConfig{}, 0.173611);
  // 50 bins x 0.0596 m = 2.98 m per side -> 17 bins of 0.173611 m; guard 0.298 m -> 2 bins.
  CHECK(radiate.TrainingBinsPerSide() == 17);
  CHECK(radiate.window_bins == 35);
  CHECK(radiate.guard_bins == 2);
  CHECK(radiate.min_range_m == 2.0);
  const RadarDetectConfig same = ScaledToResolution(RadarDetectConfig{}, kReferenceResolutionM);
  CHECK(same.window_bins == 101);
  CHECK(same.guard_bins == 5);
}

}  // namespace
}  // namespace whiteout::radar
