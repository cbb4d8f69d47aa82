// Acceptance on real data: BFAR at the paper's parameters (window and guard scaled to
// RADIATE's 0.173611 m bins, ranges in metres as they are) on ten consecutive fog scans.
// Real structure recurs from scan to scan; noise does not. The vehicle moves between
// frames, so recurrence is measured after the best 2D rigid shift of one scan onto the
// next, and compared with a control: the next scan rotated by 90 deg (same target count
// and range distribution, wrong geometry), best-aligned in the same way.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "sensors/radar/radar_detect.h"
#include "sensors/radiate/radiate_polar_scan.h"
#include "sensors/radiate/radiate_radar_folder.h"
#include "tests/support/shared_data.h"

namespace whiteout::radiate {
namespace {

double FractionWithNeighbour(const cloud::PointCloud& a, const cloud::PointCloud& b, double radius_m,
                             double rotate_b_rad = 0.0) {
  if (a.empty()) return 0.0;
  const float c = static_cast<float>(std::cos(rotate_b_rad)), s = static_cast<float>(std::sin(rotate_b_rad));
  int hits = 0;
  for (const auto& p : a.points) {
    for (const auto& q0 : b.points) {
      const float qx = c * q0.position.x() - s * q0.position.y();
      const float qy = s * q0.position.x() + c * q0.position.y();
      const float dx = p.position.x() - qx, dy = p.position.y() - qy;
      if (dx * dx + dy * dy <= radius_m * radius_m) {
        ++hits;
        break;
      }
    }
  }
  return double(hits) / a.size();
}


// Raster of "within radius_m of some target of `b`", for O(1) neighbour tests.
class NeighbourRaster {
 public:
  NeighbourRaster(const cloud::PointCloud& b, double radius_m, double rotate_rad = 0.0) : cells_(kSize * kSize, 0) {
    const int reach = static_cast<int>(std::ceil(radius_m / kCellM));
    const double c = std::cos(rotate_rad), s = std::sin(rotate_rad);
    for (const auto& q : b.points) {
      const double qx = c * q.position.x() - s * q.position.y(), qy = s * q.position.x() + c * q.position.y();
      const int cx = Index(qx), cy = Index(qy);
      for (int dx = -reach; dx <= reach; ++dx)
        for (int dy = -reach; dy <= reach; ++dy) {
          const int x = cx + dx, y = cy + dy;
          if (x < 0 || y < 0 || x >= kSize || y >= kSize) continue;
          const double ex = (x + 0.5) * kCellM - kHalfM - qx, ey = (y + 0.5) * kCellM - kHalfM - qy;
          if (ex * ex + ey * ey <= radius_m * radius_m) cells_[size_t(y) * kSize + x] = 1;
        }
    }
  }
  bool Near(double x, double y) const {
    const int ix = Index(x), iy = Index(y);
    return ix >= 0 && iy >= 0 && ix < kSize && iy < kSize && cells_[size_t(iy) * kSize + ix];
  }

 private:
  static constexpr double kCellM = 0.1, kHalfM = 100.0;
  static constexpr int kSize = 2000;
  static int Index(double v) { return static_cast<int>(std::floor((v + kHalfM) / kCellM)); }
  std::vector<uint8_t> cells_;
};

// Fraction of a's targets within the raster's radius of a b target, after the best 2D
// rigid shift of a (the vehicle moves between frames): grid search over +-4 m and +-3 deg.
struct Alignment { double fraction = 0, tx = 0, ty = 0, th_deg = 0; };
Alignment AlignedFraction(const cloud::PointCloud& a, const NeighbourRaster& b) {
  Alignment best;
  for (int it = -6; it <= 6; ++it) {
    const double th = it * 0.5 * M_PI / 180.0, c = std::cos(th), s = std::sin(th);
    for (int ix = -16; ix <= 16; ++ix)
      for (int iy = -16; iy <= 16; ++iy) {
        const double tx = ix * 0.25, ty = iy * 0.25;
        int hits = 0;
        for (const auto& p : a.points)
          hits += b.Near(c * p.position.x() - s * p.position.y() + tx, s * p.position.x() + c * p.position.y() + ty);
        const double f = double(hits) / std::max<size_t>(a.size(), 1);
        if (f > best.fraction) best = {f, tx, ty, it * 0.5};
      }
  }
  return best;
}

TEST_CASE("BFAR on the real RADIATE fog scans finds persistent structure") {
  auto folder = RadiateRadarFolder::Open(testing::SharedDataPath("radiate-fog"));
  REQUIRE(folder.ok());
  const radar::RadarDetectConfig config = radar::ScaledToResolution(radar::RadarDetectConfig{}, kRadiateResolutionM);
  CHECK(config.window_bins == 35);
  CHECK(config.guard_bins == 2);
  radar::RadarDetector detector(config);
  std::vector<cloud::PointCloud> clouds;
  double sum = 0, sum2 = 0;
  for (size_t i = 0; i < folder->size(); ++i) {
    auto scan = folder->Scan(i);
    REQUIRE(scan.ok());
    auto cloud = detector.Detect(*scan);
    REQUIRE(cloud.ok());
    for (const auto& p : cloud->points) {
      const double r = p.position.norm();
      REQUIRE(r >= 2.0);
      REQUIRE(r <= 80.0);
    }
    sum += cloud->size();
    sum2 += double(cloud->size()) * cloud->size();
    std::printf("RADIATE fog scan %zu: %zu targets\n", i, cloud->size());
    clouds.push_back(std::move(cloud).value());
  }
  const double mean = sum / clouds.size();
  const double cv = std::sqrt(std::max(sum2 / clouds.size() - mean * mean, 0.0)) / mean;
  std::printf("targets per scan: mean %.0f, coefficient of variation %.3f\n", mean, cv);
  // Measured: 2228..2473 targets (mean 2327), CV 0.032. The bound allows twice that; a
  // detector dominated by noise would still be stable, hence the recurrence test below.
  CHECK(mean > 1500);
  CHECK(mean < 3500);
  CHECK(cv < 0.065);

  double min_fraction = 1.0, max_control = 0.0, raw_sum = 0.0;
  for (size_t i = 0; i + 1 < clouds.size(); ++i) {
    const Alignment a = AlignedFraction(clouds[i], NeighbourRaster(clouds[i + 1], 1.0));
    const Alignment c = AlignedFraction(clouds[i], NeighbourRaster(clouds[i + 1], 1.0, M_PI / 2));
    const double raw = FractionWithNeighbour(clouds[i], clouds[i + 1], 1.0);
    std::printf("scan %zu -> %zu: within 1 m %.3f unaligned, %.3f aligned (shift %.2f, %.2f m, %.1f deg); "
                "control %.3f\n", i, i + 1, raw, a.fraction, a.tx, a.ty, a.th_deg, c.fraction);
    min_fraction = std::min(min_fraction, a.fraction);
    max_control = std::max(max_control, c.fraction);
    raw_sum += raw;
    CHECK(a.fraction > c.fraction + 0.25);
    // The best shift is the same forward motion in every pair (about 2.5 m a frame,
    // ~10 m/s): the recurring targets are the static scene, seen from a moving car.
    CHECK(a.tx < -1.5);
    CHECK(a.tx > -3.5);
    CHECK(std::abs(a.ty) <= 0.5);
  }
  std::printf("aligned fraction with a neighbour within 1 m: min %.3f; control max %.3f; unaligned mean %.3f\n",
              min_fraction, max_control, raw_sum / (clouds.size() - 1));
  // Measured: aligned 0.65..0.73 per pair, control <= 0.33 (see the report).
  CHECK(min_fraction > 0.6);
  CHECK(max_control < 0.4);
}

}  // namespace
}  // namespace whiteout::radiate
