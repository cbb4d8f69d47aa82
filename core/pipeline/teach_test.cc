#include "core/pipeline/teach.h"

#include <doctest/doctest.h>

#include "core/map/map_io.h"
#include "core/pipeline/internal/yard_drive.h"
#include "tests/support/test_dir.h"

namespace whiteout::pipeline {
namespace {

using internal::LidarYardDrive;

TeachConfig EveryTwoMetres() {
  TeachConfig c = TeachConfig::Lidar();
  c.vertex.max_translation_m = 2.0;
  return c;
}

TEST_CASE("teach grows the pose graph a scan at a time: vertices, edges, submaps") {
  // 20 scans at 6 m/s: 11.4 m, a vertex every 2 m.
  const auto d = LidarYardDrive(20, -12.0, -3.0, 0.1, 6.0, 0.1);
  auto teach = Teach::Create(OdometryConfig::Lidar(), EveryTwoMetres(), {"lidar", d.T_robot_sensor});
  REQUIRE(teach.ok());
  size_t vertices_seen = 0;
  for (size_t i = 0; i < d.scans.size(); ++i) {
    auto f = teach->Push(d.scans[i].features);
    REQUIRE_MESSAGE(f.ok(), f.error().message);
    if (f->new_vertex) ++vertices_seen;
    CHECK(f->vertex + 1 == teach->graph().num_vertices());
  }
  const map::PoseGraph g = teach->Snapshot();
  CHECK(vertices_seen == g.num_vertices());
  CHECK(g.num_vertices() >= 5);
  CHECK(g.num_vertices() <= 6);
  CHECK(g.num_edges() == g.num_vertices() - 1);
  REQUIRE(g.sensor());
  CHECK(g.sensor()->name == "lidar");
  for (const map::Vertex& v : g.vertices()) {
    CHECK_FALSE(v.submap.empty());
    CHECK(v.submap.stamp_us == v.timestamp_us);
  }
  // Each edge is the true motion between its vertices, to odometry accuracy.
  for (const map::Edge& e : g.edges()) {
    const auto stamp = [&](map::VertexId id) { return g.vertex(id).timestamp_us; };
    const auto truth_at = [&](int64_t t) {
      for (const auto& s : d.scans)
        if (s.features.stamp_us == t) return s.T_r_yard;
      FAIL("no scan at the vertex's stamp");
      return geometry::SE3();
    };
    const geometry::SE3 T_to_from = truth_at(stamp(e.to)) * truth_at(stamp(e.from)).Inverse();
    CHECK(internal::TranslationError(e.T_to_from, T_to_from) < 0.03);
    CHECK(e.T_to_from.Translation().norm() > 2.0);
    CHECK(e.covariance.allFinite());
  }
}

TEST_CASE("teach saves at any moment: the first vertex's submap is built from what arrived") {
  const auto d = LidarYardDrive(5, -12.0, -3.0, 0.1, 6.0, 0.1);
  auto teach = Teach::Create(OdometryConfig::Lidar(), TeachConfig::Lidar(), {"lidar", d.T_robot_sensor});
  REQUIRE(teach.ok());
  const auto dir = testing::FreshTestDir("teach_save") / "map";
  CHECK_FALSE(teach->Save(dir).ok());  // nothing yet
  REQUIRE(teach->Push(d.scans[0].features).ok());
  REQUIRE(teach->Push(d.scans[1].features).ok());
  CHECK(teach->graph().vertex(0).submap.empty());  // still collecting its 3 scans
  const map::PoseGraph two = teach->Snapshot();
  REQUIRE(two.num_vertices() == 1);
  const size_t two_scans = two.vertex(0).submap.size();
  CHECK(two_scans > 0);
  REQUIRE(teach->Save(dir).ok());
  auto loaded = map::LoadMap(dir);
  REQUIRE_MESSAGE(loaded.ok(), loaded.error().message);
  CHECK(loaded->num_vertices() == 1);
  CHECK(loaded->vertex(0).submap.size() == two_scans);
  for (size_t i = 2; i < 5; ++i) REQUIRE(teach->Push(d.scans[i].features).ok());
  CHECK(teach->graph().vertex(0).submap.size() > two_scans);  // three scans now
}

TEST_CASE("teach refuses bad settings and passes odometry errors on unchanged") {
  TeachConfig bad = TeachConfig::Lidar();
  bad.submap.num_scans = 0;
  CHECK_FALSE(Teach::Create(OdometryConfig::Lidar(), bad, {"lidar", geometry::SE3()}).ok());
  CHECK_FALSE(
      Teach::Create(OdometryConfig::Lidar(), TeachConfig::Lidar(), {"sonar", geometry::SE3()}).ok());
  const auto d = LidarYardDrive(3, -12.0, -3.0, 0.1, 6.0, 0.1);
  auto teach = Teach::Create(OdometryConfig::Lidar(), TeachConfig::Lidar(), {"lidar", d.T_robot_sensor});
  REQUIRE(teach.ok());
  REQUIRE(teach->Push(d.scans[0].features).ok());
  REQUIRE(teach->Push(d.scans[1].features).ok());
  auto twice = teach->Push(d.scans[1].features);
  REQUIRE_FALSE(twice.ok());
  CHECK(twice.error().message.find("teach: odometry") == 0);
  CHECK(teach->odometry().num_scans() == 2);
  CHECK(teach->graph().num_vertices() == 1);
}

TEST_CASE("teach will not save a map most of whose scans were not registered") {
  const auto d = LidarYardDrive(8, -12.0, -3.0, 0.1, 6.0, 0.1);
  auto teach = Teach::Create(OdometryConfig::Lidar(), TeachConfig::Lidar(), {"lidar", d.T_robot_sensor});
  REQUIRE(teach.ok());
  REQUIRE(teach->Push(d.scans[0].features).ok());
  for (size_t i = 1; i < d.scans.size(); ++i) {
    cloud::PointCloud scan = d.scans[i].features;
    if (i % 2 == 0) scan.points.clear();  // nothing to register: carried on the prior
    REQUIRE(teach->Push(std::move(scan)).ok());
  }
  const auto dir = testing::FreshTestDir("teach_unregistered") / "map";
  const Status saved = teach->Save(dir);
  REQUIRE_FALSE(saved.ok());
  CHECK(saved.error().message.find("registered only 4 of 7 scans") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir));
}

}  // namespace
}  // namespace whiteout::pipeline
