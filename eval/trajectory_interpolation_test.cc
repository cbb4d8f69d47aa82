#include "eval/trajectory_interpolation.h"

#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "core/estimation/wnoa_trajectory.h"

namespace whiteout::eval {
namespace {

using geometry::SE3;
using geometry::Vector6d;

double MaxDiff(const SE3& a, const SE3& b) {
  return (a.Matrix() - b.Matrix()).cwiseAbs().maxCoeff();
}

TEST_CASE("a constant-velocity trajectory is reproduced exactly between and beyond knots") {
  Vector6d w;  // body-centric: T_vi(t) = Exp(t w) T_vi(0)
  w << -8.0, 0.6, -0.1, 0.01, -0.02, 0.25;
  geometry::Vector6d xi0;
  xi0 << 10, -20, 3, 0.1, 0.2, -0.3;
  const SE3 T0 = SE3::Exp(xi0);
  const auto at = [&](int64_t t_us) { return SE3::Exp(1e-6 * t_us * w) * T0; };

  // Uneven spacing, as a real sensor's stamps.
  std::vector<StampedPose> knots;
  for (const int64_t t : {0, 101000, 198500, 305000, 399000, 512345})
    knots.push_back({t, at(t)});
  const std::vector<int64_t> queries = {0, 50000, 150123, 198500, 250000, 400001, 512345,
                                        -200000, 900000};
  for (const auto mode : {KnotVelocities::kSmoothed, KnotVelocities::kFiniteDifference}) {
    InterpolationOptions o;
    o.velocities = mode;
    const auto poses = InterpolatePoses(knots, queries, o);
    REQUIRE_MESSAGE(poses.ok(), poses.error().message);
    for (size_t i = 0; i < queries.size(); ++i) {
      INFO("query " << queries[i]);
      CHECK(MaxDiff((*poses)[i], at(queries[i])) < 1e-9);
    }
  }
  const auto w_fd = FiniteDifferenceVelocities(knots);
  for (const auto& wk : w_fd) CHECK((wk - w).norm() < 1e-9);
  const auto w_s = SmoothedWnoaVelocities(knots, DevkitQcDiagonal());
  REQUIRE(w_s.ok());
  for (const auto& wk : *w_s) CHECK((wk - w).norm() < 1e-8);
}

double PriorCost(const std::vector<StampedPose>& knots, const std::vector<Vector6d>& w,
                 const Vector6d& qc) {
  double cost = 0;
  const geometry::Matrix6d Qc = qc.asDiagonal();
  for (size_t k = 0; k + 1 < knots.size(); ++k) {
    const double t1 = 0, t2 = 1e-6 * double(knots[k + 1].t_us - knots[k].t_us);
    const auto e = estimation::EvaluateWnoaPrior({t1, knots[k].T_vi, w[k]},
                                                 {t2, knots[k + 1].T_vi, w[k + 1]});
    cost += 0.5 * e.e.dot(estimation::WnoaInformation(Qc, t2 - t1) * e.e);
  }
  return cost;
}

TEST_CASE("smoothed knot velocities minimise the WNOA prior with the poses locked") {
  // A wiggly drive: speed and yaw rate vary, stamps uneven. Perturbing any velocity
  // component of the solution must not lower core/estimation's prior cost.
  std::vector<StampedPose> knots;
  SE3 T;
  int64_t t = 0;
  for (int k = 0; k < 12; ++k) {
    knots.push_back({t, T});
    const int64_t dt = 90000 + 7000 * (k % 3);
    Vector6d w;
    w << -(8.0 + std::sin(k)), 0.1 * std::cos(2.0 * k), 0.02, 0.003, -0.002, 0.2 * std::sin(0.7 * k);
    T = SE3::Exp(1e-6 * double(dt) * w) * T;
    t += dt;
  }
  const Vector6d qc = DevkitQcDiagonal();
  const auto w = SmoothedWnoaVelocities(knots, qc);
  REQUIRE(w.ok());
  const double best = PriorCost(knots, *w, qc);
  for (size_t k : {size_t(0), size_t(5), size_t(11)}) {
    for (int i = 0; i < 6; ++i) {
      for (const double step : {1e-3, -1e-3}) {
        auto moved = *w;
        moved[k](i) += step;
        CHECK(PriorCost(knots, moved, qc) > best);
      }
    }
  }
  // Finite differences are a different (non-optimal) choice.
  CHECK(PriorCost(knots, FiniteDifferenceVelocities(knots), qc) > best);
}

TEST_CASE("WNOA interpolation with finite-difference velocities is exact for constant acceleration") {
  // x(t) = 3 t^2 (m, t in s): finite differences weighted by spacing give the exact
  // velocity at interior knots, and the cubic Hermite reproduces a quadratic.
  const auto at = [](int64_t t_us) {
    const double t = 1e-6 * static_cast<double>(t_us);
    return SE3(geometry::SO3(), Eigen::Vector3d(3.0 * t * t, 0, 0));
  };
  std::vector<StampedPose> knots;
  for (const int64_t t : {0, 100000, 250000, 350000, 500000}) knots.push_back({t, at(t)});
  const std::vector<int64_t> queries = {170000, 300000};
  InterpolationOptions fd;
  fd.velocities = KnotVelocities::kFiniteDifference;
  const auto poses = InterpolatePoses(knots, queries, fd);
  REQUIRE(poses.ok());
  // x(0.17) = 0.0867, x(0.3) = 0.27; straight-line interpolation would give 0.1035, 0.2775.
  CHECK((*poses)[0].Translation().x() == doctest::Approx(0.0867).epsilon(1e-12));
  CHECK((*poses)[1].Translation().x() == doctest::Approx(0.27).epsilon(1e-12));
}

TEST_CASE("interpolation refuses far extrapolation and unordered knots") {
  std::vector<StampedPose> knots = {{1000000, SE3()}, {2000000, SE3()}};
  const std::vector<int64_t> far = {3500000};
  const auto r = InterpolatePoses(knots, far);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("time 3500000 us lies 1.500 s outside the poses") !=
        std::string::npos);
  const std::vector<int64_t> near = {2900000};
  CHECK(InterpolatePoses(knots, near).ok());

  std::swap(knots[0], knots[1]);
  const auto bad = InterpolatePoses(knots, near);
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("not increasing") != std::string::npos);
}

}  // namespace
}  // namespace whiteout::eval
