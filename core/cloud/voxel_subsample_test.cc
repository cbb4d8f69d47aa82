#include "core/cloud/voxel_subsample.h"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>

namespace whiteout::cloud {
namespace {

PointCloud Grid(float spacing_m, int n) {
  PointCloud c;
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y) {
      CloudPoint p;
      p.position = Eigen::Vector3f(x * spacing_m, y * spacing_m, 0.05f);
      c.points.push_back(p);
    }
  return c;
}

TEST_CASE("one point per voxel, the first in the cloud's order") {
  // 0.25 m spacing on 1 m voxels: 4 x 4 points a voxel, 10 x 10 points -> 3 x 3 voxels
  // (0-0.75, 1-1.75, 2-2.25).
  const PointCloud c = Grid(0.25f, 10);
  const std::vector<size_t> kept = VoxelSubsample(c, 1.0);
  REQUIRE(kept.size() == 9);
  CHECK(kept[0] == 0);  // (0, 0) is first in its voxel
  for (size_t k = 1; k < kept.size(); ++k) CHECK(kept[k] > kept[k - 1]);
  for (size_t a = 0; a < kept.size(); ++a)
    for (size_t b = a + 1; b < kept.size(); ++b) {
      const Eigen::Vector3f pa = c.points[kept[a]].position, pb = c.points[kept[b]].position;
      const bool same = std::floor(pa.x()) == std::floor(pb.x()) && std::floor(pa.y()) == std::floor(pb.y());
      CHECK_FALSE(same);
    }
}

TEST_CASE("negative coordinates fall in their own voxels") {
  PointCloud c;
  for (float x : {-0.6f, -0.4f, 0.4f, 0.6f}) {
    CloudPoint p;
    p.position = Eigen::Vector3f(x, 0, 0);
    c.points.push_back(p);
  }
  CHECK(VoxelSubsample(c, 0.5).size() == 4);  // [-1,-0.5) [-0.5,0) [0,0.5) [0.5,1)
  CHECK(VoxelSubsample(c, 1.0).size() == 2);
}

TEST_CASE("a voxel of zero keeps every point; non-finite points are dropped") {
  PointCloud c = Grid(0.25f, 3);
  CHECK(VoxelSubsample(c, 0.0).size() == 9);
  c.points[4].position.x() = std::numeric_limits<float>::quiet_NaN();
  const std::vector<size_t> kept = VoxelSubsample(c, 0.1);
  CHECK(kept.size() == 8);
  for (size_t i : kept) CHECK(i != 4);
}

}  // namespace
}  // namespace whiteout::cloud
