#include "core/map/submap.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <set>
#include <tuple>

namespace whiteout::map {
namespace {

using geometry::SE3;
using geometry::SO3;

cloud::PointCloud Scan(int64_t stamp_us, std::vector<Eigen::Vector3f> points) {
  cloud::PointCloud scan;
  scan.stamp_us = stamp_us;
  for (const Eigen::Vector3f& p : points) {
    cloud::CloudPoint q;
    q.position = p;
    q.normal = Eigen::Vector3f(0, 0, 1);
    q.score = 0.97f;
    q.intensity = 0.5f;
    q.dt_s = 0.01;
    scan.points.push_back(q);
  }
  return scan;
}

TEST_CASE("AddScanToSubmap transforms positions and normals and re-references dt") {
  cloud::PointCloud submap;
  submap.stamp_us = 1'000'000;
  const SE3 T_vertex_scan(SO3::RotZ(M_PI / 2), Eigen::Vector3d(1, 2, 3));
  AddScanToSubmap(Scan(1'100'000, {{1, 0, 0}}), T_vertex_scan, 0.0, &submap);
  REQUIRE(submap.size() == 1);
  const cloud::CloudPoint& p = submap.points[0];
  CHECK((p.position - Eigen::Vector3f(1, 3, 3)).norm() < 1e-6f);
  CHECK((p.normal - Eigen::Vector3f(0, 0, 1)).norm() < 1e-6f);
  CHECK(p.dt_s == doctest::Approx(0.11).epsilon(1e-6));
  CHECK(p.score == 0.97f);
  CHECK(p.intensity == 0.5f);
  // A rotated normal: x normal turned 90 deg about z becomes y.
  cloud::PointCloud scan = Scan(1'000'000, {{0, 0, 0}});
  scan.points[0].normal = Eigen::Vector3f(1, 0, 0);
  AddScanToSubmap(scan, T_vertex_scan, 0.0, &submap);
  CHECK((submap.points[1].normal - Eigen::Vector3f(0, 1, 0)).norm() < 1e-6f);
}

TEST_CASE("AddScanToSubmap keeps one point per voxel, the one nearest the voxel centre") {
  cloud::PointCloud submap;
  const SE3 I;
  // Voxel [0,1)^3 has centre (0.5, 0.5, 0.5).
  AddScanToSubmap(Scan(0, {{0.25f, 0.25f, 0.25f}, {0.75f, 0.75f, 0.75f}}), I, 1.0, &submap);
  REQUIRE(submap.size() == 1);
  CHECK(submap.points[0].position.x() == 0.25f);  // tie: the existing point stays
  AddScanToSubmap(Scan(0, {{0.45f, 0.5f, 0.55f}, {1.5f, 0.5f, 0.5f}}), I, 1.0, &submap);
  REQUIRE(submap.size() == 2);
  CHECK(submap.points[0].position.x() == 0.45f);
  CHECK(submap.points[1].position.x() == 1.5f);
  // Negative coordinates floor into their own voxel.
  AddScanToSubmap(Scan(0, {{-0.5f, 0.5f, 0.5f}}), I, 1.0, &submap);
  CHECK(submap.size() == 3);
  // Non-finite points are dropped.
  AddScanToSubmap(Scan(0, {{NAN, 0.5f, 0.5f}}), I, 1.0, &submap);
  CHECK(submap.size() == 3);
}

TEST_CASE("SubmapAccumulator keeps the last 3 scans and stays bounded by the voxel grid") {
  SubmapAccumulator acc(SubmapConfig{3, 0.5});
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-5.0f, 5.0f);
  // Five scans of the same 10 m cube (dense), each from a pose 1 m further along x.
  for (int s = 0; s < 5; ++s) {
    std::vector<Eigen::Vector3f> pts;
    for (int i = 0; i < 20000; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
    acc.AddScan(Scan(s * 100'000, pts), SE3(SO3(), Eigen::Vector3d(s, 0, 0)));
  }
  CHECK(acc.num_scans() == 3);
  const SE3 T_odom_vertex(SO3(), Eigen::Vector3d(4, 0, 0));
  const cloud::PointCloud submap = acc.Build(T_odom_vertex, 400'000);
  CHECK(submap.stamp_us == 400'000);
  // Scans 2, 3, 4 cover x in [-7, 5] of the vertex frame: 24 x 20 x 20 voxels of 0.5 m.
  std::set<std::tuple<int, int, int>> voxels;
  float min_x = 1e9f, max_x = -1e9f;
  double min_dt = 1e9;
  for (const cloud::CloudPoint& p : submap.points) {
    voxels.emplace(static_cast<int>(std::floor(p.position.x() / 0.5f)),
                   static_cast<int>(std::floor(p.position.y() / 0.5f)),
                   static_cast<int>(std::floor(p.position.z() / 0.5f)));
    min_x = std::min(min_x, p.position.x());
    max_x = std::max(max_x, p.position.x());
    min_dt = std::min(min_dt, p.dt_s);
  }
  CHECK(voxels.size() == submap.size());  // one point per voxel
  CHECK(submap.size() <= 24 * 20 * 20);
  CHECK(submap.size() > 0.95 * 24 * 20 * 20);  // 2.5 points a voxel per scan fill nearly all
  CHECK(min_x > -7.0f);
  CHECK(max_x < 5.0f);
  CHECK(min_x < -6.5f);  // scan 2 is in, scans 0 and 1 are not
  CHECK(min_dt == doctest::Approx(-0.19).epsilon(1e-5));  // scan 2: 0.2 s before, dt 0.01
}

}  // namespace
}  // namespace whiteout::map
