#include "core/estimation/scan_registration.h"

#include <doctest/doctest.h>

#include <cmath>


#include "core/estimation/internal/synthetic_scene.h"

namespace whiteout::estimation {
namespace {

using geometry::SE3;
using geometry::Vector6d;

// A static 16-beam sweep of the synthetic yard from pose T_ks (sensor -> yard), in the
// sensor frame, with the simulator's surface normals.
cloud::PointCloud StaticSweep(const SE3& T_ks) {
  TrajectoryState a;
  a.t_s = 1.0;
  a.T_rk = T_ks.Inverse();
  TrajectoryState b = a;
  b.t_s = 1.1;
  return internal::SimulateLidar(internal::SyntheticScene::Yard(), WnoaInterpolator(a, b), SE3(),
                                 1'050'000, {});
}

struct Pair {
  cloud::PointCloud source, target;
  SE3 T_ts;  // truth
  SE3 init;
};

Pair MakePair() {
  Pair p;
  const SE3 T_kA(geometry::SO3::RotZ(0.3), Eigen::Vector3d(2, -1, 1.8));
  p.T_ts = SE3::Exp((Vector6d() << 1.3, 0.15, 0.02, 0.004, -0.003, 0.04).finished());
  p.target = StaticSweep(T_kA);
  p.source = StaticSweep(T_kA * p.T_ts);
  // About 0.35 m and 2 degrees off the truth.
  p.init = SE3::Exp((Vector6d() << 0.3, -0.2, 0.05, 0.005, 0.004, 0.035).finished()) * p.T_ts;
  return p;
}

double TransErr(const SE3& T, const SE3& truth) { return (T * truth.Inverse()).Log().head<3>().norm(); }
double RotErr(const SE3& T, const SE3& truth) { return (T * truth.Inverse()).Log().tail<3>().norm(); }

TEST_CASE("point-to-plane and plane-to-plane GICP recover a known transform") {
  const Pair p = MakePair();
  for (const auto cost : {RegistrationCost::kPointToPlane, RegistrationCost::kPlaneToPlane}) {
    CAPTURE(static_cast<int>(cost));
    ScanRegistrationConfig cfg;
    cfg.cost = cost;
    const auto r = RegisterScans(cfg, p.source, p.target, p.init);
    REQUIRE(r.ok());
    CHECK(r->converged);
    CHECK(TransErr(r->T_ts, p.T_ts) < 0.01);
    CHECK(RotErr(r->T_ts, p.T_ts) < 1e-3);
    CHECK(r->num_matched > r->num_source / 2);
  }
}

TEST_CASE("the same answer with one thread and with four") {
  const Pair p = MakePair();
  ScanRegistrationConfig cfg;
  const auto one = RegisterScans(cfg, p.source, p.target, p.init);
  cfg.num_threads = 4;
  const auto four = RegisterScans(cfg, p.source, p.target, p.init);
  REQUIRE(one.ok());
  REQUIRE(four.ok());
  CHECK(one->T_ts.Matrix() == four->T_ts.Matrix());
}

TEST_CASE("pairs kept while they provably stay the tree's: the same answer in fewer searches") {
  const Pair p = MakePair();
  for (const auto cost : {RegistrationCost::kPointToPlane, RegistrationCost::kPlaneToPlane}) {
    CAPTURE(static_cast<int>(cost));
    ScanRegistrationConfig cfg;
    cfg.cost = cost;
    cfg.pair_reuse_margin_m = 0.0;
    const auto every = RegisterScans(cfg, p.source, p.target, p.init);
    REQUIRE(every.ok());
    for (const double margin : {0.05, 0.3, 1e-4}) {
      CAPTURE(margin);
      cfg.pair_reuse_margin_m = margin;
      const auto kept = RegisterScans(cfg, p.source, p.target, p.init);
      REQUIRE(kept.ok());
      CHECK(kept->iterations == every->iterations);
      CHECK(kept->num_matched == every->num_matched);
      CHECK(kept->T_ts.Matrix() == every->T_ts.Matrix());
      MESSAGE("searches ", kept->num_searches, " of ", every->num_searches);
      CHECK(kept->num_searches < every->num_searches);
    }
  }
}

TEST_CASE("coarse levels on a third of the source end where all of it does, in fewer pair searches") {
  const Pair p = MakePair();
  for (const auto cost : {RegistrationCost::kPointToPlane, RegistrationCost::kPlaneToPlane}) {
    CAPTURE(static_cast<int>(cost));
    ScanRegistrationConfig cfg;
    cfg.cost = cost;
    cfg.max_pairing_dist_m = {1.0, 0.5, 0.25};
    const auto all = RegisterScans(cfg, p.source, p.target, p.init);
    cfg.coarse_source_stride = 3;
    const auto third = RegisterScans(cfg, p.source, p.target, p.init);
    REQUIRE(all.ok());
    REQUIRE(third.ok());
    CHECK(third->converged);
    // The last level pairs every point: the same count as without the stride (to 0.1 %),
    // the same pose to within the convergence threshold.
    CHECK(std::abs(double(third->num_matched) - double(all->num_matched)) <= 1e-3 * double(all->num_matched));
    CHECK(TransErr(third->T_ts, all->T_ts) < 5e-4);
    CHECK(RotErr(third->T_ts, all->T_ts) < 1e-4);
    CHECK(TransErr(third->T_ts, p.T_ts) < 0.01);
    CAPTURE(all->num_searches);
    CAPTURE(third->num_searches);
    CHECK(double(third->num_searches) < 0.7 * double(all->num_searches));
  }
  ScanRegistrationConfig bad;
  bad.coarse_source_stride = 0;
  CHECK_FALSE(RegisterScans(bad, p.source, p.target, p.init).ok());
}

TEST_CASE("the robust loss rejects points off the target's surfaces") {
  Pair p = MakePair();
  // A fifth of the source moved 0.25 m along its normal, all one way (a parked car that
  // drove off, a wall of fog returns): within the pairing distance, so least squares
  // pulls the pose towards them.
  const size_t n = p.source.size();
  for (size_t i = 0; i < n; i += 5) {
    cloud::CloudPoint q = p.source.points[i];
    q.position += 0.25f * Eigen::Vector3f(0.0f, 0.0f, 1.0f);
    p.source.points.push_back(q);
  }
  ScanRegistrationConfig cfg;
  for (const auto cost : {RegistrationCost::kPointToPlane, RegistrationCost::kPlaneToPlane}) {
    CAPTURE(static_cast<int>(cost));
    cfg.cost = cost;
    cfg.loss = RobustLoss::L2();
    const auto l2 = RegisterScans(cfg, p.source, p.target, p.init);
    cfg.loss = RobustLoss::Cauchy(0.1);
    const auto cauchy = RegisterScans(cfg, p.source, p.target, p.init);
    REQUIRE(l2.ok());
    REQUIRE(cauchy.ok());
    const double e_l2 = TransErr(l2->T_ts, p.T_ts), e_cauchy = TransErr(cauchy->T_ts, p.T_ts);
    CAPTURE(e_l2);
    CAPTURE(e_cauchy);
    CHECK(e_l2 > 0.02);
    CHECK(e_cauchy < 0.01);
  }
}

TEST_CASE("bad input is an error, not a crash") {
  const Pair p = MakePair();
  ScanRegistrationConfig cfg;
  CHECK_FALSE(RegisterScans(cfg, cloud::PointCloud{}, p.target, p.init).ok());
  CHECK_FALSE(RegisterScans(cfg, p.source, cloud::PointCloud{}, p.init).ok());
  cfg.max_pairing_dist_m = {};
  CHECK_FALSE(RegisterScans(cfg, p.source, p.target, p.init).ok());
  // 100 m off: nothing pairs.
  cfg.max_pairing_dist_m = {0.5};
  const auto far = RegisterScans(cfg, p.source, p.target,
                                 SE3(geometry::SO3(), Eigen::Vector3d(100, 0, 0)) * p.init);
  REQUIRE_FALSE(far.ok());
  CHECK(far.error().message.find("initial transform") != std::string::npos);
}

}  // namespace
}  // namespace whiteout::estimation
