// Registration features of a bare cloud (a file, not a sensor sweep): the lidar
// preprocessing's voxel downsampling and PCA plane fits (LidarPreprocessor) with no range
// crop, no score threshold and no top-N cut, so every voxel whose neighbourhood is a
// surface keeps one point with its normal. Points are shifted by -origin first (float32
// storage keeps ~0.1 mm precision within a few km of it).
#pragma once

#include <Eigen/Core>
#include <span>

#include "core/base/result.h"
#include "core/cloud/point_cloud.h"

namespace whiteout::lidar {

struct CloudFeatureConfig {
  double voxel_size_m = 0.3;
  // PCA radius, as a multiple of the voxel (the preprocessing allows up to 4).
  double neighbour_radius_voxels = 3.0;
};

Result<cloud::PointCloud> CloudFeatures(std::span<const Eigen::Vector3d> points,
                                        const Eigen::Vector3d& origin,
                                        const CloudFeatureConfig& config = {});

}  // namespace whiteout::lidar
