#include "core/map/vertex_policy.h"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

namespace whiteout::map {
namespace {

using geometry::SE3;
using geometry::SO3;

constexpr double kDeg = std::numbers::pi / 180.0;

TEST_CASE("VertexPolicy triggers beyond 10 m of translation in any direction") {
  const VertexPolicy policy;
  CHECK(!policy.ShouldCreateVertex(SE3()));
  CHECK(!policy.ShouldCreateVertex(SE3(SO3(), Eigen::Vector3d(-9.99, 0, 0))));
  CHECK(!policy.ShouldCreateVertex(SE3(SO3(), Eigen::Vector3d(10.0, 0, 0))));  // not beyond
  CHECK(policy.ShouldCreateVertex(SE3(SO3(), Eigen::Vector3d(-10.01, 0, 0))));
  // 6, 8, 0.5 -> 10.012 m: the norm counts, not one axis.
  CHECK(policy.ShouldCreateVertex(SE3(SO3(), Eigen::Vector3d(6.0, 8.0, 0.5))));
  CHECK(!policy.ShouldCreateVertex(SE3(SO3(), Eigen::Vector3d(6.0, 7.9, 0.0))));
}

TEST_CASE("VertexPolicy triggers beyond 30 deg of rotation about any axis") {
  const VertexPolicy policy;
  CHECK(!policy.ShouldCreateVertex(SE3(SO3::RotZ(29.9 * kDeg), Eigen::Vector3d(1, 0, 0))));
  CHECK(policy.ShouldCreateVertex(SE3(SO3::RotZ(-30.1 * kDeg), Eigen::Vector3d(1, 0, 0))));
  CHECK(policy.ShouldCreateVertex(SE3(SO3::RotX(30.1 * kDeg), Eigen::Vector3d::Zero())));
  // 25 deg about x then 25 deg about y is about 35 deg in total.
  CHECK(policy.ShouldCreateVertex(
      SE3(SO3::RotX(25 * kDeg) * SO3::RotY(25 * kDeg), Eigen::Vector3d::Zero())));
}

TEST_CASE("VertexPolicy thresholds are configurable") {
  const VertexPolicy policy(VertexPolicyConfig{2.0, 5.0});
  CHECK(policy.ShouldCreateVertex(SE3(SO3(), Eigen::Vector3d(0, 2.1, 0))));
  CHECK(!policy.ShouldCreateVertex(SE3(SO3(), Eigen::Vector3d(0, 1.9, 0))));
  CHECK(policy.ShouldCreateVertex(SE3(SO3::RotZ(5.1 * kDeg), Eigen::Vector3d::Zero())));
  CHECK(!policy.ShouldCreateVertex(SE3(SO3::RotZ(4.9 * kDeg), Eigen::Vector3d::Zero())));
}

}  // namespace
}  // namespace whiteout::map
