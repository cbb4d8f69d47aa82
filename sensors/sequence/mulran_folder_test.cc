#include "sensors/sequence/mulran_folder.h"

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <vector>

#include "sensors/boreas/calib_file.h"
#include "sensors/mulran/mulran_polar_png.h"
#include "sensors/sequence/open_sequence.h"
#include "tests/support/test_dir.h"

namespace whiteout::sensors {
namespace {

namespace fs = std::filesystem;
using testing::Contains;

constexpr int64_t kRadarNs = 1567410201812840928, kLidarNs = 1567410201900000000;

// A folder written to the dataset's spec: one polar image, one Ouster sweep, poses.
fs::path MakeMulran(const char* name, int radar_cols = 400) {
  const fs::path dir = testing::FreshTestDir(name) / "KAIST01";
  boreas::RadarScan radar;
  radar.num_bins = 3360;
  radar.azimuth_times_us.assign(radar_cols, 0);
  radar.power.assign(size_t(radar_cols) * 3360, 20);
  REQUIRE(mulran::WriteMulranPolarPng(radar, dir / "sensor_data/radar/polar" / (std::to_string(kRadarNs) + ".png")).ok());
  const int n = 2048;
  std::vector<float> xyzi;
  for (int i = 0; i < n; ++i) {
    const double az = 0.5 - 2 * std::numbers::pi * i / n;  // clockwise from the first point
    xyzi.insert(xyzi.end(), {float(8 * std::cos(az)), float(8 * std::sin(az)), -1.7f, 300.0f});
  }
  fs::create_directories(dir / "sensor_data/Ouster");
  std::ofstream(dir / "sensor_data/Ouster" / (std::to_string(kLidarNs) + ".bin"), std::ios::binary)
      .write(reinterpret_cast<const char*>(xyzi.data()), std::streamsize(xyzi.size() * 4));
  std::ofstream(dir / "global_pose.csv") << "1567410201000000000,1,0,0,100,0,1,0,200,0,0,1,5\n"
                                         << "1567410202000000000,1,0,0,110,0,1,0,200,0,0,1,5\n";
  return dir;
}

TEST_CASE("a MulRan folder written to spec reads as a Sequence") {
  const fs::path dir = MakeMulran("mulran_ok");
  auto opened = OpenSequenceDescribed(dir);
  REQUIRE_MESSAGE(opened.ok(), opened.error().message);
  CHECK(opened->layout == DatasetLayout::kMulran);
  CHECK(Contains(opened->radar_model, "3360 bins x 0.05952 m"));
  // No calib/: MulRan's published extrinsics, said so.
  REQUIRE(opened->warnings.size() == 2);
  CHECK(Contains(opened->warnings[0], "calib/T_base_lidar.txt absent"));
  const Sequence& s = *opened->sequence;
  REQUIRE(s.FrameTimes(Sensor::kRadar).size() == 1);
  CHECK(s.FrameTimes(Sensor::kRadar)[0] == 1567410201812841);
  REQUIRE(s.FrameTimes(Sensor::kLidar).size() == 1);
  auto radar = s.Radar(0);
  REQUIRE_MESSAGE(radar.ok(), radar.error().message);
  CHECK(radar->resolution_m == 0.05952);
  CHECK(radar->num_azimuths() == 400);
  auto lidar = s.Lidar(0);
  REQUIRE_MESSAGE(lidar.ok(), lidar.error().message);
  CHECK(lidar->points.size() == 2048);
  CHECK(lidar->points.front().t == doctest::Approx(0.0));  // stamp = start of the sweep
  CHECK(lidar->points.back().t == doctest::Approx(0.1).epsilon(0.01));
  // The radar 0.17 m above the lidar, its z down: the lidar at +0.17 m in the radar frame.
  const auto& c = s.Calibration();
  CHECK(c.T_radar_lidar.Translation().z() == doctest::Approx(1.97 - 1.8047).epsilon(1e-3));
  CHECK(c.T_radar_lidar.Rotation().Matrix()(2, 2) == doctest::Approx(-1.0).epsilon(1e-6));
  // Ground truth: the base pose at the frame's time composed with the extrinsic.
  auto gt = s.GroundTruth(Sensor::kLidar);
  REQUIRE(gt.size() == 1);
  CHECK(gt[0].T_enu_sensor.Translation().x() == doctest::Approx(109.0 + 1.7042).epsilon(1e-6));
  CHECK(s.GroundTruth(Sensor::kRadar).size() == 1);
}

TEST_CASE("MulRan calib files override the published extrinsics; errors name the file") {
  SUBCASE("a calib file is used") {
    const fs::path dir = MakeMulran("mulran_calib");
    REQUIRE(boreas::WriteTransform(geometry::SE3(geometry::SO3(), Eigen::Vector3d(1, 0, 2)),
                                   dir / "calib/T_base_lidar.txt").ok());
    REQUIRE(boreas::WriteTransform(geometry::SE3(geometry::SO3::RotX(M_PI), Eigen::Vector3d(1, 0, 2.5)),
                                   dir / "calib/T_base_radar.txt").ok());
    auto s = MulranFolder::Open(dir);
    REQUIRE_MESSAGE(s.ok(), s.error().message);
    CHECK((*s)->Warnings().empty());
    CHECK((*s)->Calibration().T_radar_lidar.Translation().z() == doctest::Approx(0.5));
  }
  SUBCASE("a corrupt calib file") {
    const fs::path dir = MakeMulran("mulran_bad_calib");
    fs::create_directories(dir / "calib");
    std::ofstream(dir / "calib/T_base_radar.txt") << "1 0 0\n";
    auto s = MulranFolder::Open(dir);
    REQUIRE(!s.ok());
    CHECK(Contains(s.error().message, "T_base_radar.txt"));
  }
  SUBCASE("a bad global_pose.csv") {
    const fs::path dir = MakeMulran("mulran_bad_gt");
    std::ofstream(dir / "global_pose.csv") << "1567410201000000000,1,0,0\n";
    auto s = OpenSequence(dir);
    REQUIRE(!s.ok());
    CHECK(Contains(s.error().message, "global_pose.csv:1"));
  }
  SUBCASE("a polar image with missing azimuths") {
    const fs::path dir = MakeMulran("mulran_short_radar", 399);
    auto s = OpenSequence(dir);
    REQUIRE(s.ok());
    auto radar = (*s)->Radar(0);
    REQUIRE(!radar.ok());
    CHECK(Contains(radar.error().message, std::to_string(kRadarNs) + ".png"));
  }
  SUBCASE("ground truth that does not span the frames is absent, with a warning") {
    const fs::path dir = MakeMulran("mulran_short_gt");
    std::ofstream(dir / "global_pose.csv") << "1567410201850000000,1,0,0,100,0,1,0,200,0,0,1,5\n"
                                           << "1567410202000000000,1,0,0,110,0,1,0,200,0,0,1,5\n";
    auto s = MulranFolder::Open(dir);
    REQUIRE(s.ok());
    CHECK((*s)->GroundTruth(Sensor::kRadar).empty());
    CHECK((*s)->GroundTruth(Sensor::kLidar).size() == 1);
    CHECK(Contains((*s)->Warnings().back(), "does not span every radar frame"));
  }
}

}  // namespace
}  // namespace whiteout::sensors
