#include "sensors/radiate/radiate_folder.h"

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>

#include "sensors/radiate/radiate_lidar_csv.h"
#include "tests/support/shared_data.h"
#include "tests/support/test_dir.h"

namespace whiteout::radiate {
namespace {

namespace fs = std::filesystem;
using testing::Contains;

TEST_CASE("the real RADIATE fog folder opens as a Sequence with both sensors") {
  auto seq = RadiateFolder::Open(testing::SharedDataPath("radiate-fog"));
  if (!seq.ok()) FAIL(seq.error().message);
  const sensors::Sequence& s = **seq;
  CHECK(s.Name() == "radiate-fog");
  REQUIRE(s.FrameTimes(sensors::Sensor::kRadar).size() == 10);
  REQUIRE(s.FrameTimes(sensors::Sensor::kLidar).size() == 21);
  CHECK(s.FrameTimes(sensors::Sensor::kLidar)[0] == 1574859771700975);
  CHECK(s.GroundTruth(sensors::Sensor::kLidar).empty());
  CHECK(Contains((*seq)->RadarModel().source, "RADIATE default"));

  const auto radar = s.Radar(0);
  REQUIRE(radar.ok());
  CHECK(radar->resolution_m == 0.173611);
  CHECK(radar->num_bins == 576);

  const auto lidar = s.Lidar(20);
  REQUIRE(lidar.ok());
  CHECK(lidar->points.size() > 15000);
  float t_min = 1, t_max = -1;
  for (const auto& p : lidar->points) {
    REQUIRE(p.laser_id >= 0);
    REQUIRE(p.laser_id < 32);
    t_min = std::min(t_min, p.t);
    t_max = std::max(t_max, p.t);
  }
  // Stamp at the end of the sweep: times cover the 0.1 s before it.
  CHECK(t_min == doctest::Approx(-0.1).epsilon(0.02));
  CHECK(t_max <= 0.0f);
  CHECK(t_max > -0.01f);

  // The extrinsic: lidar +y (forward) is radar +x (forward); lidar z up is radar z down;
  // the lidar sits 0.6 m ahead and 0.25 m above the radar (default-calib.yaml).
  const auto& c = s.Calibration();
  REQUIRE(c.has_radar_lidar);
  const Eigen::Vector3d fwd = c.T_radar_lidar.Rotation() * Eigen::Vector3d(0, 1, 0);
  CHECK(fwd.x() == doctest::Approx(1.0).epsilon(1e-3));
  const Eigen::Vector3d up = c.T_radar_lidar.Rotation() * Eigen::Vector3d(0, 0, 1);
  CHECK(up.z() == doctest::Approx(-1.0).epsilon(1e-3));
  CHECK(c.T_radar_lidar.Translation().x() == doctest::Approx(0.6003));
  CHECK(c.T_radar_lidar.Translation().z() == doctest::Approx(-0.250012));
}

// A copy of the real folder's text files with one radar frame and one lidar sweep.
fs::path SmallCopy(const char* name) {
  const fs::path src = testing::SharedDataPath("radiate-fog");
  const fs::path dir = testing::FreshTestDir(name) / "fog";
  fs::create_directories(dir / "Navtech_Polar");
  fs::create_directories(dir / "velo_lidar");
  fs::copy_file(src / "default-calib.yaml", dir / "default-calib.yaml");
  fs::copy_file(src / "Navtech_Polar/000001.png", dir / "Navtech_Polar/000001.png");
  fs::copy_file(src / "velo_lidar/000018.csv", dir / "velo_lidar/000018.csv");
  std::ofstream(dir / "Navtech_Polar.txt") << "Frame: 000001 Time: 1574859771.744660272\n";
  std::ofstream(dir / "velo_lidar.txt") << "Frame: 000018 Time: 1574859771.700975000\n";
  return dir;
}

TEST_CASE("RADIATE folder errors name the file") {
  SUBCASE("missing calibration says which file to add") {
    const fs::path dir = SmallCopy("radiate_no_calib");
    fs::remove(dir / "default-calib.yaml");
    auto seq = RadiateFolder::Open(dir);
    REQUIRE_FALSE(seq.ok());
    CHECK(Contains(seq.error().message, "default-calib.yaml: missing"));
  }
  SUBCASE("a bad calibration key") {
    const fs::path dir = SmallCopy("radiate_bad_calib");
    std::ofstream(dir / "default-calib.yaml") << "lidar_calib:\n  T: [1, 2]\n  R: [0, 0, 0]\n";
    auto seq = RadiateFolder::Open(dir);
    REQUIRE_FALSE(seq.ok());
    CHECK(Contains(seq.error().message, "default-calib.yaml: lidar_calib.T: expected three numbers"));
  }
  SUBCASE("a lidar CSV truncated on a line boundary") {
    const fs::path dir = SmallCopy("radiate_cut_csv");
    std::ifstream in(dir / "velo_lidar/000018.csv");
    std::string line, head;
    for (int i = 0; i < 1000 && std::getline(in, line); ++i) head += line + "\n";
    in.close();
    std::ofstream(dir / "velo_lidar/000018.csv") << head;
    auto seq = RadiateFolder::Open(dir);
    REQUIRE(seq.ok());
    auto scan = (*seq)->Lidar(0);
    REQUIRE_FALSE(scan.ok());
    CHECK(Contains(scan.error().message, "000018.csv"));
    CHECK(Contains(scan.error().message, "cut short"));
    CHECK((*seq)->Radar(0).ok());
  }
  SUBCASE("a bad lidar line, a ring outside the HDL-32E") {
    const fs::path dir = SmallCopy("radiate_bad_csv");
    std::ofstream(dir / "velo_lidar/000018.csv", std::ios::app) << "1,2,3\n";
    auto seq = RadiateFolder::Open(dir);
    REQUIRE(seq.ok());
    auto scan = (*seq)->Lidar(0);
    REQUIRE_FALSE(scan.ok());
    CHECK(Contains(scan.error().message, "000018.csv:20266: 3 fields, want 5"));
    boreas::LidarScan ok;
    auto ring = ReadVeloCsv(dir / "velo_lidar/000018.csv", 0);
    CHECK_FALSE(ring.ok());
    std::ofstream(dir / "ring.csv") << "1,2,3,4,40\n";
    auto r = ReadVeloCsv(dir / "ring.csv", 0);
    REQUIRE_FALSE(r.ok());
    CHECK(Contains(r.error().message, "laser id 40"));
  }
  SUBCASE("a real lidar sweep with a point beyond the HDL-32E's range or an intensity of 4.9e6") {
    const fs::path dir = SmallCopy("radiate_far_point");
    const fs::path csv = dir / "velo_lidar/000018.csv";
    std::ifstream in(csv);
    const std::string sweep((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    REQUIRE(ReadVeloCsv(csv, 0).ok());
    std::ofstream(csv) << "-0.46426,-0.18852,-1e13,2,17\n" << sweep;
    auto far = ReadVeloCsv(csv, 0);
    REQUIRE_FALSE(far.ok());
    CHECK(Contains(far.error().message, "000018.csv: point 0: range 1e+13 m is beyond the 120 m"));
    std::ofstream(csv) << "-0.46426,-0.18852,-0.070422,4.9e6,17\n" << sweep;
    auto bright = ReadVeloCsv(csv, 0);
    REQUIRE_FALSE(bright.ok());
    CHECK(Contains(bright.error().message, "000018.csv: point 0: intensity 4.9e+06 outside 0..255"));
  }
  SUBCASE("a radar scan that is not RADIATE's size") {
    const fs::path dir = SmallCopy("radiate_bad_png");
    std::ofstream(dir / "sensors.yaml") << "radar:\n  resolution_m: 0.0438\n  azimuths: 400\n  range_bins: 3768\n";
    auto seq = RadiateFolder::Open(dir);
    REQUIRE(seq.ok());
    auto scan = (*seq)->Radar(0);
    REQUIRE_FALSE(scan.ok());
    CHECK(Contains(scan.error().message, "000001.png: 576 range bins"));
  }
}

}  // namespace
}  // namespace whiteout::radiate
