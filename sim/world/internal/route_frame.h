// The route resampled at a fixed arc-length step with a smooth tangent/normal frame,
// the road height under each sample, and a grid for nearest-sample queries.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/base/result.h"

namespace whiteout::sim::internal {

struct RouteSample {
  Eigen::Vector2d p;  // local x, y
  Eigen::Vector2d t;  // unit tangent
  Eigen::Vector2d n;  // unit left normal
  double ground_z;    // road surface height
  double s;           // arc length, metres
};

class RouteFrame {
 public:
  // centerline_local: sensor positions in the local frame; the road is sensor_height_m below.
  static Result<RouteFrame> Build(const std::vector<Eigen::Vector3d>& centerline_local,
                                  double spacing_m, double sensor_height_m);

  const std::vector<RouteSample>& samples() const { return samples_; }
  double length_m() const { return samples_.back().s; }
  double spacing_m() const { return spacing_m_; }

  // Interpolated frame at arc length s (clamped to the route).
  RouteSample At(double s) const;
  // Point at arc length s and lateral offset u (positive left), at road height.
  Eigen::Vector3d Point(double s, double u) const;

  struct Nearest {
    int index = -1;
    double distance_m = 0;
  };
  // Nearest sample within max_m (index -1 if none).
  Nearest NearestSample(const Eigen::Vector2d& p, double max_m) const;
  // Distance from p to the route polyline (through samples), or max_m if farther.
  double DistanceToRoute(const Eigen::Vector2d& p, double max_m) const;

 private:
  std::vector<RouteSample> samples_;
  double spacing_m_ = 2.0;
  double cell_m_ = 20.0;
  std::unordered_map<int64_t, std::vector<int>> grid_;
  int64_t Key(int64_t ix, int64_t iy) const { return (ix << 32) ^ (iy & 0xFFFFFFFF); }
};

}  // namespace whiteout::sim::internal
