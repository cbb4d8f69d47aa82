// core's own cloud type: what preprocessing hands the estimator, one scan at a time.
// Storage is float32; the estimator does its math in double.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace whiteout::cloud {

struct CloudPoint {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // metres, in the scan's sensor frame
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();    // unit normal; zero when unknown (radar)
  float score = 1.0f;      // planarity s = 1 - lmin/lmax (lidar); 1 for radar targets
  float intensity = 0.0f;  // lidar intensity or radar power in [0, 1]
  double dt_s = 0.0;       // time of this point minus the scan's stamp, seconds
};

// Upright structure (facades, poles, trunks): a unit normal within 30 deg of horizontal,
// |n_z| < sin 30 deg. Ground matches anywhere; these fix the horizontal pose, and are what a
// radar sees at its own height.
constexpr float kMaxUprightNormalZ = 0.5f;

struct PointCloud {
  int64_t stamp_us = 0;  // the scan's representative time (Boreas file timestamp)
  std::vector<CloudPoint> points;

  double StampSeconds() const { return static_cast<double>(stamp_us) * 1e-6; }
  size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
};

}  // namespace whiteout::cloud
