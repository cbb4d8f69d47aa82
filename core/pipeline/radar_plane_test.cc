#include "core/pipeline/radar_plane.h"

#include <doctest/doctest.h>

#include <cmath>

namespace whiteout::pipeline {
namespace {

using geometry::SE3;

cloud::CloudPoint Point(Eigen::Vector3f p, Eigen::Vector3f n) {
  cloud::CloudPoint c;
  c.position = p;
  c.normal = n.normalized();
  return c;
}

TEST_CASE("radar-to-lidar keeps the lidar points near the radar plane, flattened into it") {
  // Radar 1.9 m above the robot origin, turned 30 deg about z.
  const SE3 T_robot_radar(geometry::SO3::RotZ(0.5236), Eigen::Vector3d(0.3, 0.0, 1.9));
  cloud::PointCloud submap;
  submap.points.push_back(Point({20.0f, 0.0f, 1.9f + 0.5f}, {-1, 0, 0}));   // 1.4 deg: kept
  submap.points.push_back(Point({20.0f, 0.0f, 1.9f + 2.0f}, {-1, 0, 0}));   // 5.7 deg: dropped
  submap.points.push_back(Point({10.0f, 5.0f, 1.9f - 0.2f}, {0, -1, 0.3f}));  // tilted wall: kept
  submap.points.push_back(Point({10.0f, -5.0f, 1.9f}, {0, 0.3f, 1}));       // ground-like: dropped
  submap.points.push_back(Point({0.3f, 0.0f, 1.9f}, {1, 0, 0}));            // at the radar: dropped
  const cloud::PointCloud flat = FlattenToRadarPlane(submap, T_robot_radar, 0.05, 0.5);
  REQUIRE(flat.points.size() == 2);
  for (const auto& p : flat.points) {
    const Eigen::Vector3d q = T_robot_radar.Inverse() * p.position.cast<double>();
    CHECK(std::abs(q.z()) < 1e-5);
    const Eigen::Vector3d n = T_robot_radar.Rotation().Inverse() * p.normal.cast<double>();
    CHECK(std::abs(n.z()) < 1e-6);
    CHECK(n.norm() == doctest::Approx(1.0).epsilon(1e-6));
  }
  // Horizontal positions are untouched.
  CHECK(flat.points[0].position.x() == doctest::Approx(20.0f));
  CHECK(flat.points[1].position.y() == doctest::Approx(5.0f));
}

}  // namespace
}  // namespace whiteout::pipeline
