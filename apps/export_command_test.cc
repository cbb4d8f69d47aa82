#include <doctest/doctest.h>
#include <open3d/geometry/LineSet.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/io/LineSetIO.h>
#include <open3d/io/PointCloudIO.h>

#include <string>
#include <vector>

#include "core/map/map_io.h"
#include "eval/odometry_file.h"
#include "tests/support/shared_data.h"
#include "tests/support/test_dir.h"

namespace whiteout::apps {
int RunExportCommand(int argc, char** argv);
namespace {

namespace fs = std::filesystem;

int Run(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return RunExportCommand(static_cast<int>(argv.size()), argv.data());
}

cloud::PointCloud OnePoint(float x) {
  cloud::PointCloud c;
  cloud::CloudPoint p;
  p.position = Eigen::Vector3f(x, 0, 0);
  c.points.push_back(p);
  return c;
}

TEST_CASE("export map places every submap in the first vertex's frame and writes PLY") {
  const fs::path dir = testing::FreshTestDir("export_map");
  map::PoseGraph graph;
  graph.SetSensor({"lidar", geometry::SE3()});
  graph.AddVertex(map::kTeachRun, 1000, OnePoint(1.0f));
  graph.AddVertex(map::kTeachRun, 2000, OnePoint(1.0f));
  // Vertex 1 sits 10 m ahead of vertex 0: T_10 maps frame 0 into frame 1 (x - 10).
  const geometry::SE3 T_10(geometry::SO3(), Eigen::Vector3d(-10, 0, 0));
  REQUIRE(graph.AddEdge({0, 1, map::EdgeKind::kTemporal, T_10,
                         1e-4 * geometry::Matrix6d::Identity()}).ok());
  REQUIRE(map::SaveMap(graph, dir / "map").ok());
  const fs::path out = dir / "map.ply";
  REQUIRE(Run({"export", "map", "--map", (dir / "map").string(), "--out", out.string()}) == 0);
  open3d::geometry::PointCloud pcd;
  REQUIRE(open3d::io::ReadPointCloud(out.string(), pcd));
  REQUIRE(pcd.points_.size() == 2);
  CHECK(pcd.points_[0].x() == doctest::Approx(1.0));
  CHECK(pcd.points_[1].x() == doctest::Approx(11.0));
}

TEST_CASE("export trajectory writes the odometry path as a PLY line set") {
  const fs::path dir = testing::FreshTestDir("export_traj");
  std::vector<eval::StampedPose> poses;
  for (int i = 0; i < 5; ++i)
    poses.push_back({1000 * (i + 1), geometry::SE3(geometry::SO3(), Eigen::Vector3d(-2.0 * i, 0, 0))});
  REQUIRE(eval::WriteOdometryFile(dir / "seq.txt", poses).ok());
  REQUIRE(Run({"export", "trajectory", "--pred", (dir / "seq.txt").string(), "--out",
               (dir / "path.ply").string()}) == 0);
  open3d::geometry::LineSet lines;
  REQUIRE(open3d::io::ReadLineSet((dir / "path.ply").string(), lines));
  CHECK(lines.points_.size() == 5);
  CHECK(lines.lines_.size() == 4);
  CHECK(lines.points_[4].x() == doctest::Approx(8.0));  // inv(T_vi) positions
}

TEST_CASE("export scan reads any dataset folder: RADIATE's radar targets and lidar sweep") {
  const fs::path dir = testing::FreshTestDir("export_radiate");
  const std::string radiate = testing::SharedDataPath("radiate-fog").string();
  for (const std::string sensor : {"radar", "lidar"}) {
    CAPTURE(sensor);
    const fs::path out = dir / (sensor + ".ply");
    REQUIRE(Run({"export", "scan", "--sequence", radiate, "--sensor", sensor, "--index", "1", "--out",
                 out.string()}) == 0);
    open3d::geometry::PointCloud pcd;
    REQUIRE(open3d::io::ReadPointCloud(out.string(), pcd));
    // The fog scans: some 600-2,000 radar targets, ~20,000 lidar points.
    CHECK(pcd.points_.size() > (sensor == "radar" ? 300u : 10000u));
    double far = 0;
    for (const auto& p : pcd.points_) far = std::max(far, p.head<2>().norm());
    CHECK(far > 20.0);
    CHECK(far < (sensor == "radar" ? 101.0 : 120.0));
  }
  CHECK(Run({"export", "scan", "--sequence", radiate, "--sensor", "radar", "--index", "10", "--out",
             (dir / "none.ply").string()}) == 1);  // 10 radar frames: 0-9
}

TEST_CASE("export of a missing map fails and writes nothing") {
  const fs::path dir = testing::FreshTestDir("export_missing");
  CHECK(Run({"export", "map", "--map", (dir / "none").string(), "--out",
             (dir / "x.ply").string()}) == 1);
  CHECK(!fs::exists(dir / "x.ply"));
  CHECK(Run({"export", "cloud", "--out", (dir / "x.ply").string()}) == 2);
}

}  // namespace
}  // namespace whiteout::apps
