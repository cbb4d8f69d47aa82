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

// The Boreas Navtech of the scan's date, with any number of azimuths and bins: for layout
// tests on small images (the sweep checks have their own cases below).
sensors::RadarModel AnySize(int64_t stamp_us, double resolution_m = 0) {
  sensors::RadarModel m = sensors::BoreasRadarModelByDate(stamp_us);
  m.num_azimuths = 0;
  m.num_bins = 0;
  if (resolution_m > 0) m.resolution_m = resolution_m;
  return m;
}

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
    const auto back = ReadRadarPng(*path, AnySize(scan.stamp_us));
    REQUIRE(back.ok());
    CheckSame(scan, *back);
    CHECK(back->resolution_m == BoreasRadarResolution(scan.stamp_us));
    CHECK(back->range_offset_m == kRadarRangeOffsetM);
    REQUIRE(back->azimuths_rad.size() == 400);
    CHECK(back->azimuths_rad[100] == doctest::Approx(M_PI / 2).epsilon(1e-12));
    const auto overridden = ReadRadarPng(*path, AnySize(scan.stamp_us, 0.25));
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
  const auto scan = ReadRadarPng(dir / "1628184886301599.png", AnySize(1628184886301599));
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
  const auto r = ReadRadarPng(dir / "1000.png", AnySize(1000));
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "1000.png"));
  CHECK(Contains(r.error().message, "width 11 is too small"));
}

TEST_CASE("radar PNG of wrong depth (16-bit) or colour names the file and the type") {
  const fs::path dir = TempDir("radar_depth");
  cv::Mat deep(4, 20, CV_16UC1, cv::Scalar(1000));
  REQUIRE(cv::imwrite((dir / "2000.png").string(), deep));
  auto r = ReadRadarPng(dir / "2000.png", AnySize(2000));
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "2000.png"));
  CHECK(Contains(r.error().message, "wrong image type 16-bit"));
  cv::Mat colour(4, 20, CV_8UC3, cv::Scalar(1, 2, 3));
  REQUIRE(cv::imwrite((dir / "3000.png").string(), colour));
  r = ReadRadarPng(dir / "3000.png", AnySize(3000));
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
  auto r = ReadRadarPng(dir / "1001875.png", AnySize(1001875));
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "1001875.png"));
  CHECK(Contains(r.error().message, "azimuth timestamps not increasing: row 6"));

  { std::ofstream(dir / "42.png") << "not a png at all"; }
  r = ReadRadarPng(dir / "42.png", AnySize(42));
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "42.png: not a PNG file"));
  REQUIRE(cv::imwrite((dir / "radar_0001.png").string(), img));
  r = ReadRadarPng(dir / "radar_0001.png", AnySize(0));
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "radar_0001.png"));
  CHECK(Contains(r.error().message, "bad file name"));

  // A PNG cut short cannot be decoded.
  const RadarScan good = RandomScan(2000000, 8, 50, 2);
  const auto path = WriteRadarPng(good, dir);
  REQUIRE(path.ok());
  fs::resize_file(*path, fs::file_size(*path) / 2);
  r = ReadRadarPng(*path, AnySize(good.stamp_us));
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

// A whole 400-azimuth sweep of the Boreas radar (2021-08-05: 3360 bins), changed by `edit`
// and written behind the writer's back, must be refused with `what`, naming the file.
// Before the reader checked the sensor's model, each of these read as a sweep.
void ExpectRefused(const char* dir_name, void (*edit)(RadarScan*), const std::string& what) {
  const fs::path dir = TempDir(dir_name);
  RadarScan scan = RandomScan(1628184886301599, 400, 3360, 5);
  const sensors::RadarModel model = sensors::BoreasRadarModelByDate(scan.stamp_us);
  auto path = WriteRadarPng(scan, dir);
  REQUIRE(path.ok());
  const auto clean = ReadRadarPng(*path, model);
  REQUIRE_MESSAGE(clean.ok(), clean.error().message);
  edit(&scan);
  path = WriteRadarPng(scan, dir);
  REQUIRE(path.ok());
  const auto r = ReadRadarPng(*path, model);
  REQUIRE_FALSE(r.ok());
  INFO(r.error().message);
  CHECK(Contains(r.error().message, path->string() + ": "));
  CHECK(Contains(r.error().message, what));
}

void DropRow(RadarScan* s, int row) {
  s->azimuth_times_us.erase(s->azimuth_times_us.begin() + row);
  s->encoder.erase(s->encoder.begin() + row);
  s->valid.erase(s->valid.begin() + row);
  s->power.erase(s->power.begin() + size_t(row) * s->num_bins,
                 s->power.begin() + size_t(row + 1) * s->num_bins);
}

TEST_CASE("a sweep with a missing or an extra azimuth row is refused (mutation: 399 rows)") {
  ExpectRefused("radar_399", [](RadarScan* s) { DropRow(s, 386); },
                "399 azimuth rows, but the Navtech CIR304-H (Boreas, before the 2021-09-21 "
                "upgrade) has 400 per sweep");
  ExpectRefused("radar_401", [](RadarScan* s) {
    s->azimuth_times_us.push_back(s->azimuth_times_us.back() + 625);
    s->encoder.push_back(5599);
    s->valid.push_back(255);
    s->power.resize(s->power.size() + s->num_bins);
  }, "401 azimuth rows");
}

TEST_CASE("a sweep of another sensor's range bins is refused") {
  ExpectRefused("radar_bins", [](RadarScan* s) {
    s->num_bins = 3359;
    s->power.resize(size_t(400) * 3359);
  }, "3359 range bins, but the Navtech CIR304-H");
}

TEST_CASE("encoder values outside 0..5599 or not turning once round in order are refused") {
  ExpectRefused("radar_encoder_big", [](RadarScan* s) { s->encoder[17] = 5600; },
                "row 17: encoder value 5600 outside 0..5599");
  ExpectRefused("radar_encoder_back", [](RadarScan* s) { s->encoder[250] = 100; },
                "row 250: encoder values do not turn once round in order");
  // Starting mid-turn and wrapping past zero once is a whole sweep; a second wrap is not.
  ExpectRefused("radar_encoder_twice", [](RadarScan* s) {
    for (int a = 0; a < 400; ++a) s->encoder[a] = uint16_t((2800 + 14 * a) % 5600);
    s->encoder[300] = 0;
  }, "encoder values do not turn once round in order");
}

TEST_CASE("azimuth times far from the file's stamp are refused") {
  // Row times are each within a sweep of the stamp; a shifted block is another sweep's.
  ExpectRefused("radar_times_late", [](RadarScan* s) {
    for (int a = 300; a < 400; ++a) s->azimuth_times_us[a] += 200000;
  }, "row 300: azimuth time");
  ExpectRefused("radar_times_early", [](RadarScan* s) {
    for (int a = 0; a < 400; ++a) s->azimuth_times_us[a] -= 300000;
  }, "from the file's stamp, more than one sweep (250000 us)");
}

TEST_CASE("a whole sweep that starts mid-turn and wraps past zero once reads") {
  const fs::path dir = TempDir("radar_wrap_once");
  RadarScan scan = RandomScan(1628184886301599, 400, 3360, 6);
  for (int a = 0; a < 400; ++a) scan.encoder[a] = uint16_t((2800 + 14 * a) % 5600);
  const auto path = WriteRadarPng(scan, dir);
  REQUIRE(path.ok());
  const auto r = ReadRadarPng(*path, sensors::BoreasRadarModelByDate(scan.stamp_us));
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  CHECK(r->azimuths_rad[200] == doctest::Approx(0.0).epsilon(1e-12));
}

}  // namespace
}  // namespace whiteout::boreas
