#include "sensors/lidar/internal/synthetic_sweep.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace whiteout::lidar::internal {
namespace {

struct Box { double lo[3], hi[3]; };
struct Pole { double x, y, radius, z_top; };

// Slab test; returns the entry distance or infinity.
double HitBox(const Box& b, const double o[3], const double d[3]) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < b.lo[a] || o[a] > b.hi[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0 > 1e-6 ? t0 : std::numeric_limits<double>::infinity();
}

double HitPole(const Pole& p, const double d[3], double ground_z) {
  // Ray from the origin against the vertical cylinder (x - px)^2 + (y - py)^2 = r^2.
  const double a = d[0] * d[0] + d[1] * d[1];
  if (a < 1e-12) return std::numeric_limits<double>::infinity();
  const double b = -2.0 * (d[0] * p.x + d[1] * p.y);
  const double c = p.x * p.x + p.y * p.y - p.radius * p.radius;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  if (t <= 0) return std::numeric_limits<double>::infinity();
  const double z = t * d[2];
  return (z >= ground_z && z <= p.z_top) ? t : std::numeric_limits<double>::infinity();
}

}  // namespace

boreas::LidarScan SyntheticStreetSweep(const SyntheticSweepOptions& opt, std::mt19937& rng) {
  const double ground_z = -opt.sensor_height_m;
  std::vector<Box> boxes = {
      {{-60, 12, ground_z}, {60, 12.5, 15}},    // building faces either side of the street
      {{-60, -12.5, ground_z}, {60, -12, 15}},
      {{60, -12.5, ground_z}, {60.5, 12.5, 15}},  // far ends (beyond the 60 m crop)
      {{-60.5, -12.5, ground_z}, {-60, 12.5, 15}},
      {{15, 4, ground_z}, {25, 11, 4}},           // a kiosk and a shelter
      {{-30, -11, ground_z}, {-22, -6, 3}},
  };
  std::uniform_real_distribution<double> ux(-55, 55), side(0, 1);
  for (int k = 0; k < 24; ++k) {  // parked cars, 4.5 x 1.9 x 1.5 m, along both kerbs
    const double x = ux(rng), y = side(rng) < 0.5 ? -9.5 : 7.5;
    boxes.push_back({{x, y, ground_z}, {x + 4.5, y + 1.9, ground_z + 1.5}});
  }
  std::vector<Pole> poles;
  for (int k = 0; k < 20; ++k) poles.push_back({ux(rng), k % 2 ? 10.8 : -10.8, 0.15, 5.0});

  // Elevations over 40 deg, densest near the horizon (as on the Alpha Prime).
  std::vector<double> elev_deg(opt.rings);
  const int lo = opt.rings / 4, mid = opt.rings / 2, hi = opt.rings - lo - mid;
  for (int k = 0; k < lo; ++k) elev_deg[k] = -25.0 + 20.0 * k / lo;
  for (int k = 0; k < mid; ++k) elev_deg[lo + k] = -5.0 + 8.0 * k / mid;
  for (int k = 0; k < hi; ++k) elev_deg[lo + mid + k] = 3.0 + 12.0 * k / std::max(hi - 1, 1);

  std::normal_distribution<double> noise(0.0, opt.range_noise_m);
  const int steps = static_cast<int>(std::lround(360.0 / opt.azimuth_step_deg));
  boreas::LidarScan scan;
  scan.stamp_us = 1'630'000'000'000'000;
  scan.points.reserve(size_t(steps) * opt.rings);
  const double o[3] = {0, 0, 0};
  for (int s = 0; s < steps; ++s) {
    const double az = s * opt.azimuth_step_deg * std::numbers::pi / 180.0;
    const float t = static_cast<float>((double(s) / steps - 0.5) * opt.sweep_period_s);
    for (int k = 0; k < opt.rings; ++k) {
      const double el = elev_deg[k] * std::numbers::pi / 180.0;
      const double d[3] = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
      double best = d[2] < 0 ? ground_z / d[2] : std::numeric_limits<double>::infinity();
      for (const Box& b : boxes) best = std::min(best, HitBox(b, o, d));
      for (const Pole& p : poles) best = std::min(best, HitPole(p, d, ground_z));
      if (!(best < 300.0)) continue;
      const double r = best + noise(rng);
      scan.points.push_back({static_cast<float>(r * d[0]), static_cast<float>(r * d[1]),
                             static_cast<float>(r * d[2]), 50.0f, static_cast<float>(k), t});
    }
  }
  return scan;
}

}  // namespace whiteout::lidar::internal
