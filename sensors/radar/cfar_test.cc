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

// The detector's definition, one cell at a time with the windows summed directly: the
// statistic over the training cells each side inside the profile (a side with none drops
// out), the test p > a Z + 255 b, runs collapsed to their centroids.
std::vector<RangePeak> ReferencePeaks(const std::vector<uint8_t>& p, const RadarDetectConfig& c, int first,
                                      int last) {
  const int n = int(p.size()), w = c.TrainingBinsPerSide(), g = std::max(c.guard_bins, 0);
  std::vector<RangePeak> peaks;
  double sum = 0;
  int count = 0, top = 0;
  auto close = [&] {
    if (count > 0) peaks.push_back(RangePeak{sum / count, float(top) / 255.0f});
    sum = 0;
    count = top = 0;
  };
  for (int j = std::max(first, 0); j <= std::min(last, n - 1); ++j) {
    int left = 0, right = 0, nl = 0, nr = 0;
    for (int k = j - g - w; k < j - g; ++k)
      if (k >= 0) left += p[k], ++nl;
    for (int k = j + g + 1; k < j + g + w + 1; ++k)
      if (k < n) right += p[k], ++nr;
    bool hit = false;
    if (nl + nr > 0) {
      float stat;
      if (nl == w && nr == w) {
        stat = c.statistic == CfarStatistic::kGreatestOf ? float(std::max(left, right)) * (1.0f / float(w))
                                                         : float(left + right) * (0.5f * (1.0f / float(w)));
      } else if (c.statistic == CfarStatistic::kGreatestOf) {
        stat = std::max(nl > 0 ? float(left) / nl : 0.0f, nr > 0 ? float(right) / nr : 0.0f);
      } else {
        stat = float(left + right) / float(nl + nr);
      }
      hit = float(p[j]) > float(c.a) * stat + float(c.b * 255.0);
    }
    if (hit) {
      sum += j;
      ++count;
      top = std::max(top, int(p[j]));
    } else {
      close();
    }
  }
  close();
  return peaks;
}

TEST_CASE("the detector finds exactly the reference's peaks, on profiles of every length and window") {
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> target(0, 255);
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + trial * 7 % 900;
    std::vector<uint8_t> p = NoiseProfile(n, 60, 12, rng);
    for (int k = 0; k < n / 20 + 1; ++k) p[rng() % n] = uint8_t(target(rng));  // targets, runs
    RadarDetectConfig c;
    c.statistic = trial % 2 ? CfarStatistic::kGreatestOf : CfarStatistic::kCellAveraging;
    c.guard_bins = trial % 4;
    c.window_bins = 2 * (1 + trial % 40) + 1;
    c.a = 1.0 + 0.01 * (trial % 13);
    c.b = 0.02 * (trial % 5);
    const int first = trial % 3 ? 0 : int(rng() % n), last = trial % 5 ? n - 1 : int(rng() % n);
    CAPTURE(trial);
    CAPTURE(n);
    const auto got = Detect(p, c, first, last);
    const auto want = ReferencePeaks(p, c, first, last);
    REQUIRE(got.size() == want.size());
    for (size_t k = 0; k < got.size(); ++k) {
      CHECK(got[k].bin == want[k].bin);
      CHECK(got[k].power == want[k].power);
    }
  }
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
