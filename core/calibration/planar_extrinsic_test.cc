#include "core/calibration/planar_extrinsic.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

namespace whiteout::calibration {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Wall {
  Eigen::Vector2d a, b;
};

std::vector<Eigen::Vector2d> Sample(const std::vector<Wall>& walls, double step) {
  std::vector<Eigen::Vector2d> out;
  for (const Wall& w : walls) {
    const int n = int((w.b - w.a).norm() / step);
    for (int i = 0; i <= n; ++i) out.push_back(w.a + (w.b - w.a) * (double(i) / n));
  }
  return out;
}

Eigen::Vector2d ApplyInverse(const Eigen::Vector3d& T, const Eigen::Vector2d& p) {
  const double c = std::cos(T.z()), s = std::sin(T.z());
  const Eigen::Vector2d d = p - T.head<2>();
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

// Observations of `walls` from rig poses, the sensor's true extrinsic D_true * nominal:
// b = D_true^-1 (A^-1 w) for each wall point w within 40 m, with range noise.
std::vector<PlanarObservation> Observe(const std::vector<Wall>& walls, const std::vector<Eigen::Vector3d>& poses,
                                       const Eigen::Vector3d& D_true, double noise_m) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, noise_m);
  const auto points = Sample(walls, 0.4);
  std::vector<PlanarObservation> out;
  int group = 0;
  for (const auto& A : poses) {
    for (const auto& w : points) {
      const Eigen::Vector2d q = ApplyInverse(A, w);
      if (q.norm() > 40.0 || q.norm() < 2.0) continue;
      Eigen::Vector2d b = ApplyInverse(D_true, q);
      b += b.normalized() * noise(rng);
      PlanarObservation o;
      o.rig_pose = A;
      o.point_rig = b;
      o.group = group;
      out.push_back(o);
    }
    ++group;
  }
  return out;
}

TEST_CASE("a planar extrinsic error is recovered from a drive with a turn past walls both ways") {
  // An L-shaped street: walls along x, then along y after the corner.
  const std::vector<Wall> walls = {{{-10, -8}, {60, -8}}, {{-10, 8}, {45, 8}},   {{45, 8}, {45, 60}},
                                   {{60, -8}, {60, 60}},  {{10, 8}, {10, 14}},   {{25, -8}, {25, -14}},
                                   {{45, 30}, {39, 30}},  {{60, 40}, {66, 40}}};
  std::vector<Eigen::Vector3d> poses;
  for (double x = 0; x <= 52; x += 2) poses.push_back({x, 0, 0});
  for (double y = 2; y <= 50; y += 2) poses.push_back({52.5, y, 90 * kDeg});
  const Eigen::Vector3d D_true(-0.04, 0.03, -1.0 * kDeg);
  const auto obs = Observe(walls, poses, D_true, 0.03);
  const auto map = PlanarLineMap::Build(Sample(walls, 0.05));
  REQUIRE(map.size() > 1000);
  auto est = EstimatePlanarExtrinsic(obs, map);
  REQUIRE_MESSAGE(est.ok(), est.error().message);
  CHECK(est->observable);
  CHECK(std::abs(est->correction.x() - D_true.x()) < 0.003);
  CHECK(std::abs(est->correction.y() - D_true.y()) < 0.003);
  CHECK(std::abs(est->correction.z() - D_true.z()) < 0.01 * kDeg);
  // The standard deviations are of the residual spread's size over the matched count.
  CHECK(est->residual_sigma_m == doctest::Approx(0.03).epsilon(0.3));
  CHECK(est->stddev.x() < 0.005);
  CHECK(est->stddev.z() < 0.02 * kDeg);
}

TEST_CASE("a straight drive between parallel walls leaves x unobservable: said so, no confident number") {
  const std::vector<Wall> walls = {{{-50, -8}, {150, -8}}, {{-50, 8}, {150, 8}}};
  std::vector<Eigen::Vector3d> poses;
  for (double x = 0; x <= 100; x += 2) poses.push_back({x, 0, 0});
  const auto obs = Observe(walls, poses, Eigen::Vector3d(0.05, 0.0, 0.0), 0.03);
  const auto map = PlanarLineMap::Build(Sample(walls, 0.05));
  auto est = EstimatePlanarExtrinsic(obs, map);
  REQUIRE_MESSAGE(est.ok(), est.error().message);
  MESSAGE("std ", est->stddev.transpose(), " correction ", est->correction.transpose(), " ", est->reason);
  CHECK(!est->observable);
  CHECK(est->reason.find("x") != std::string::npos);
}

TEST_CASE("planar extrinsic errors") {
  const auto map = PlanarLineMap::Build(Sample({{{0, 0}, {10, 0}}}, 0.05));
  CHECK(!EstimatePlanarExtrinsic({}, map).ok());
  std::vector<PlanarObservation> far(1);
  far[0].rig_pose = Eigen::Vector3d(0, 100, 0);
  far[0].point_rig = Eigen::Vector2d(1, 1);
  auto r = EstimatePlanarExtrinsic(far, map);
  REQUIRE(!r.ok());
  CHECK(r.error().message.find("within") != std::string::npos);
}

}  // namespace
}  // namespace whiteout::calibration
