#include "sim/world/internal/route_frame.h"

#include <algorithm>
#include <cmath>

namespace whiteout::sim::internal {

Result<RouteFrame> RouteFrame::Build(const std::vector<Eigen::Vector3d>& centerline_local,
                                     double spacing_m, double sensor_height_m) {
  // Drop repeated points (the vehicle standing still) so arc length is strictly increasing.
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : centerline_local) {
    if (!p.allFinite()) return Error{"sim/world: route centerline has a non-finite point"};
    if (pts.empty() || (p.head<2>() - pts.back().head<2>()).norm() > 0.05) pts.push_back(p);
  }
  if (pts.size() < 2) {
    return Error{"sim/world: route centerline must span at least 2 distinct points"};
  }
  std::vector<double> cum(pts.size(), 0.0);
  for (size_t i = 1; i < pts.size(); ++i) {
    cum[i] = cum[i - 1] + (pts[i].head<2>() - pts[i - 1].head<2>()).norm();
  }
  const double total = cum.back();
  if (total < 1.0) return Error{"sim/world: route centerline is shorter than 1 m"};
  // The world's size (and memory) grows with the route; a Boreas drive is under 10 km,
  // so a longer centerline is a corrupt pose, not a route, and must not be built.
  constexpr double kMaxRouteLengthM = 100e3;
  if (!(total <= kMaxRouteLengthM)) {
    return Error{"sim/world: route centerline is " + std::to_string(total) +
                 " m long, more than the 100 km a simulated world is built for"};
  }

  RouteFrame f;
  f.spacing_m_ = spacing_m;
  const int n = std::max(2, static_cast<int>(std::ceil(total / spacing_m)) + 1);
  f.samples_.resize(static_cast<size_t>(n));
  size_t seg = 0;
  for (int i = 0; i < n; ++i) {
    const double s = std::min(total, i * total / (n - 1));
    while (seg + 2 < pts.size() && cum[seg + 1] < s) ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const double a = len > 0 ? std::clamp((s - cum[seg]) / len, 0.0, 1.0) : 0.0;
    const Eigen::Vector3d p = (1 - a) * pts[seg] + a * pts[seg + 1];
    auto& rs = f.samples_[static_cast<size_t>(i)];
    rs.p = p.head<2>();
    rs.ground_z = p.z() - sensor_height_m;
    rs.s = s;
  }
  // Smooth tangent over about +-6 m, so GPS-scale jitter does not twist the road.
  const int k = std::max(1, static_cast<int>(std::lround(6.0 / (total / (n - 1)))));
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - k), b = std::min(n - 1, i + k);
    Eigen::Vector2d d = f.samples_[static_cast<size_t>(b)].p - f.samples_[static_cast<size_t>(a)].p;
    if (d.norm() < 1e-6) d = Eigen::Vector2d(1, 0);
    auto& rs = f.samples_[static_cast<size_t>(i)];
    rs.t = d.normalized();
    rs.n = Eigen::Vector2d(-rs.t.y(), rs.t.x());
  }
  // Smooth the road height too (sensor altitude carries pitch/bounce noise).
  std::vector<double> z(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - k), b = std::min(n - 1, i + k);
    double sum = 0;
    for (int j = a; j <= b; ++j) sum += f.samples_[static_cast<size_t>(j)].ground_z;
    z[static_cast<size_t>(i)] = sum / (b - a + 1);
  }
  for (int i = 0; i < n; ++i) f.samples_[static_cast<size_t>(i)].ground_z = z[static_cast<size_t>(i)];

  for (int i = 0; i < n; ++i) {
    const auto& p = f.samples_[static_cast<size_t>(i)].p;
    f.grid_[f.Key(static_cast<int64_t>(std::floor(p.x() / f.cell_m_)),
                  static_cast<int64_t>(std::floor(p.y() / f.cell_m_)))]
        .push_back(i);
  }
  return f;
}

RouteSample RouteFrame::At(double s) const {
  const double step = samples_.size() > 1 ? samples_[1].s - samples_[0].s : 1.0;
  const double x = std::clamp(s / step, 0.0, static_cast<double>(samples_.size() - 1));
  const size_t i = std::min(samples_.size() - 2, static_cast<size_t>(x));
  const double a = x - static_cast<double>(i);
  const auto& s0 = samples_[i];
  const auto& s1 = samples_[i + 1];
  RouteSample r;
  r.p = (1 - a) * s0.p + a * s1.p;
  r.t = ((1 - a) * s0.t + a * s1.t).normalized();
  r.n = Eigen::Vector2d(-r.t.y(), r.t.x());
  r.ground_z = (1 - a) * s0.ground_z + a * s1.ground_z;
  r.s = s;
  return r;
}

Eigen::Vector3d RouteFrame::Point(double s, double u) const {
  const RouteSample r = At(s);
  const Eigen::Vector2d p = r.p + u * r.n;
  return Eigen::Vector3d(p.x(), p.y(), r.ground_z);
}

RouteFrame::Nearest RouteFrame::NearestSample(const Eigen::Vector2d& p, double max_m) const {
  Nearest best;
  double best_d2 = max_m * max_m;
  const int64_t cx = static_cast<int64_t>(std::floor(p.x() / cell_m_));
  const int64_t cy = static_cast<int64_t>(std::floor(p.y() / cell_m_));
  const int64_t r = static_cast<int64_t>(std::ceil(max_m / cell_m_));
  for (int64_t ix = cx - r; ix <= cx + r; ++ix) {
    for (int64_t iy = cy - r; iy <= cy + r; ++iy) {
      auto it = grid_.find(Key(ix, iy));
      if (it == grid_.end()) continue;
      for (int i : it->second) {
        const double d2 = (samples_[static_cast<size_t>(i)].p - p).squaredNorm();
        if (d2 <= best_d2) {
          best_d2 = d2;
          best.index = i;
        }
      }
    }
  }
  best.distance_m = std::sqrt(best_d2);
  return best;
}

double RouteFrame::DistanceToRoute(const Eigen::Vector2d& p, double max_m) const {
  const Nearest nn = NearestSample(p, max_m + spacing_m_);
  if (nn.index < 0) return max_m;
  double best = nn.distance_m;
  // Refine against the two polyline segments at the nearest sample.
  for (int j : {nn.index - 1, nn.index}) {
    if (j < 0 || j + 1 >= static_cast<int>(samples_.size())) continue;
    const Eigen::Vector2d a = samples_[static_cast<size_t>(j)].p;
    const Eigen::Vector2d b = samples_[static_cast<size_t>(j + 1)].p;
    const Eigen::Vector2d ab = b - a;
    const double l2 = ab.squaredNorm();
    const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).norm());
  }
  return std::min(best, max_m);
}

}  // namespace whiteout::sim::internal
