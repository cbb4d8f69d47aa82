#include "core/map/pose_graph.h"

#include <doctest/doctest.h>

#include <string>

#include "core/map/internal/test_chain.h"

namespace whiteout::map {
namespace {

using geometry::Matrix6d;
using geometry::SE3;
using geometry::SO3;
using internal::ArcPose;

bool Has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

Edge MakeEdge(VertexId from, VertexId to, EdgeKind kind) {
  Edge e;
  e.from = from;
  e.to = to;
  e.kind = kind;
  e.T_to_from = SE3(SO3::RotZ(0.1), Eigen::Vector3d(-10, 0, 0));
  e.covariance = internal::EdgeCovariance(1.0);
  return e;
}

TEST_CASE("PoseGraph assigns dense ids and stamps the submap with the vertex time") {
  PoseGraph g;
  cloud::PointCloud submap;
  submap.stamp_us = 5;
  submap.points.resize(3);
  CHECK(g.AddVertex(0, 100, submap) == 0);
  CHECK(g.AddVertex(0, 200) == 1);
  CHECK(g.AddVertex(1, 300) == 2);
  CHECK(g.num_vertices() == 3);
  CHECK(g.vertex(0).submap.stamp_us == 100);
  CHECK(g.vertex(0).submap.size() == 3);
  // dt_s follows the new stamp: a point at 5 us + 0.5 s is at 100 us + 0.499905 s.
  cloud::PointCloud timed;
  timed.stamp_us = 5;
  timed.points.resize(1);
  timed.points[0].dt_s = 0.5;
  const VertexId timed_id = g.AddVertex(2, 100, timed);
  CHECK(g.vertex(timed_id).submap.points[0].dt_s == doctest::Approx(0.499905).epsilon(1e-7));
  CHECK(g.vertex(2).run == 1);
  CHECK(g.RunVertices(0) == std::vector<VertexId>{0, 1});
  CHECK(g.LatestVertex(0) == VertexId{1});
  CHECK(g.LatestVertex(1) == VertexId{2});
  CHECK(g.LatestVertex(2) == VertexId{3});
  CHECK(!g.LatestVertex(3).has_value());
}

TEST_CASE("PoseGraph::AddEdge rejects malformed edges with a message saying why") {
  PoseGraph g;
  g.AddVertex(0, 0);
  g.AddVertex(0, 1);
  g.AddVertex(0, 2);
  g.AddVertex(1, 3);
  REQUIRE(g.AddEdge(MakeEdge(0, 1, EdgeKind::kTemporal)).ok());

  CHECK(Has(g.AddEdge(MakeEdge(0, 9, EdgeKind::kTemporal)).error().message, "unknown vertex"));
  CHECK(Has(g.AddEdge(MakeEdge(2, 2, EdgeKind::kTemporal)).error().message, "itself"));
  CHECK(Has(g.AddEdge(MakeEdge(1, 0, EdgeKind::kTemporal)).error().message, "already joined"));
  CHECK(Has(g.AddEdge(MakeEdge(1, 3, EdgeKind::kTemporal)).error().message, "one run"));
  CHECK(Has(g.AddEdge(MakeEdge(1, 2, EdgeKind::kSpatial)).error().message, "different runs"));
  // A run is a chain: vertex 0 already has its successor.
  CHECK(Has(g.AddEdge(MakeEdge(0, 2, EdgeKind::kTemporal)).error().message, "next vertex"));
  Edge bad = MakeEdge(1, 2, EdgeKind::kTemporal);
  bad.covariance(0, 1) = 1e-3;
  CHECK(Has(g.AddEdge(bad).error().message, "not symmetric"));
  bad.covariance = -Matrix6d::Identity();
  CHECK(Has(g.AddEdge(bad).error().message, "positive semidefinite"));
  bad = MakeEdge(1, 2, EdgeKind::kTemporal);
  bad.T_to_from = SE3(SO3(), Eigen::Vector3d(NAN, 0, 0));
  CHECK(Has(g.AddEdge(bad).error().message, "non-finite"));
  CHECK(g.num_edges() == 1);

  REQUIRE(g.AddEdge(MakeEdge(1, 2, EdgeKind::kTemporal)).ok());
  REQUIRE(g.AddEdge(MakeEdge(2, 3, EdgeKind::kSpatial)).ok());
  CHECK(g.num_edges() == 3);
  CHECK(g.EdgesOf(2).size() == 2);
}

TEST_CASE("PoseGraph::SetEdge replaces the edge between the same vertices") {
  PoseGraph g;
  g.AddVertex(0, 0);
  g.AddVertex(1, 1);
  REQUIRE(g.SetEdge(MakeEdge(0, 1, EdgeKind::kSpatial)).ok());
  Edge newer = MakeEdge(0, 1, EdgeKind::kSpatial);
  newer.T_to_from = SE3(SO3(), Eigen::Vector3d(0.5, 0, 0));
  REQUIRE(g.SetEdge(newer).ok());
  CHECK(g.num_edges() == 1);
  CHECK(g.edges()[0].T_to_from.Translation().x() == 0.5);
  CHECK(!g.SetEdge(MakeEdge(1, 0, EdgeKind::kSpatial)).ok());  // the other way round
}

TEST_CASE("RelativeTransform inverts an edge traversed backwards, with its covariance") {
  PoseGraph g;
  g.AddVertex(0, 0);
  g.AddVertex(0, 1);
  const Edge e = MakeEdge(0, 1, EdgeKind::kTemporal);
  REQUIRE(g.AddEdge(e).ok());
  const Result<UncertainTransform> forward = g.RelativeTransform(0, 1);
  const Result<UncertainTransform> backward = g.RelativeTransform(1, 0);
  REQUIRE(forward.ok());
  REQUIRE(backward.ok());
  CHECK((forward->T.Matrix() - e.T_to_from.Matrix()).norm() < 1e-15);
  CHECK((backward->T.Matrix() - e.T_to_from.Inverse().Matrix()).norm() < 1e-12);
  const Matrix6d ad = e.T_to_from.Inverse().Adjoint();
  CHECK((backward->covariance - ad * e.covariance * ad.transpose()).norm() < 1e-15);
  CHECK(!g.RelativeTransform(0, 0).ok());
}

TEST_CASE("ComposePath and FindPath along a teach chain and through a spatial edge") {
  PoseGraph g;
  std::vector<SE3> teach, repeat;
  for (int i = 0; i < 6; ++i) teach.push_back(ArcPose(10.0 * i, 40.0, 0.0));
  for (int i = 0; i < 4; ++i) repeat.push_back(ArcPose(3.0 + 10.0 * i, 40.0, 0.5));
  const auto t = internal::AddRun(&g, 0, teach, 0);
  const auto r = internal::AddRun(&g, 1, repeat, 100'000'000);
  REQUIRE(g.num_edges() == 8);
  Edge loc;
  loc.from = t[1];
  loc.to = r[1];
  loc.kind = EdgeKind::kSpatial;
  loc.T_to_from = repeat[1].Inverse() * teach[1];
  loc.covariance = internal::EdgeCovariance(0.1);
  REQUIRE(g.AddEdge(loc).ok());

  CHECK(g.NextInRun(t[2]) == t[3]);
  CHECK(g.PreviousInRun(t[2]) == t[1]);
  CHECK(!g.PreviousInRun(t[0]).has_value());
  CHECK(!g.NextInRun(t[5]).has_value());

  // Along the chain: T_{5,0} is the product of the true poses, covariance compounded.
  const Result<std::vector<VertexId>> path = g.FindPath(t[0], t[5], true);
  REQUIRE(path.ok());
  CHECK(*path == std::vector<VertexId>(t.begin(), t.end()));
  const Result<UncertainTransform> T_50 = g.ComposePath(*path);
  REQUIRE(T_50.ok());
  CHECK((T_50->T.Matrix() - (teach[5].Inverse() * teach[0]).Matrix()).norm() < 1e-10);
  UncertainTransform manual;
  for (int i = 1; i < 6; ++i) manual = Compose(*g.RelativeTransform(t[i - 1], t[i]), manual);
  CHECK((T_50->covariance - manual.covariance).norm() < 1e-12 * manual.covariance.norm());
  // Uncertainty grows along the chain.
  CHECK(T_50->covariance.trace() > g.RelativeTransform(t[0], t[1])->covariance.trace() * 5);

  // Backwards composition is the inverse.
  const std::vector<VertexId> back(path->rbegin(), path->rend());
  const Result<UncertainTransform> T_05 = g.ComposePath(back);
  REQUIRE(T_05.ok());
  CHECK((T_05->T.Matrix() - T_50->T.Inverse().Matrix()).norm() < 1e-10);
  CHECK((T_05->covariance - Invert(*T_50).covariance).norm() <
        1e-9 * T_05->covariance.norm());

  // From teach 0 to repeat 3: through the localization edge; temporal-only cannot cross.
  const Result<std::vector<VertexId>> cross = g.FindPath(t[0], r[3]);
  REQUIRE(cross.ok());
  CHECK(*cross == std::vector<VertexId>{t[0], t[1], r[1], r[2], r[3]});
  const Result<UncertainTransform> T_cross = g.ComposePath(*cross);
  CHECK((T_cross->T.Matrix() - (repeat[3].Inverse() * teach[0]).Matrix()).norm() < 1e-10);
  CHECK(!g.FindPath(t[0], r[3], true).ok());
  CHECK(!g.ComposePath(std::vector<VertexId>{t[0], t[2]}).ok());  // not adjacent
  CHECK(g.ComposePath(std::vector<VertexId>{t[4]})->covariance.isZero());
}

}  // namespace
}  // namespace whiteout::map
