#include "sensors/lidar/cloud_features.h"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

namespace whiteout::lidar {
namespace {

TEST_CASE("a bare cloud far from the origin: one point a voxel, normals of its surfaces") {
  // A floor and a wall 1 m apart in x, sampled every 5 cm, placed at UTM-like coordinates
  // (the origin shift keeps float32 precision).
  const Eigen::Vector3d offset(623104.0, 4849277.0, 150.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) {
      points.push_back(offset + Eigen::Vector3d(0.05 * i, 0.05 * j, 0.0));       // floor z = 0
      points.push_back(offset + Eigen::Vector3d(6.0, 0.05 * i, 0.2 + 0.05 * j));  // wall x = 6
    }
  const auto f = CloudFeatures(points, offset, {0.3, 3.0});
  REQUIRE(f.ok());
  // 5 m x 5 m at 0.3 m: about 17 x 17 voxels per surface.
  CHECK(f->size() > 400);
  CHECK(f->size() < 700);
  int floor = 0, wall = 0;
  for (const auto& p : f->points) {
    REQUIRE(std::abs(p.normal.norm() - 1.0f) < 1e-3f);
    if (std::abs(p.position.z()) < 1e-3f && std::abs(p.normal.z()) > 0.999f) ++floor;
    if (std::abs(p.position.x() - 6.0f) < 1e-3f && std::abs(p.normal.x()) > 0.999f) ++wall;
  }
  CHECK(floor + wall == static_cast<int>(f->size()));
  CHECK(floor > 200);
  CHECK(wall > 200);
  CHECK_FALSE(CloudFeatures(points, offset, {0.0, 3.0}).ok());
}

}  // namespace
}  // namespace whiteout::lidar
