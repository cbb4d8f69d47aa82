#include "sensors/lidar/cloud_features.h"

#include <climits>
#include <cmath>

#include "sensors/lidar/lidar_preprocess.h"

namespace whiteout::lidar {

Result<cloud::PointCloud> CloudFeatures(std::span<const Eigen::Vector3d> points,
                                        const Eigen::Vector3d& origin,
                                        const CloudFeatureConfig& config) {
  if (!(config.voxel_size_m > 0.0)) return Error{"cloud features: the voxel size must be > 0"};
  boreas::LidarScan scan;
  scan.points.resize(points.size());
  double max_r2 = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p = points[i] - origin;
    max_r2 = std::max(max_r2, p.squaredNorm());
    auto& q = scan.points[i];
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    q.z = static_cast<float>(p.z());
  }
  LidarPreprocessConfig c;
  c.max_range_m = std::sqrt(max_r2) + 1.0;  // keep everything
  c.voxel_size_m = config.voxel_size_m;
  c.neighbour_radius_m = config.neighbour_radius_voxels * config.voxel_size_m;
  c.min_score = 0.0;
  c.max_points = INT_MAX;
  return PreprocessLidar(scan, c);
}

}  // namespace whiteout::lidar
