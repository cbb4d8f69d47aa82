#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sensors/mulran/global_pose_csv.h"
#include "sensors/mulran/mulran_polar_png.h"
#include "tests/support/test_dir.h"

namespace whiteout::mulran {
namespace {

namespace fs = std::filesystem;
using testing::Contains;

// A polar image written to MulRan's layout: 3360 range rows x 400 azimuth columns.
fs::path WritePolar(const fs::path& dir, int rows, int cols, int type = CV_8UC1) {
  fs::create_directories(dir);
  cv::Mat img(rows, cols, type, cv::Scalar::all(0));
  if (type == CV_8UC1)
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) img.at<uint8_t>(r, c) = uint8_t((r + 3 * c) % 251);
  const fs::path p = dir / "1567410201812840928.png";
  REQUIRE(cv::imwrite(p.string(), img));
  return p;
}

TEST_CASE("a MulRan polar image reads as range rows x azimuth columns, evenly spaced") {
  const fs::path png = WritePolar(testing::FreshTestDir("mulran_polar_ok"), 3360, 400);
  const sensors::RadarModel model = sensors::MulranRadarModel();
  const int64_t stamp_us = 1567410201812841;
  auto scan = ReadMulranPolarPng(png, stamp_us, model);
  REQUIRE_MESSAGE(scan.ok(), scan.error().message);
  CHECK(scan->num_azimuths() == 400);
  CHECK(scan->num_bins == 3360);
  CHECK(scan->resolution_m == 0.05952);
  // Column c of the image is azimuth c; row r its bin r.
  CHECK(scan->Row(7)[100] == uint8_t((100 + 3 * 7) % 251));
  CHECK(scan->Row(399)[3359] == uint8_t((3359 + 3 * 399) % 251));
  CHECK(scan->azimuths_rad[100] == doctest::Approx(std::numbers::pi / 2));
  CHECK(scan->encoder[100] == 1400);
  CHECK(scan->azimuth_times_us[199] == stamp_us);
  CHECK(scan->azimuth_times_us[200] - scan->azimuth_times_us[199] == 625);

  // The writer's layout is the reader's.
  const fs::path again = png.parent_path() / "again.png";
  REQUIRE(WriteMulranPolarPng(*scan, again).ok());
  auto back = ReadMulranPolarPng(again, stamp_us, model);
  REQUIRE(back.ok());
  CHECK(back->power == scan->power);
}

TEST_CASE("a polar image that is not the declared sensor's is an error naming the file") {
  const fs::path dir = testing::FreshTestDir("mulran_polar_bad");
  SUBCASE("Oxford-style transposed rows") {
    const fs::path png = WritePolar(dir, 400, 3360);
    auto scan = ReadMulranPolarPng(png, 1, sensors::MulranRadarModel());
    REQUIRE(!scan.ok());
    CHECK(Contains(scan.error().message, png.string()));
    CHECK(Contains(scan.error().message, "3360 rows (range bins) x 400 columns"));
  }
  SUBCASE("colour") {
    const fs::path png = WritePolar(dir, 3360, 400, CV_8UC3);
    auto scan = ReadMulranPolarPng(png, 1, sensors::MulranRadarModel());
    REQUIRE(!scan.ok());
    CHECK(Contains(scan.error().message, "8-bit single-channel"));
  }
  SUBCASE("not a PNG") {
    std::ofstream(dir / "1.png") << "not an image";
    auto scan = ReadMulranPolarPng(dir / "1.png", 1, sensors::MulranRadarModel());
    REQUIRE(!scan.ok());
    CHECK(Contains(scan.error().message, (dir / "1.png").string()));
  }
}

TEST_CASE("global_pose.csv: 13 fields a line, interpolated on SE(3)") {
  const fs::path dir = testing::FreshTestDir("mulran_gt");
  const double c = std::cos(0.2), s = std::sin(0.2);
  std::ofstream(dir / "global_pose.csv")
      << "1000000000,1,0,0,10,0,1,0,20,0,0,1,0\n"
      << "2000000000," << c << "," << -s << ",0,12," << s << "," << c << ",0,20,0,0,1,0\n";
  auto poses = ReadGlobalPoseCsv(dir / "global_pose.csv");
  REQUIRE_MESSAGE(poses.ok(), poses.error().message);
  REQUIRE(poses->size() == 2);
  CHECK((*poses)[1].T_world_base.Translation().x() == doctest::Approx(12));
  auto mid = InterpolateGlobalPose(*poses, 1500000000);
  REQUIRE(mid);
  CHECK(mid->Rotation().Log().z() == doctest::Approx(0.1));
  CHECK(mid->Translation().y() == doctest::Approx(20.0).epsilon(0.01));  // a screw motion, not a line
  CHECK(!InterpolateGlobalPose(*poses, 999999999));
  CHECK(!InterpolateGlobalPose(*poses, 1500000000, 100));  // rows too far apart

  SUBCASE("errors name the file and line") {
    for (const char* bad : {"1,1,0,0,10,0,1,0,20,0,0,1\n", "1,2,0,0,10,0,1,0,20,0,0,1,0\n",
                            "1,1,0,0,x,0,1,0,20,0,0,1,0\n", "5,1,0,0,0,0,1,0,0,0,0,1,0\n4,1,0,0,0,0,1,0,0,0,0,1,0\n"}) {
      std::ofstream(dir / "bad.csv") << bad;
      auto r = ReadGlobalPoseCsv(dir / "bad.csv");
      REQUIRE(!r.ok());
      CHECK(Contains(r.error().message, (dir / "bad.csv").string() + ":"));
    }
    std::ofstream(dir / "empty.csv") << "\n";
    CHECK(!ReadGlobalPoseCsv(dir / "empty.csv").ok());
  }
}

}  // namespace
}  // namespace whiteout::mulran
