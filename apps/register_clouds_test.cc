#include "apps/register_clouds.h"

#include <doctest/doctest.h>

#include <fstream>
#include <string>
#include <vector>

#include "core/estimation/internal/synthetic_scene.h"
#include "sensors/formats/cloud_file.h"
#include "tests/support/test_dir.h"

namespace whiteout::apps {
int RunRegisterCommand(int argc, char** argv);

namespace {

using geometry::SE3;
using geometry::Vector6d;

// A static HDL-32-like sweep (32 beams, -30.7 to +10.7 degrees) of the synthetic yard from
// T_ks, written as a binary PLY in the sensor frame (points only: the command computes its
// own normals).
std::filesystem::path WriteSweep(const std::filesystem::path& path, const SE3& T_ks) {
  estimation::TrajectoryState a;
  a.t_s = 1.0;
  a.T_rk = T_ks.Inverse();
  estimation::TrajectoryState b = a;
  b.t_s = 1.1;
  estimation::internal::LidarModel hdl32;
  hdl32.num_beams = 32;
  hdl32.min_elevation_rad = -0.5353;
  hdl32.max_elevation_rad = 0.1862;
  const auto scan = estimation::internal::SimulateLidar(
      estimation::internal::SyntheticScene::Yard(), estimation::WnoaInterpolator(a, b), SE3(),
      1'050'000, hdl32);
  sensors::CloudFile f;
  for (const auto& p : scan.points) f.points.push_back(p.position.cast<double>());
  REQUIRE(sensors::WriteCloudPly(path, f).ok());
  return path;
}

int Run(std::vector<std::string> args) {
  args.insert(args.begin(), "register");
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  return RunRegisterCommand(static_cast<int>(argv.size()), argv.data());
}

TEST_CASE("register recovers a known transform between two PLY sweeps, both methods") {
  const auto dir = testing::FreshTestDir("register_clouds");
  const SE3 T_kA(geometry::SO3::RotZ(-0.2), Eigen::Vector3d(-3, 2, 1.8));
  const SE3 truth = SE3::Exp((Vector6d() << 1.1, -0.2, 0.01, 0.003, 0.002, 0.05).finished());
  RegisterOptions o;
  o.target = WriteSweep(dir / "a.ply", T_kA);
  o.source = WriteSweep(dir / "b.ply", T_kA * truth);
  // The start is the identity, 1.1 m and 3 degrees from the truth (the default use:
  // consecutive scans with no odometry guess).
  for (const auto cost : {estimation::RegistrationCost::kPointToPlane,
                          estimation::RegistrationCost::kPlaneToPlane}) {
    CAPTURE(static_cast<int>(cost));
    o.cost = cost;
    const auto r = RegisterCloudFiles(o);
    REQUIRE(r.ok());
    const Vector6d e = (r->registration.T_ts * truth.Inverse()).Log();
    CHECK(e.head<3>().norm() < 0.02);
    CHECK(e.tail<3>().norm() < 0.002);
    CHECK(r->source_features < r->source_points);
    CHECK(r->source_features > 1000);
  }

  SUBCASE("the command: exit 0 on success, 2 on bad options, 1 on a bad file") {
    CHECK(Run({"--source", o.source.string(), "--target", o.target.string(), "--method", "gicp"}) == 0);
    CHECK(Run({"--source", o.source.string(), "--target", o.target.string(), "--method", "icp"}) == 2);
    CHECK(Run({"--source", o.source.string(), "--target", o.target.string(), "--voxel", "0"}) == 2);
    CHECK(Run({"--source", o.source.string(), "--target", o.target.string(), "--threads", "0"}) == 2);
    std::ofstream(dir / "bad.ply") << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n";
    CHECK(Run({"--source", (dir / "bad.ply").string(), "--target", o.target.string()}) == 1);
  }
}

TEST_CASE("a bad file is an error naming the option and the file") {
  const auto dir = testing::FreshTestDir("register_clouds_bad");
  std::ofstream(dir / "t.xyz") << "1 2 3\n4 5\n";
  RegisterOptions o;
  o.source = dir / "missing.pcd";
  o.target = dir / "t.xyz";
  auto r = RegisterCloudFiles(o);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("--source") != std::string::npos);
  CHECK(r.error().message.find("missing.pcd") != std::string::npos);
  std::ofstream(dir / "s.xyz") << "1 2 3\n";
  o.source = dir / "s.xyz";
  r = RegisterCloudFiles(o);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("--target") != std::string::npos);
  CHECK(r.error().message.find("line 2") != std::string::npos);
}

}  // namespace
}  // namespace whiteout::apps
