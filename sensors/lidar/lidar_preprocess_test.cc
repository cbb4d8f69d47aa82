#include "sensors/lidar/lidar_preprocess.h"

#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <tuple>

#include "sensors/lidar/internal/plane_pca.h"
#include "sensors/lidar/internal/synthetic_sweep.h"

namespace whiteout::lidar {
namespace {

using boreas::LidarPoint;
using boreas::LidarScan;

// A square patch of a plane through `centre` with unit normal `n`, on a jittered grid.
void AddPlanePatch(LidarScan* scan, const Eigen::Vector3f& centre, const Eigen::Vector3f& n, float half_size,
                   float spacing, float noise_m, std::mt19937& rng) {
  const Eigen::Vector3f u = n.unitOrthogonal(), v = n.cross(u);
  std::uniform_real_distribution<float> jitter(-0.5f * spacing, 0.5f * spacing);
  std::normal_distribution<float> noise(0.0f, noise_m);
  for (float a = -half_size; a <= half_size; a += spacing)
    for (float b = -half_size; b <= half_size; b += spacing) {
      const Eigen::Vector3f p = centre + (a + jitter(rng)) * u + (b + jitter(rng)) * v + noise(rng) * n;
      const float t = -0.05f + 1e-7f * static_cast<float>(scan->points.size());
      scan->points.push_back({p.x(), p.y(), p.z(), static_cast<float>(scan->points.size() % 251), 0.0f, t});
    }
}

LidarPreprocessConfig KeepAll() {
  LidarPreprocessConfig c;
  c.min_score = -0.5;  // keep every point that had enough neighbours
  c.min_spread_ratio = 0.0;
  c.max_points = std::numeric_limits<int>::max();
  return c;
}

TEST_CASE("points on planes score close to 1 with the plane's normal, facing the sensor") {
  std::mt19937 rng(1);
  LidarScan scan;
  scan.stamp_us = 42;
  const Eigen::Vector3f n1 = Eigen::Vector3f(0.3f, -0.2f, 1.0f).normalized();
  const Eigen::Vector3f n2 = Eigen::Vector3f(1.0f, 0.0f, 0.1f).normalized();
  AddPlanePatch(&scan, {0, 0, -4}, n1, 2.0f, 0.03f, 0.002f, rng);
  AddPlanePatch(&scan, {12, 3, 0}, n2, 2.0f, 0.03f, 0.002f, rng);
  auto cloud = PreprocessLidar(scan);  // paper defaults
  REQUIRE(cloud.ok());
  CHECK(cloud->stamp_us == 42);
  // 2 patches of 4 x 4 m at 0.3 m voxels: roughly 2 x 180 kept voxels.
  CHECK(cloud->size() > 250);
  for (const auto& p : cloud->points) {
    const Eigen::Vector3f& n = p.position.z() < -2.0f ? n1 : n2;
    CHECK(p.score > 0.99f);
    CHECK(std::abs(p.normal.dot(n)) > 0.999f);
    CHECK(p.normal.norm() == doctest::Approx(1.0f).epsilon(1e-4));
    CHECK(p.normal.dot(p.position) < 0.0f);  // oriented towards the sensor
  }
}

TEST_CASE("a random isotropic blob scores low and is filtered out") {
  std::mt19937 rng(2);
  LidarScan scan;
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  // Large enough that most neighbourhoods are not truncated by the blob's surface.
  while (scan.points.size() < 60000) {
    const Eigen::Vector3f d(u(rng), u(rng), u(rng));
    if (d.norm() > 1.0f) continue;
    const Eigen::Vector3f p = Eigen::Vector3f(12, 0, 0) + 4.0f * d;
    scan.points.push_back({p.x(), p.y(), p.z(), 0.0f, 0.0f, 0.0f});
  }
  auto all = PreprocessLidar(scan, KeepAll());
  REQUIRE(all.ok());
  REQUIRE(all->size() > 300);
  std::vector<float> scores;
  for (const auto& p : all->points) scores.push_back(p.score);
  std::sort(scores.begin(), scores.end());
  CHECK(scores[scores.size() / 2] < 0.5f);  // interior neighbourhoods are round (vs > 0.99 on planes)
  CHECK(scores.back() < 0.9f);              // even truncated ones at the surface
  auto filtered = PreprocessLidar(scan);
  REQUIRE(filtered.ok());
  CHECK(filtered->empty());
}

TEST_CASE("voxel downsampling keeps the raw point nearest each voxel centre") {
  std::mt19937 rng(3);
  LidarScan scan;
  AddPlanePatch(&scan, {3.0f, 1.0f, -1.93f}, Eigen::Vector3f(0.1f, 0.05f, 1.0f).normalized(), 1.5f, 0.04f,
                0.01f, rng);
  const double voxel = 0.3;
  // Brute force: the nearest point to each voxel centre.
  std::map<std::tuple<int, int, int>, std::pair<float, size_t>> nearest;
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const auto& p = scan.points[i];
    const int ix = int(std::floor(p.x / voxel)), iy = int(std::floor(p.y / voxel)), iz = int(std::floor(p.z / voxel));
    const float dx = p.x - float((ix + 0.5) * voxel), dy = p.y - float((iy + 0.5) * voxel),
                dz = p.z - float((iz + 0.5) * voxel);
    const float d2 = dx * dx + dy * dy + dz * dz;
    auto [it, inserted] = nearest.try_emplace({ix, iy, iz}, d2, i);
    if (!inserted && d2 < it->second.first) it->second = {d2, i};
  }
  auto cloud = PreprocessLidar(scan, KeepAll());
  REQUIRE(cloud.ok());
  CHECK(cloud->size() == nearest.size());
  size_t matched = 0;
  for (const auto& [key, best] : nearest) {
    const auto& p = scan.points[best.second];
    for (const auto& q : cloud->points)
      if (q.position == Eigen::Vector3f(p.x, p.y, p.z)) ++matched;
  }
  CHECK(matched == nearest.size());
}

TEST_CASE("the kept set does not depend on the neighbourhood radius (voxels nest in any cell size)") {
  std::mt19937 rng(8);
  LidarScan scan;
  AddPlanePatch(&scan, {-4.0f, 2.0f, -1.0f}, Eigen::Vector3f(0.2f, -0.1f, 1.0f).normalized(), 1.5f, 0.03f, 0.002f, rng);
  std::vector<std::vector<Eigen::Vector3f>> kept;
  for (double radius : {0.3, 0.45, 0.6, 1.0}) {  // cells of 1, 2, 2 and 4 voxels
    LidarPreprocessConfig c = KeepAll();
    c.neighbour_radius_m = radius;
    auto cloud = PreprocessLidar(scan, c);
    REQUIRE(cloud.ok());
    std::vector<Eigen::Vector3f> positions;
    for (const auto& p : cloud->points) {
      positions.push_back(p.position);
      CHECK(p.score > 0.99f);
    }
    kept.push_back(positions);
  }
  REQUIRE(kept[0].size() > 50);
  for (size_t i = 1; i < kept.size(); ++i) CHECK(kept[i] == kept[0]);
  LidarPreprocessConfig too_wide;
  too_wide.neighbour_radius_m = 1.5;  // more than 4 voxels
  CHECK_FALSE(PreprocessLidar(scan, too_wide).ok());
}

TEST_CASE("each kept point carries its own timestamp and intensity") {
  std::mt19937 rng(4);
  LidarScan scan;
  scan.stamp_us = 1'600'000'000'000'000;
  AddPlanePatch(&scan, {0, 6, 0}, Eigen::Vector3f(0, 1, 0), 2.0f, 0.05f, 0.003f, rng);
  auto cloud = PreprocessLidar(scan);
  REQUIRE(cloud.ok());
  REQUIRE(cloud->size() > 100);
  double min_dt = 1, max_dt = -1;
  for (const auto& q : cloud->points) {
    const auto it = std::find_if(scan.points.begin(), scan.points.end(), [&](const LidarPoint& p) {
      return q.position == Eigen::Vector3f(p.x, p.y, p.z);
    });
    REQUIRE(it != scan.points.end());
    CHECK(q.dt_s == static_cast<double>(it->t));
    CHECK(q.intensity == it->intensity);
    min_dt = std::min(min_dt, q.dt_s);
    max_dt = std::max(max_dt, q.dt_s);
  }
  CHECK(max_dt - min_dt > 1e-4);  // distinct times, not one per scan
}

TEST_CASE("the range crop drops far points before anything else") {
  std::mt19937 rng(5);
  LidarScan scan;
  AddPlanePatch(&scan, {30, 0, 0}, Eigen::Vector3f(1, 0, 0), 2.0f, 0.05f, 0.003f, rng);
  AddPlanePatch(&scan, {0, 70, 0}, Eigen::Vector3f(0, 1, 0), 2.0f, 0.05f, 0.003f, rng);
  auto cropped = PreprocessLidar(scan);
  REQUIRE(cropped.ok());
  REQUIRE(cropped->size() > 100);
  for (const auto& p : cropped->points) CHECK(p.position.norm() <= 60.0f);
  LidarPreprocessConfig far;
  far.max_range_m = 80.0;
  auto both = PreprocessLidar(scan, far);
  REQUIRE(both.ok());
  const auto beyond = std::count_if(both->points.begin(), both->points.end(),
                                    [](const cloud::CloudPoint& p) { return p.position.norm() > 60.0f; });
  CHECK(beyond > 100);

  LidarScan all_far;
  AddPlanePatch(&all_far, {0, 70, 0}, Eigen::Vector3f(0, 1, 0), 1.0f, 0.1f, 0.0f, rng);
  auto none = PreprocessLidar(all_far);
  REQUIRE(none.ok());
  CHECK(none->empty());
}

TEST_CASE("at most max_points are kept, the best by score") {
  std::mt19937 rng(6);
  LidarScan scan;
  // Planes with different noise levels give a spread of scores.
  AddPlanePatch(&scan, {5, 0, 0}, Eigen::Vector3f(1, 0, 0), 1.5f, 0.03f, 0.001f, rng);
  AddPlanePatch(&scan, {0, 5, 0}, Eigen::Vector3f(0, 1, 0), 1.5f, 0.03f, 0.03f, rng);
  LidarPreprocessConfig c = KeepAll();
  c.min_score = 0.5;
  auto all = PreprocessLidar(scan, c);
  REQUIRE(all.ok());
  REQUIRE(all->size() > 150);
  c.max_points = 60;
  auto best = PreprocessLidar(scan, c);
  REQUIRE(best.ok());
  REQUIRE(best->size() == 60);
  std::vector<float> scores;
  for (const auto& p : all->points) scores.push_back(p.score);
  std::sort(scores.rbegin(), scores.rend());
  float min_kept = 2.0f;
  for (const auto& p : best->points) min_kept = std::min(min_kept, p.score);
  CHECK(min_kept == scores[59]);
  for (const auto& p : best->points) CHECK(p.position.x() > 4.0f);  // all from the clean plane
}

TEST_CASE("over the cap each orientation keeps its share (cap_by_orientation)") {
  std::mt19937 rng(8);
  LidarScan scan;
  // A clean ground patch (the best scores) and a noisier wall patch of about the same size.
  AddPlanePatch(&scan, {5, 0, -1.5f}, Eigen::Vector3f(0, 0, 1), 1.5f, 0.03f, 0.001f, rng);
  AddPlanePatch(&scan, {0, 5, 0}, Eigen::Vector3f(0, 1, 0), 1.5f, 0.03f, 0.02f, rng);
  LidarPreprocessConfig c = KeepAll();
  c.min_score = 0.5;
  auto all = PreprocessLidar(scan, c);
  REQUIRE(all.ok());
  const auto upright = [](const cloud::PointCloud& cloud) {
    size_t n = 0;
    for (const auto& p : cloud.points) n += std::abs(p.normal.z()) < 0.5f;
    return n;
  };
  const size_t all_upright = upright(*all);
  REQUIRE(all_upright > 50);
  REQUIRE(all->size() - all_upright > 50);
  c.max_points = static_cast<int>(all->size() / 2);
  auto shared = PreprocessLidar(scan, c);
  REQUIRE(shared.ok());
  REQUIRE(shared->size() == size_t(c.max_points));
  const double share_all = double(all_upright) / double(all->size());
  const double share_kept = double(upright(*shared)) / double(shared->size());
  CHECK(share_kept == doctest::Approx(share_all).epsilon(0.02));
  // Input order is kept.
  for (size_t i = 1; i < shared->size(); ++i) CHECK(shared->points[i - 1].dt_s <= shared->points[i].dt_s);
  // By score alone the clean ground wins nearly every place.
  c.cap_by_orientation = false;
  auto by_score = PreprocessLidar(scan, c);
  REQUIRE(by_score.ok());
  CHECK(double(upright(*by_score)) < 0.2 * double(upright(*shared)));
}

// Fraction of kept ground and wall points whose normal is within 10 deg of the truth.
struct NormalQuality { int ground = 0, ground_good = 0, wall = 0, wall_good = 0; };
NormalQuality Measure(const cloud::PointCloud& cloud) {
  NormalQuality q;
  const float cos10 = static_cast<float>(std::cos(10.0 * M_PI / 180.0));
  for (const auto& p : cloud.points) {
    if (std::abs(p.position.z() + 2.0f) < 0.06f && std::abs(p.position.y()) < 7.0f) {
      ++q.ground;
      q.ground_good += p.normal.z() > cos10;
    } else if (std::abs(std::abs(p.position.y()) - 12.0f) < 0.05f && p.position.z() > 0.0f) {
      ++q.wall;
      q.wall_good += std::abs(p.normal.y()) > cos10;
    }
  }
  return q;
}

TEST_CASE("a realistic street sweep: ground and wall normals are right, scan lines are rejected") {
  // All 128 beams: far ground rings are farther apart than the 0.6 m neighbourhood, so
  // many neighbourhoods there are single scan lines.
  std::mt19937 rng(7);
  const LidarScan scan = internal::SyntheticStreetSweep({}, rng);
  REQUIRE(scan.points.size() > 200000);
  auto cloud = PreprocessLidar(scan);
  REQUIRE(cloud.ok());
  CHECK(cloud->size() == static_cast<size_t>(LidarPreprocessConfig{}.max_points));
  for (const auto& p : cloud->points) {
    CHECK(p.score >= 0.95f);
    CHECK(std::abs(p.dt_s) <= 0.05 + 1e-6);
  }
  const NormalQuality q = Measure(*cloud);
  CHECK(q.ground > 1000);
  CHECK(q.wall > 2000);
  CHECK(q.ground_good > 0.99 * q.ground);
  CHECK(q.wall_good > 0.99 * q.wall);

  // The paper's score filter alone keeps the scan lines (score ~1), and top-N by score
  // prefers them: about a fifth of the normals are then wrong (measured 22% with the
  // first-stage 10,000 points of the paper's configuration).
  LidarPreprocessConfig paper_only;
  paper_only.min_spread_ratio = 0.0;
  paper_only.max_points = 10000;
  auto lines = PreprocessLidar(scan, paper_only);
  REQUIRE(lines.ok());
  const NormalQuality ql = Measure(*lines);
  CHECK(ql.ground_good < 0.9 * ql.ground);
  CHECK(ql.wall_good < 0.9 * ql.wall);
}

TEST_CASE("scores and normals equal a brute-force PCA over every raw neighbour in the radius") {
  std::mt19937 rng(9);
  LidarScan scan;
  AddPlanePatch(&scan, {4.0f, -1.0f, -1.5f}, Eigen::Vector3f(0.1f, 0.2f, 1.0f).normalized(), 1.2f, 0.07f, 0.01f, rng);
  AddPlanePatch(&scan, {-3.0f, 5.0f, 0.5f}, Eigen::Vector3f(1.0f, -0.3f, 0.2f).normalized(), 1.2f, 0.07f, 0.02f, rng);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 400; ++i) {  // clutter, so some neighbourhoods are not planar
    const Eigen::Vector3f p = Eigen::Vector3f(0.5f, 0.5f, 0.0f) + 1.5f * Eigen::Vector3f(u(rng), u(rng), u(rng));
    scan.points.push_back({p.x(), p.y(), p.z(), 0.0f, 0.0f, 0.0f});
  }
  LidarPreprocessConfig c = KeepAll();
  c.max_samples_per_cell = 1 << 20;  // no thinning: every raw neighbour counts
  auto cloud = PreprocessLidar(scan, c);
  REQUIRE(cloud.ok());
  REQUIRE(cloud->size() > 100);
  const float r2 = static_cast<float>(c.neighbour_radius_m * c.neighbour_radius_m);
  for (const auto& q : cloud->points) {
    internal::NeighbourMoments m;
    for (const auto& p : scan.points) {
      const float dx = p.x - q.position.x(), dy = p.y - q.position.y(), dz = p.z - q.position.z();
      if (dx * dx + dy * dy + dz * dz <= r2) m.Add(dx, dy, dz);
    }
    REQUIRE(m.count >= c.min_neighbours);
    const internal::PlaneFit ref = internal::FitPlane(m);
    CHECK(q.score == doctest::Approx(ref.score).epsilon(1e-4));
    if (ref.score > 0.9f) CHECK(std::abs(q.normal.dot(ref.normal)) > 0.9999f);
  }
}

TEST_CASE("bad input is an error, not a crash") {
  LidarScan empty;
  empty.stamp_us = 123;
  auto r = PreprocessLidar(empty);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("empty") != std::string::npos);
  CHECK(r.error().message.find("123") != std::string::npos);

  LidarScan nan_scan;
  nan_scan.points.push_back({1, 2, 3, 0, 0, 0});
  nan_scan.points.push_back({std::numeric_limits<float>::quiet_NaN(), 2, 3, 0, 0, 0});
  auto r2 = PreprocessLidar(nan_scan);
  REQUIRE_FALSE(r2.ok());
  CHECK(r2.error().message.find("point 1 is not finite") != std::string::npos);

  nan_scan.points[1].x = 1;
  nan_scan.points[1].t = std::numeric_limits<float>::infinity();
  CHECK_FALSE(PreprocessLidar(nan_scan).ok());

  LidarScan fine;
  fine.points.push_back({1, 2, 3, 0, 0, 0});
  LidarPreprocessConfig bad;
  bad.voxel_size_m = 0.0;
  CHECK_FALSE(PreprocessLidar(fine, bad).ok());
  bad = LidarPreprocessConfig{};
  bad.min_neighbours = 1;
  CHECK_FALSE(PreprocessLidar(fine, bad).ok());
}

}  // namespace
}  // namespace whiteout::lidar
