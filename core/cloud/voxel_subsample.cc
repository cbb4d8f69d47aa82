#include "core/cloud/voxel_subsample.h"

#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_set>

namespace whiteout::cloud {

std::vector<size_t> VoxelSubsample(const PointCloud& cloud, double voxel_m) {
  std::vector<size_t> kept;
  if (!(voxel_m > 0.0)) {
    kept.resize(cloud.size());
    std::iota(kept.begin(), kept.end(), size_t{0});
    return kept;
  }
  const double inv = 1.0 / voxel_m;
  // 21 bits a coordinate: +-1e6 voxels, far beyond any sensor's range at centimetre voxels.
  auto key = [inv](const Eigen::Vector3f& p) {
    auto axis = [inv](float x) {
      return static_cast<uint64_t>(static_cast<int64_t>(std::floor(x * inv)) + (int64_t{1} << 20)) &
             ((uint64_t{1} << 21) - 1);
    };
    return axis(p.x()) << 42 | axis(p.y()) << 21 | axis(p.z());
  };
  std::unordered_set<uint64_t> seen;
  seen.reserve(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i].position;
    if (!p.allFinite()) continue;
    if (seen.insert(key(p)).second) kept.push_back(i);
  }
  return kept;
}

}  // namespace whiteout::cloud
