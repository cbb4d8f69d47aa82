#include "sensors/boreas/calib_file.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "tests/support/shared_data.h"
#include "tests/support/test_dir.h"

namespace whiteout::boreas {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const char* name) { return testing::FreshTestDir(name); }

using testing::Contains;

TEST_CASE("real calibration files read: T_radar_lidar flips z, 0.21 m offset") {
  const auto T_radar_lidar = ReadTransform(testing::SharedDataPath("boreas-calib/T_radar_lidar.txt"));
  REQUIRE(T_radar_lidar.ok());
  CHECK(T_radar_lidar->Rotation().Matrix()(2, 2) == doctest::Approx(-1.0));
  CHECK(T_radar_lidar->Translation().z() == doctest::Approx(0.21));
  // The lidar's up axis is the radar's down axis.
  CHECK((T_radar_lidar->Rotation() * Eigen::Vector3d::UnitZ()).z() == doctest::Approx(-1.0));
  // Rounded to 4 digits in the published file: still accepted, and projected to SO(3).
  const auto T_camera_lidar =
      ReadTransform(testing::SharedDataPath("boreas-calib/T_camera_lidar.txt"));
  REQUIRE(T_camera_lidar.ok());
  const Eigen::Matrix3d C = T_camera_lidar->Rotation().Matrix();
  CHECK((C.transpose() * C - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK(T_camera_lidar->Translation().z() == doctest::Approx(-0.9009));
  // P_camera is a 4x4 too, but not rigid.
  const auto P = ReadMatrix4(testing::SharedDataPath("boreas-calib/P_camera.txt"));
  REQUIRE(P.ok());
  CHECK((*P)(0, 0) == 1460.98);
  CHECK((*P)(1, 2) == 1035.08);

  const auto calib =
      ReadCalibration(testing::SharedDataPath("boreas-gt/boreas-2021-08-05-13-34"));
  REQUIRE(calib.ok());
  CHECK_FALSE(calib->has_radar_lidar);
  CHECK(calib->T_applanix_lidar.Translation().x() == doctest::Approx(0.02491541951894760132));
  CHECK(calib->T_applanix_lidar.Translation().z() == doctest::Approx(0.3160137534141540527));
}

TEST_CASE("4x4 write then read is exact; calibration round trip") {
  const fs::path dir = TempDir("calib_roundtrip");
  Eigen::Matrix4d m;
  m << 0.7353640198707580566, -0.6776720285415649414, 0.0, 0.02491541951894760132,  //
      0.6776720285415649414, 0.7353640198707580566, 1.0 / 3.0, -1e-300,             //
      -6.776719819754362106e-04, 1e300, 1.0, 0.3160137534141540527,                 //
      0, 0, 0, 1;
  REQUIRE(WriteMatrix4(m, dir / "m.txt").ok());
  const auto back = ReadMatrix4(dir / "m.txt");
  REQUIRE(back.ok());
  CHECK(*back == m);

  Calibration calib;
  calib.T_applanix_lidar =
      geometry::SE3(geometry::SO3::RotZ(0.75), Eigen::Vector3d(0.0249, -0.0134, 0.316));
  calib.T_radar_lidar =
      geometry::SE3(geometry::SO3::RotX(M_PI) * geometry::SO3::RotZ(0.04), Eigen::Vector3d(0, 0, 0.21));
  calib.has_radar_lidar = true;
  REQUIRE(WriteCalibration(calib, dir / "seq").ok());
  const auto read = ReadCalibration(dir / "seq");
  REQUIRE(read.ok());
  CHECK(read->has_radar_lidar);
  // The matrices on disk are the exact doubles; the SE3 read back is re-projected onto
  // SO(3), which moves an already orthonormal rotation by at most a few ulps.
  CHECK(*ReadMatrix4(dir / "seq/calib/T_radar_lidar.txt") == calib.T_radar_lidar.Matrix());
  CHECK((read->T_applanix_lidar.Matrix() - calib.T_applanix_lidar.Matrix()).cwiseAbs().maxCoeff() < 1e-15);
  CHECK((read->T_radar_lidar.Matrix() - calib.T_radar_lidar.Matrix()).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(read->T_applanix_lidar.Translation() == calib.T_applanix_lidar.Translation());
}

TEST_CASE("missing calib file is an error naming it") {
  const fs::path dir = TempDir("calib_missing");
  fs::create_directories(dir / "seq/calib");
  auto r = ReadCalibration(dir / "seq");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "calib/T_applanix_lidar.txt: missing calibration file"));
  // T_radar_lidar is optional.
  REQUIRE(WriteTransform(geometry::SE3(), dir / "seq/calib/T_applanix_lidar.txt").ok());
  r = ReadCalibration(dir / "seq");
  REQUIRE(r.ok());
  CHECK_FALSE(r->has_radar_lidar);
}

TEST_CASE("bad 4x4 files name the file and the problem") {
  const fs::path dir = TempDir("calib_bad");
  auto check = [&](const char* name, const std::string& text, const std::string& problem) {
    std::ofstream(dir / name) << text;
    const auto r = ReadTransform(dir / name);
    CAPTURE(name);
    REQUIRE_FALSE(r.ok());
    CHECK(Contains(r.error().message, name));
    CHECK(Contains(r.error().message, problem));
  };
  check("short.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n", "found 12 numbers, expected 16");
  check("long.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1 5\n", "more than 16 numbers");
  check("word.txt", "1 0 0 0\n0 1 x 0\n0 0 1 0\n0 0 0 1\n", "entry 7 'x' is not a number");
  check("empty.txt", "\n", "empty file");
  check("bottom.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 1 1\n", "bottom row is not 0 0 0 1");
  check("scaled.txt", "2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n", "not a rotation");
  check("mirror.txt", "1 0 0 0\n0 1 0 0\n0 0 -1 0\n0 0 0 1\n", "not a rotation");
  check("far.txt", "1 0 0 1e308\n0 1 0 0\n0 0 1 0\n0 0 0 1\n",
        "beyond the 100 m between two sensors on one vehicle");
}

}  // namespace
}  // namespace whiteout::boreas
