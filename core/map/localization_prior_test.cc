#include "core/map/localization_prior.h"

#include <doctest/doctest.h>

#include <limits>

#include "core/map/internal/test_chain.h"

namespace whiteout::map {
namespace {

using geometry::Matrix6d;
using geometry::SE3;
using internal::ArcPose;

constexpr double kRadius = 60.0;
constexpr int kTeachVertices = 12;  // one every 10 m

struct Scenario {
  PoseGraph graph;
  std::vector<SE3> teach, repeat;
  std::vector<VertexId> t, r;
};

// A curved teach chain and a repeat 0.5 m to its left, vertices 4 m further along, with
// repeat vertex `localized` joined to teach vertex `localized` by an exact spatial edge.
Scenario MakeScenario(int num_repeat, int localized) {
  Scenario s;
  for (int i = 0; i < kTeachVertices; ++i) s.teach.push_back(ArcPose(10.0 * i, kRadius, 0.0));
  for (int i = 0; i < num_repeat; ++i) s.repeat.push_back(ArcPose(4.0 + 10.0 * i, kRadius, 0.5));
  s.t = internal::AddRun(&s.graph, 0, s.teach, 0);
  s.r = internal::AddRun(&s.graph, 1, s.repeat, 500'000'000);
  Edge loc;
  loc.from = s.t[localized];
  loc.to = s.r[localized];
  loc.kind = EdgeKind::kSpatial;
  loc.T_to_from = s.repeat[localized].Inverse() * s.teach[localized];
  loc.covariance = internal::EdgeCovariance(0.05);
  REQUIRE(s.graph.AddEdge(loc).ok());
  return s;
}

// The teach vertex nearest a world position by brute force over the whole chain.
int BruteForceClosest(const Scenario& s, const SE3& T_world_robot) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kTeachVertices; ++i) {
    const double d = (s.teach[i].Translation() - T_world_robot.Translation()).norm();
    if (d < best_d) best_d = d, best = i;
  }
  return best;
}

// Robot at arc length s_m, 0.5 m left of the teach path, odometry relative to repeat vertex k.
Result<LocalizationPrior> PriorAt(const Scenario& s, double s_m, int k, int k_prime,
                                  int m_prime, int window, SE3* T_world_robot) {
  *T_world_robot = ArcPose(s_m, kRadius, 0.5);
  const UncertainTransform T_rk{T_world_robot->Inverse() * s.repeat[k],
                                internal::EdgeCovariance(0.5)};
  return ComputeLocalizationPrior(s.graph, s.r[k], T_rk, s.r[k_prime], s.t[m_prime],
                                  LocalizationPriorConfig{window});
}

TEST_CASE("The closest teach vertex is found for a repeat 0.5 m to the side, along the chain") {
  const Scenario s = MakeScenario(kTeachVertices, 2);
  for (double s_m : {24.0, 26.0, 31.0, 38.0, 44.9, 45.1, 52.0, 63.0}) {
    SE3 T_wr;
    const int k = static_cast<int>((s_m - 4.0) / 10.0);
    const Result<LocalizationPrior> prior = PriorAt(s, s_m, k, 2, 2, 5, &T_wr);
    REQUIRE(prior.ok());
    const int expected = BruteForceClosest(s, T_wr);
    CAPTURE(s_m);
    CHECK(prior->m == s.t[expected]);
    // Exact edges: the prior is the true relative pose.
    const SE3 T_rm_true = T_wr.Inverse() * s.teach[expected];
    CHECK((prior->T_rm_check.T.Matrix() - T_rm_true.Matrix()).norm() < 1e-9);
    CHECK(prior->distance_m ==
          doctest::Approx((s.teach[expected].Translation() - T_wr.Translation()).norm()));
  }
}

TEST_CASE("The closest vertex search clamps to the ends of the teach chain and to the window") {
  const Scenario s = MakeScenario(kTeachVertices, 10);
  SE3 T_wr;
  // Past the last teach vertex (110 m): the last one.
  Result<LocalizationPrior> prior = PriorAt(s, 118.0, 11, 10, 10, 5, &T_wr);
  REQUIRE(prior.ok());
  CHECK(prior->m == s.t[11]);
  CHECK((prior->T_rm_check.T.Matrix() - (T_wr.Inverse() * s.teach[11]).Matrix()).norm() < 1e-9);

  // Before the first teach vertex, walking backwards from m' = 1.
  const Scenario early = MakeScenario(3, 1);
  prior = PriorAt(early, -3.0, 0, 1, 1, 5, &T_wr);
  REQUIRE(prior.ok());
  CHECK(prior->m == early.t[0]);
  CHECK((prior->T_rm_check.T.Matrix() - (T_wr.Inverse() * early.teach[0]).Matrix()).norm() <
        1e-9);

  // A window of 2 cannot reach 4 vertices ahead of m'.
  const Scenario far = MakeScenario(kTeachVertices, 2);
  prior = PriorAt(far, 61.0, 5, 2, 2, 2, &T_wr);
  REQUIRE(prior.ok());
  CHECK(prior->m == far.t[4]);
  prior = PriorAt(far, 61.0, 5, 2, 2, 5, &T_wr);
  CHECK(prior->m == far.t[6]);
}

TEST_CASE("The prior's covariance compounds T_rk, T_kk', T_k'm' and T_m'm") {
  const Scenario s = MakeScenario(kTeachVertices, 2);
  SE3 T_wr;
  const Result<LocalizationPrior> prior = PriorAt(s, 61.0, 5, 2, 2, 5, &T_wr);
  REQUIRE(prior.ok());
  REQUIRE(prior->m == s.t[6]);
  const PoseGraph& g = s.graph;
  const UncertainTransform T_rk{T_wr.Inverse() * s.repeat[5], internal::EdgeCovariance(0.5)};
  // Right to left, the other association order: T_rk (T_kk' (T_k'm' T_m'm)).
  UncertainTransform T_mprime_m;
  for (int i = 3; i <= 6; ++i) T_mprime_m = Compose(T_mprime_m, *g.RelativeTransform(s.t[i], s.t[i - 1]));
  UncertainTransform tail = Compose(*g.RelativeTransform(s.t[2], s.r[2]), T_mprime_m);
  for (int i = 3; i <= 5; ++i) tail = Compose(*g.RelativeTransform(s.r[i - 1], s.r[i]), tail);
  const UncertainTransform expected = Compose(T_rk, tail);
  CHECK((prior->T_rm_check.T.Matrix() - expected.T.Matrix()).norm() < 1e-9);
  CHECK((prior->T_rm_check.covariance - expected.covariance).norm() <
        1e-9 * expected.covariance.norm());
  // More uncertain than the odometry alone, and more so four vertices away than at m'.
  CHECK(prior->T_rm_check.covariance.trace() > T_rk.covariance.trace());
  const Result<LocalizationPrior> near = PriorAt(s, 28.0, 2, 2, 2, 0, &T_wr);
  REQUIRE(near.ok());
  CHECK(near->m == s.t[2]);
  CHECK(prior->T_rm_check.covariance.trace() > near->T_rm_check.covariance.trace());
}

TEST_CASE("Localization prior errors: unknown vertices and a k' not joined to m'") {
  const Scenario s = MakeScenario(4, 1);
  const UncertainTransform T_rk{SE3(), internal::EdgeCovariance(1.0)};
  CHECK(!ComputeLocalizationPrior(s.graph, 999, T_rk, s.r[1], s.t[1]).ok());
  const Result<LocalizationPrior> unjoined =
      ComputeLocalizationPrior(s.graph, s.r[3], T_rk, s.r[2], s.t[2]);
  REQUIRE(!unjoined.ok());
  CHECK(unjoined.error().message.find("T_k'm'") != std::string::npos);
  CHECK(!FindClosestMapVertex(s.graph, 999, T_rk).ok());
}

TEST_CASE("MakeLocalizationEdge: T_km = T_rk^-1 T_rm, then the next prior goes through it") {
  Scenario s = MakeScenario(kTeachVertices, 2);
  SE3 T_wr;
  // Live robot at 38 m, odometry relative to repeat vertex 3 (34 m); prior from k' = 2.
  Result<LocalizationPrior> prior = PriorAt(s, 38.0, 3, 2, 2, 5, &T_wr);
  REQUIRE(prior.ok());
  REQUIRE(prior->m == s.t[4]);
  const UncertainTransform T_rk{T_wr.Inverse() * s.repeat[3], internal::EdgeCovariance(0.5)};
  const UncertainTransform T_rm{prior->T_rm_check.T, internal::EdgeCovariance(0.02)};
  const Edge e = MakeLocalizationEdge(s.r[3], prior->m, T_rk, T_rm);
  CHECK(e.from == s.t[4]);
  CHECK(e.to == s.r[3]);
  CHECK(e.kind == EdgeKind::kSpatial);
  CHECK((e.T_to_from.Matrix() - (s.repeat[3].Inverse() * s.teach[4]).Matrix()).norm() < 1e-9);
  const UncertainTransform expected = Compose(Invert(T_rk), T_rm);
  CHECK((e.covariance - expected.covariance).norm() < 1e-15);
  REQUIRE(s.graph.SetEdge(e).ok());
  REQUIRE(s.graph.SetEdge(e).ok());  // a newer result replaces, not duplicates
  // Now k' = 3, m' = 4: the next prior from there finds the same answer.
  prior = PriorAt(s, 47.0, 4, 3, 4, 5, &T_wr);
  REQUIRE(prior.ok());
  CHECK(prior->m == s.t[5]);
  CHECK((prior->T_rm_check.T.Matrix() - (T_wr.Inverse() * s.teach[5]).Matrix()).norm() < 1e-9);
}

}  // namespace
}  // namespace whiteout::map
