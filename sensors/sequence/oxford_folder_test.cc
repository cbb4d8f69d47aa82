#include "sensors/sequence/oxford_folder.h"

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <vector>

#include "sensors/boreas/calib_file.h"
#include "sensors/boreas/radar_png.h"
#include "sensors/sequence/open_sequence.h"
#include "tests/support/test_dir.h"

namespace whiteout::sensors {
namespace {

namespace fs = std::filesystem;
using testing::Contains;

// A folder written to the dataset's spec: one radar scan, one planar velodyne sweep.
fs::path MakeOxford(const char* name, int radar_rows = 400) {
  const fs::path dir = testing::FreshTestDir(name) / "2019-01-10-11-46-21-radar-oxford-10k";
  boreas::RadarScan radar;
  radar.stamp_us = 1547131046353776;
  radar.num_bins = 3768;
  for (int a = 0; a < radar_rows; ++a) {
    radar.azimuth_times_us.push_back(radar.stamp_us + (a - 199) * 625);
    radar.encoder.push_back(uint16_t(14 * a));
    radar.valid.push_back(255);
  }
  radar.power.assign(size_t(radar_rows) * 3768, 30);
  REQUIRE(boreas::WriteRadarPng(radar, dir / "radar").ok());
  std::ofstream(dir / "radar.timestamps") << radar.stamp_us << " 1\n";
  const int n = 3000;
  std::vector<float> planar(size_t(4) * n);
  for (int i = 0; i < n; ++i) {
    const double az = 1.0 - 2 * std::numbers::pi * i / n;
    planar[i] = float(6 * std::cos(az));
    planar[n + i] = float(6 * std::sin(az));
    planar[2 * n + i] = -1.5f;
    planar[3 * n + i] = 40.0f;
  }
  fs::create_directories(dir / "velodyne_left");
  std::ofstream(dir / "velodyne_left/1547131046400000.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(planar.data()), std::streamsize(planar.size() * 4));
  REQUIRE(boreas::WriteTransform(geometry::SE3(geometry::SO3(), Eigen::Vector3d(-0.3, 0, 2.0)),
                                 dir / "calib/T_vehicle_lidar.txt").ok());
  REQUIRE(boreas::WriteTransform(geometry::SE3(geometry::SO3::RotX(M_PI), Eigen::Vector3d(0, 0, 2.2)),
                                 dir / "calib/T_vehicle_radar.txt").ok());
  return dir;
}

TEST_CASE("an Oxford Radar RobotCar folder written to spec reads as a Sequence") {
  const fs::path dir = MakeOxford("oxford_ok");
  auto opened = OpenSequenceDescribed(dir);
  REQUIRE_MESSAGE(opened.ok(), opened.error().message);
  CHECK(opened->layout == DatasetLayout::kOxford);
  CHECK(Contains(opened->radar_model, "3768 bins x 0.0438 m"));
  const Sequence& s = *opened->sequence;
  REQUIRE(s.FrameTimes(Sensor::kRadar).size() == 1);
  REQUIRE(s.FrameTimes(Sensor::kLidar).size() == 1);
  auto radar = s.Radar(0);
  REQUIRE_MESSAGE(radar.ok(), radar.error().message);
  CHECK(radar->resolution_m == 0.0438);
  CHECK(radar->range_offset_m == 0.0);
  auto lidar = s.Lidar(0);
  REQUIRE_MESSAGE(lidar.ok(), lidar.error().message);
  CHECK(lidar->points.size() == 3000);
  CHECK(lidar->points[7].x == doctest::Approx(6 * std::cos(1.0 - 2 * std::numbers::pi * 7 / 3000)));
  CHECK(lidar->points.front().t == doctest::Approx(-0.1));
  // Radar z down, 0.2 m below the lidar.
  const auto& c = s.Calibration();
  CHECK(c.T_radar_lidar.Translation().z() == doctest::Approx(0.2));
}

TEST_CASE("Oxford folder errors name the file") {
  SUBCASE("a missing extrinsic says which file to add") {
    const fs::path dir = MakeOxford("oxford_no_calib");
    fs::remove(dir / "calib/T_vehicle_radar.txt");
    auto seq = OxfordFolder::Open(dir);
    REQUIRE_FALSE(seq.ok());
    CHECK(Contains(seq.error().message, "calib/T_vehicle_radar.txt: missing; add it"));
  }
  SUBCASE("a radar scan with missing azimuth rows") {
    const fs::path dir = MakeOxford("oxford_rows", 399);
    auto seq = OxfordFolder::Open(dir);
    REQUIRE(seq.ok());
    auto scan = (*seq)->Radar(0);
    REQUIRE_FALSE(scan.ok());
    CHECK(Contains(scan.error().message, "1547131046353776.png: 399 azimuth rows"));
  }
}

}  // namespace
}  // namespace whiteout::sensors
