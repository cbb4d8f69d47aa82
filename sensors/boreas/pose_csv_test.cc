#include "sensors/boreas/pose_csv.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/geometry/boreas_convention.h"
#include "tests/support/test_dir.h"

namespace whiteout::boreas {
namespace {

namespace fs = std::filesystem;

constexpr char kHeader[] =
    "GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,"
    "angvel_z,angvel_y,angvel_x\n";

fs::path TempDir(const char* name) { return testing::FreshTestDir(name); }

void WriteText(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

using testing::Contains;

TEST_CASE("pose CSV row: columns, microseconds, angular velocity order, Boreas attitude") {
  const fs::path dir = TempDir("pose_row");
  WriteText(dir / "lidar_poses.csv",
            std::string(kHeader) +
                "1628184886518266,623425.5,4848821.25,153.75,1.5,-2.5,0.125,0.01,-0.02,0.5,"
                "0.3,0.2,0.1\n");
  const auto poses = ReadPoseCsv(dir / "lidar_poses.csv");
  REQUIRE(poses.ok());
  REQUIRE(poses->size() == 1);
  const PoseRecord& p = (*poses)[0];
  CHECK(p.t_us == 1628184886518266);
  CHECK(p.T_enu_sensor.Translation() == Eigen::Vector3d(623425.5, 4848821.25, 153.75));
  CHECK(p.velocity_enu == Eigen::Vector3d(1.5, -2.5, 0.125));
  CHECK(p.angular_velocity_sensor == Eigen::Vector3d(0.1, 0.2, 0.3));  // x, y, z
  CHECK(p.roll_rad == 0.01);
  CHECK(p.pitch_rad == -0.02);
  CHECK(p.yaw_rad == 0.5);
  const Eigen::Matrix3d expected = geometry::BoreasR1(0.01) * geometry::BoreasR2(-0.02) *
                                   geometry::BoreasR3(0.5);
  CHECK((p.T_enu_sensor.Rotation().Matrix() - expected).norm() < 1e-15);
}

TEST_CASE("pose CSV in nanoseconds (19 digits) is detected and converted to microseconds") {
  const fs::path dir = TempDir("pose_ns");
  WriteText(dir / "radar_poses.csv",
            std::string(kHeader) +
                "1628184886551599081,1,2,3,0,0,0,0,0,0,0,0,0\n"
                "1628184886801550666,1,2,3,0,0,0,0,0,0,0,0,0\r\n\n");
  const auto poses = ReadPoseCsv(dir / "radar_poses.csv");
  REQUIRE(poses.ok());
  REQUIRE(poses->size() == 2);
  CHECK((*poses)[0].t_us == 1628184886551599);
  CHECK((*poses)[1].t_us == 1628184886801550);
  // A file that switches unit mid-way is an error naming the line.
  WriteText(dir / "mixed.csv", std::string(kHeader) +
                                   "1628184886551599081,1,2,3,0,0,0,0,0,0,0,0,0\n"
                                   "1628184886801550,1,2,3,0,0,0,0,0,0,0,0,0\n");
  const auto mixed = ReadPoseCsv(dir / "mixed.csv");
  REQUIRE_FALSE(mixed.ok());
  CHECK(Contains(mixed.error().message, "mixed.csv:3"));
  CHECK(Contains(mixed.error().message, "microseconds but the file's first row is in nanoseconds"));
}

TEST_CASE("pose CSV write then read is exact") {
  const fs::path dir = TempDir("pose_roundtrip");
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<PoseRecord> poses;
  for (int i = 0; i < 50; ++i) {
    PoseRecord p;
    p.t_us = 1628184886518266 + 100000 * i + i % 7;
    p.roll_rad = 0.05 * u(rng);
    p.pitch_rad = 0.05 * u(rng);
    p.yaw_rad = 3.0 * u(rng);
    p.T_enu_sensor = geometry::PoseFromBoreas(
        Eigen::Vector3d(623425.0 + i + u(rng), 4848821.0 + i + u(rng), 150 + u(rng)),
        p.roll_rad, p.pitch_rad, p.yaw_rad);
    p.velocity_enu = Eigen::Vector3d(10 * u(rng), 10 * u(rng), u(rng) * 1e-7);
    p.angular_velocity_sensor = Eigen::Vector3d(u(rng), u(rng) * 1e-300, u(rng));
    poses.push_back(p);
  }
  // A record made from a transform alone (as a simulator would) is also exact.
  poses.push_back(PoseRecordFromTransform(
      poses.back().t_us + 100000,
      geometry::SE3(geometry::SO3::Exp(Eigen::Vector3d(0.1, -0.2, 2.5)),
                    poses.back().T_enu_sensor.Translation() + Eigen::Vector3d(1.0 / 3.0, 2, 3)),
      Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, 0.5)));
  REQUIRE(WritePoseCsv(poses, dir / "camera_poses.csv").ok());
  const auto back = ReadPoseCsv(dir / "camera_poses.csv");
  REQUIRE(back.ok());
  REQUIRE(back->size() == poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    CAPTURE(i);
    const PoseRecord &a = poses[i], &b = (*back)[i];
    CHECK(a.t_us == b.t_us);
    CHECK(a.T_enu_sensor.Matrix() == b.T_enu_sensor.Matrix());
    CHECK(a.velocity_enu == b.velocity_enu);
    CHECK(a.angular_velocity_sensor == b.angular_velocity_sensor);
    CHECK(a.roll_rad == b.roll_rad);
    CHECK(a.pitch_rad == b.pitch_rad);
    CHECK(a.yaw_rad == b.yaw_rad);
  }
  // A transform whose stored angles were never filled in gets angles derived from it.
  PoseRecord bare;
  bare.t_us = 5;
  bare.T_enu_sensor = geometry::SE3(geometry::SO3::RotZ(0.7), Eigen::Vector3d(1, 2, 3));
  REQUIRE(WritePoseCsv(std::vector<PoseRecord>{bare}, dir / "bare.csv").ok());
  const auto bare_back = ReadPoseCsv(dir / "bare.csv");
  REQUIRE(bare_back.ok());
  CHECK(((*bare_back)[0].T_enu_sensor.Matrix() - bare.T_enu_sensor.Matrix()).norm() < 1e-14);
}

TEST_CASE("pose CSV with a missing column names the file, line and column") {
  const fs::path dir = TempDir("pose_missing");
  // Header without angvel_x.
  WriteText(dir / "no_col.csv",
            "GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,"
            "angvel_z,angvel_y\n1,1,2,3,0,0,0,0,0,0,0,0\n");
  auto r = ReadPoseCsv(dir / "no_col.csv");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "no_col.csv:1"));
  CHECK(Contains(r.error().message, "missing column 'angvel_x'"));
  // A row one field short.
  WriteText(dir / "short_row.csv", std::string(kHeader) +
                                       "1,1,2,3,0,0,0,0,0,0,0,0,0\n"
                                       "2,1,2,3,0,0,0,0,0,0,0,0\n");
  r = ReadPoseCsv(dir / "short_row.csv");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "short_row.csv:3"));
  CHECK(Contains(r.error().message, "row has 12 columns, expected 13"));
  CHECK(Contains(r.error().message, "angvel_x"));
  // Data without its header line.
  WriteText(dir / "headless.csv", "1,1,2,3,0,0,0,0,0,0,0,0,0\n");
  r = ReadPoseCsv(dir / "headless.csv");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "headless.csv:1: no header line"));
  // A misordered header is named too.
  WriteText(dir / "swapped.csv",
            "GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,"
            "angvel_x,angvel_y,angvel_z\n");
  r = ReadPoseCsv(dir / "swapped.csv");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "header column 11 is 'angvel_x', expected 'angvel_z'"));
}

TEST_CASE("pose CSV with a non-numeric field names the file, line and column") {
  const fs::path dir = TempDir("pose_nonnumeric");
  WriteText(dir / "lidar_poses.csv", std::string(kHeader) +
                                         "1,1,2,3,0,0,0,0,0,0,0,0,0\n"
                                         "2,1,2,3,0,0,0,0,abc,0,0,0,0\n");
  auto r = ReadPoseCsv(dir / "lidar_poses.csv");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "lidar_poses.csv:3: column 9 (pitch): 'abc' is not a number"));
  WriteText(dir / "t.csv", std::string(kHeader) + "16281848865x,1,2,3,0,0,0,0,0,0,0,0,0\n");
  r = ReadPoseCsv(dir / "t.csv");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "t.csv:2: column 1 (GPSTime): '16281848865x'"));
  WriteText(dir / "n.csv", std::string(kHeader) + "1,1,2,3,0,0,0,0,0,nan,0,0,0\n");
  r = ReadPoseCsv(dir / "n.csv");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "n.csv:2: column 10 (heading): 'nan' is not finite"));
  WriteText(dir / "e.csv", std::string(kHeader) + "1,1,2,3,0,,0,0,0,0,0,0,0\n");
  r = ReadPoseCsv(dir / "e.csv");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "e.csv:2: column 6 (vel_north): '' is not a number"));
}

TEST_CASE("empty pose CSV, header-only CSV, times going backwards") {
  const fs::path dir = TempDir("pose_empty");
  WriteText(dir / "empty.csv", "");
  auto r = ReadPoseCsv(dir / "empty.csv");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "empty.csv: empty file"));
  WriteText(dir / "header.csv", kHeader);
  r = ReadPoseCsv(dir / "header.csv");
  REQUIRE(r.ok());
  CHECK(r->empty());
  WriteText(dir / "back.csv", std::string(kHeader) +
                                  "100,1,2,3,0,0,0,0,0,0,0,0,0\n"
                                  "99,1,2,3,0,0,0,0,0,0,0,0,0\n");
  r = ReadPoseCsv(dir / "back.csv");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "back.csv:3"));
  CHECK(Contains(r.error().message, "does not increase"));
  r = ReadPoseCsv(dir / "missing.csv");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "missing.csv: file does not exist"));
}

TEST_CASE("pose CSV rows that no vehicle can produce name the file, line and column") {
  const fs::path dir = TempDir("pose_implausible");
  const std::string ok_row = "1000000,623425.5,4848821.25,153.75,1,0,0,0.01,-0.02,0.5,0,0,0\n";
  auto error_of = [&](const char* name, const std::string& rows) {
    WriteText(dir / name, std::string(kHeader) + rows);
    const auto r = ReadPoseCsv(dir / name);
    REQUIRE_FALSE(r.ok());
    return r.error().message;
  };
  // The easting 1e308 that made `whiteout sim` build a world without bound.
  std::string m = error_of("far.csv", ok_row + "1100000,1e308,4848821.25,153.75,1,0,0,0,0,0.5,0,0,0\n");
  CHECK(Contains(m, "far.csv:3: column 2 (easting): 1e+308 is beyond +-1e7 m"));
  m = error_of("roll.csv", ok_row + "1100000,623425.6,4848821.25,153.75,1,0,0,1e6,0,0.5,0,0,0\n");
  CHECK(Contains(m, "roll.csv:3: column 8 (roll): 1e+06 is outside [-2 pi, 2 pi] rad"));
  // One row 1000 m off: it used to cut the simulated window silently.
  m = error_of("jump.csv", ok_row + "1100000,624425.5,4848821.25,153.75,1,0,0,0,0,0.5,0,0,0\n");
  CHECK(Contains(m, "jump.csv:3: the position jumps 1000.000000 m in 0.100000 s"));
  m = error_of("alt.csv", "1000000,623425.5,4848821.25,1e5,1,0,0,0,0,0.5,0,0,0\n");
  CHECK(Contains(m, "alt.csv:2: column 4 (altitude)"));
  m = error_of("vel.csv", "1000000,623425.5,4848821.25,150,1e3,0,0,0,0,0.5,0,0,0\n");
  CHECK(Contains(m, "vel.csv:2: velocity"));
  m = error_of("rate.csv", "1000000,623425.5,4848821.25,150,1,0,0,0,0,0.5,0,0,50\n");
  CHECK(Contains(m, "rate.csv:2: column 13 (angvel_x)"));
}

}  // namespace
}  // namespace whiteout::boreas
