#include "sensors/boreas/radar_png.h"
#include "tests/support/test_dir.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

namespace whiteout::boreas {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const char* name) { return testing::FreshTestDir(name); }

using testing::Contains;

// A sweep shaped like a real one: M azimuths 625 us apart, stamp at azimuth M/2 - 1.
RadarScan RandomScan(int64_t first_us, int m, int bins, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  RadarScan scan;
  scan.num_bins = bins;
  for (int a = 0; a < m; ++a) {
    scan.azimuth_times_us.push_back(first_us + 625 * a);
    scan.encoder.push_back(static_cast<uint16_t>(a * 5600 / m));
    scan.valid.push_back(a == 3 ? 0 : 255);
  }
  scan.stamp_us = scan.azimuth_times_us[m / 2 - 1];
  for (int i = 0; i < m * bins; ++i) scan.power.push_back(static_cast<uint8_t>(byte(rng)));
  return scan;
}

void CheckSame(const RadarScan& a, const RadarScan& b) {
  CHECK(a.stamp_us == b.stamp_us);
  CHECK(a.num_bins == b.num_bins);
  CHECK(a.azimuth_times_us == b.azimuth_times_us);
  CHECK(a.encoder == b.encoder);
  CHECK(a.valid == b.valid);
  CHECK(a.power == b.power);
}

TEST_CASE("radar PNG write then read is exact; resolution by date or override") {
  const fs::path dir = TempDir("radar_roundtrip");
  // 2021-08-05 (before the 2021-09-21 upgrade) and 2021-10-05 (after).
  for (int64_t first_us : {int64_t{1628184886301599}, int64_t{1633446000000000}}) {
    const RadarScan scan = RandomScan(first_us, 400, 120, 3);
    const auto path = WriteRadarPng(scan, dir);
    REQUIRE(path.ok());
    CHECK(path->filename() == std::to_string(scan.stamp_us) + ".png");
    const auto back = ReadRadarPng(*path);
    REQUIRE(back.ok());
    CheckSame(scan, *back);
    CHECK(back->resolution_m == BoreasRadarResolution(scan.stamp_us));
    CHECK(back->range_offset_m == kRadarRangeOffsetM);
    REQUIRE(back->azimuths_rad.size() == 400);
    CHECK(back->azimuths_rad[100] == doctest::Approx(M_PI / 2).epsilon(1e-12));
    const auto overridden = ReadRadarPng(*path, 0.25);
    REQUIRE(overridden.ok());
    CHECK(overridden->resolution_m == 0.25);
    CHECK(overridden->BinRange(10) == doctest::Approx(10 * 0.25 - 0.31));
  }
  CHECK(BoreasRadarResolution(1628184886301599) == kRadarResolutionBeforeUpgradeM);
  CHECK(BoreasRadarResolution(1633446000000000) == kRadarResolutionAfterUpgradeM);
}

TEST_CASE("radar PNG byte layout: int64 time, uint16 encoder, valid, power") {
  const fs::path dir = TempDir("radar_layout");
  cv::Mat img(2, 14, CV_8UC1, cv::Scalar(0));
  const int64_t t0 = 1628184886301599, t1 = t0 + 625;
  const uint16_t e0 = 1400, e1 = 5599;
  std::memcpy(img.ptr<uint8_t>(0), &t0, 8);
  std::memcpy(img.ptr<uint8_t>(1), &t1, 8);
  std::memcpy(img.ptr<uint8_t>(0) + 8, &e0, 2);
  std::memcpy(img.ptr<uint8_t>(1) + 8, &e1, 2);
  img.at<uint8_t>(0, 10) = 255;
  img.at<uint8_t>(0, 11) = 7;
  img.at<uint8_t>(1, 13) = 200;
  // Byte 0 is the least significant byte of the time.
  CHECK(img.at<uint8_t>(0, 0) == (t0 & 0xff));
  REQUIRE(cv::imwrite((dir / "1628184886301599.png").string(), img));
  const auto scan = ReadRadarPng(dir / "1628184886301599.png");
  REQUIRE(scan.ok());
  CHECK(scan->num_azimuths() == 2);
  CHECK(scan->num_bins == 3);
  CHECK(scan->azimuth_times_us[1] == t1);
  CHECK(scan->encoder[0] == 1400);
  CHECK(scan->azimuths_rad[0] == doctest::Approx(M_PI / 2));
  CHECK(scan->valid[0] == 255);
  CHECK(scan->valid[1] == 0);
  CHECK(scan->Row(0)[0] == 7);
  CHECK(scan->Row(1)[2] == 200);
  CHECK(RadarEncoderFromAzimuth(M_PI / 2) == 1400);
  CHECK(RadarEncoderFromAzimuth(2 * M_PI) == 0);
  CHECK(RadarEncoderFromAzimuth(-M_PI / 2) == 4200);
}

TEST_CASE("radar PNG of wrong width names the file and the width") {
  const fs::path dir = TempDir("radar_width");
  cv::Mat img(4, 11, CV_8UC1, cv::Scalar(0));
  REQUIRE(cv::imwrite((dir / "1000.png").string(), img));
  const auto r = ReadRadarPng(dir / "1000.png");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "1000.png"));
  CHECK(Contains(r.error().message, "width 11 is too small"));
}

TEST_CASE("radar PNG of wrong depth (16-bit) or colour names the file and the type") {
  const fs::path dir = TempDir("radar_depth");
  cv::Mat deep(4, 20, CV_16UC1, cv::Scalar(1000));
  REQUIRE(cv::imwrite((dir / "2000.png").string(), deep));
  auto r = ReadRadarPng(dir / "2000.png");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "2000.png"));
  CHECK(Contains(r.error().message, "wrong image type 16-bit"));
  cv::Mat colour(4, 20, CV_8UC3, cv::Scalar(1, 2, 3));
  REQUIRE(cv::imwrite((dir / "3000.png").string(), colour));
  r = ReadRadarPng(dir / "3000.png");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "3000.png"));
  CHECK(Contains(r.error().message, "with 3 channel(s), expected 8-bit greyscale"));
}

TEST_CASE("radar PNG with decreasing azimuth times, non-PNG bytes, bad name") {
  const fs::path dir = TempDir("radar_bad");
  RadarScan scan = RandomScan(1000000, 8, 5, 1);
  std::swap(scan.azimuth_times_us[5], scan.azimuth_times_us[6]);
  auto w = WriteRadarPng(scan, dir);
  REQUIRE_FALSE(w.ok());
  CHECK(Contains(w.error().message, "azimuth timestamps not increasing at row 6"));
  // The reader catches the same in a file written behind the writer's back.
  cv::Mat img(8, 16, CV_8UC1, cv::Scalar(0));
  for (int a = 0; a < 8; ++a) std::memcpy(img.ptr<uint8_t>(a), &scan.azimuth_times_us[a], 8);
  REQUIRE(cv::imwrite((dir / "1001875.png").string(), img));
  auto r = ReadRadarPng(dir / "1001875.png");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "1001875.png"));
  CHECK(Contains(r.error().message, "azimuth timestamps not increasing: row 6"));

  { std::ofstream(dir / "42.png") << "not a png at all"; }
  r = ReadRadarPng(dir / "42.png");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "42.png: not a PNG file"));
  REQUIRE(cv::imwrite((dir / "radar_0001.png").string(), img));
  r = ReadRadarPng(dir / "radar_0001.png");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "radar_0001.png"));
  CHECK(Contains(r.error().message, "bad file name"));

  // A PNG cut short cannot be decoded.
  const RadarScan good = RandomScan(2000000, 8, 50, 2);
  const auto path = WriteRadarPng(good, dir);
  REQUIRE(path.ok());
  fs::resize_file(*path, fs::file_size(*path) / 2);
  r = ReadRadarPng(*path);
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, path->filename().string()));
  CHECK(Contains(r.error().message, "cannot decode PNG"));
}

TEST_CASE("radar writer refuses empty or inconsistent scans") {
  const fs::path dir = TempDir("radar_writer_bad");
  RadarScan empty;
  empty.stamp_us = 5;
  empty.num_bins = 10;
  auto w = WriteRadarPng(empty, dir);
  REQUIRE_FALSE(w.ok());
  CHECK(Contains(w.error().message, "5.png: refusing to write a scan with zero azimuths"));
  RadarScan scan = RandomScan(1000000, 8, 5, 1);
  scan.power.pop_back();
  w = WriteRadarPng(scan, dir);
  REQUIRE_FALSE(w.ok());
  CHECK(Contains(w.error().message, "inconsistent scan"));
  CHECK(fs::is_empty(dir));
}

}  // namespace
}  // namespace whiteout::boreas
