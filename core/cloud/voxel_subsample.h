// Spatial subsampling of a cloud: one point per cubic voxel, the first in the cloud's order,
// so the result is deterministic and keeps the scan's spread rather than its density.
#pragma once

#include <cstddef>
#include <vector>

#include "core/cloud/point_cloud.h"

namespace whiteout::cloud {

// Indices of the kept points, ascending. voxel_m <= 0 keeps every point.
std::vector<size_t> VoxelSubsample(const PointCloud& cloud, double voxel_m);

}  // namespace whiteout::cloud
