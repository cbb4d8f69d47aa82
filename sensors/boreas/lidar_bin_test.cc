#include "sensors/boreas/lidar_bin.h"
#include "tests/support/test_dir.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

namespace whiteout::boreas {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const char* name) { return testing::FreshTestDir(name); }

void WriteRaw(const fs::path& path, const void* data, size_t size) {
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}

using testing::Contains;

const sensors::LidarModel kAlphaPrime = sensors::AlphaPrimeLidarModel();

LidarScan RandomScan(int64_t stamp_us, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> xyz(-60.f, 60.f), unit(0.f, 1.f), dt(-0.05f, 0.05f);
  LidarScan scan;
  scan.stamp_us = stamp_us;
  for (int i = 0; i < n; ++i) {
    scan.points.push_back({xyz(rng), xyz(rng), xyz(rng), unit(rng), float(i % 128), dt(rng)});
  }
  return scan;
}

TEST_CASE("lidar .bin write then read is bit exact") {
  const fs::path dir = TempDir("lidar_roundtrip");
  const LidarScan scan = RandomScan(1628184886518266, 1000, 7);
  const auto path = WriteLidarBin(scan, dir);
  REQUIRE(path.ok());
  CHECK(path->filename() == "1628184886518266.bin");
  CHECK(fs::file_size(*path) == 1000 * 24);
  const auto back = ReadLidarBin(*path, kAlphaPrime);
  REQUIRE(back.ok());
  CHECK(back->stamp_us == scan.stamp_us);
  REQUIRE(back->points.size() == scan.points.size());
  CHECK(std::memcmp(back->points.data(), scan.points.data(), 1000 * sizeof(LidarPoint)) == 0);
}

TEST_CASE("lidar .bin layout is little-endian x y z intensity laser_id t") {
  const fs::path dir = TempDir("lidar_layout");
  const float rec[12] = {1.5f, -2.f, 3.25f, 0.5f, 17.f, -0.025f,
                         4.f, 5.f, 6.f, 0.f, 127.f, 0.049f};
  WriteRaw(dir / "1000000.bin", rec, sizeof(rec));
  const auto scan = ReadLidarBin(dir / "1000000.bin", kAlphaPrime);
  REQUIRE(scan.ok());
  REQUIRE(scan->points.size() == 2);
  CHECK(scan->points[0].x == 1.5f);
  CHECK(scan->points[0].y == -2.f);
  CHECK(scan->points[0].z == 3.25f);
  CHECK(scan->points[0].intensity == 0.5f);
  CHECK(scan->points[0].laser_id == 17.f);
  CHECK(scan->points[1].laser_id == 127.f);
  // Absolute time: file stamp (1 s) plus the per-point offset.
  CHECK(scan->PointTime(0) == doctest::Approx(0.975).epsilon(1e-9));
  CHECK(scan->PointTimeUs(0) == 975000);
  CHECK(scan->PointTimeUs(1) == 1049000);
}

TEST_CASE("truncated .bin (size not a multiple of 24) names the file and the size") {
  const fs::path dir = TempDir("lidar_truncated");
  const std::string bytes(24 * 3 + 10, '\0');
  WriteRaw(dir / "1628184886518266.bin", bytes.data(), bytes.size());
  const auto r = ReadLidarBin(dir / "1628184886518266.bin", kAlphaPrime);
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "1628184886518266.bin"));
  CHECK(Contains(r.error().message, "82 bytes is not a multiple of 24"));
}

TEST_CASE("NaN point in .bin names the file, the point and the field") {
  const fs::path dir = TempDir("lidar_nan");
  float rec[12] = {1, 2, 3, 0, 0, 0, 4, 5, 6, 0, 0, 0};
  rec[6 + 2] = std::numeric_limits<float>::quiet_NaN();
  WriteRaw(dir / "5.bin", rec, sizeof(rec));
  auto r = ReadLidarBin(dir / "5.bin", kAlphaPrime);
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "5.bin"));
  CHECK(Contains(r.error().message, "point 1 has a non-finite (NaN/inf) z field"));
  rec[6 + 2] = 6;
  rec[5] = std::numeric_limits<float>::infinity();
  WriteRaw(dir / "5.bin", rec, sizeof(rec));
  r = ReadLidarBin(dir / "5.bin", kAlphaPrime);
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "point 0 has a non-finite (NaN/inf) t field"));
  // The writer refuses the same.
  LidarScan scan = RandomScan(9, 3, 1);
  scan.points[2].intensity = std::numeric_limits<float>::quiet_NaN();
  const auto w = WriteLidarBin(scan, dir);
  REQUIRE_FALSE(w.ok());
  CHECK(Contains(w.error().message, "point 2 has a non-finite (NaN/inf) intensity field"));
  CHECK_FALSE(fs::exists(dir / "9.bin"));
}

TEST_CASE("empty scan is an error naming the file") {
  const fs::path dir = TempDir("lidar_empty");
  WriteRaw(dir / "1628184886518266.bin", "", 0);
  const auto r = ReadLidarBin(dir / "1628184886518266.bin", kAlphaPrime);
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "1628184886518266.bin"));
  CHECK(Contains(r.error().message, "empty scan"));
  LidarScan empty;
  empty.stamp_us = 3;
  const auto w = WriteLidarBin(empty, dir);
  REQUIRE_FALSE(w.ok());
  CHECK(Contains(w.error().message, "3.bin"));
  CHECK(Contains(w.error().message, "empty scan"));
}

TEST_CASE("unreadable file and bad file name are errors naming the file") {
  const fs::path dir = TempDir("lidar_bad_name");
  auto r = ReadLidarBin(dir / "1628184886518266.bin", kAlphaPrime);
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "1628184886518266.bin: file does not exist"));
  const float rec[6] = {1, 2, 3, 4, 5, 0};
  WriteRaw(dir / "scan_0001.bin", rec, sizeof(rec));
  r = ReadLidarBin(dir / "scan_0001.bin", kAlphaPrime);
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "scan_0001.bin"));
  CHECK(Contains(r.error().message, "bad file name"));
  fs::create_directories(dir / "77.bin");
  r = ReadLidarBin(dir / "77.bin", kAlphaPrime);
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "77.bin: is a directory"));
}

// A valid sweep with one point changed by `edit` must be refused with `what`, naming the
// file and the point: before the reader checked the model, each of these read as data.
void ExpectRefused(const char* dir_name, void (*edit)(LidarPoint*), const std::string& what,
                   const sensors::LidarModel& model = kAlphaPrime) {
  const fs::path dir = TempDir(dir_name);
  LidarScan scan = RandomScan(1628184886518266, 500, 11);
  REQUIRE(ReadLidarBin(*WriteLidarBin(scan, dir), model).ok());
  edit(&scan.points[321]);
  const auto path = WriteLidarBin(scan, dir);
  REQUIRE(path.ok());
  const auto r = ReadLidarBin(*path, model);
  REQUIRE_FALSE(r.ok());
  INFO(r.error().message);
  CHECK(Contains(r.error().message, "1628184886518266.bin: point 321: "));
  CHECK(Contains(r.error().message, what));
}

TEST_CASE("a point beyond the lidar's range is refused (mutation: a point at 1e13 m)") {
  ExpectRefused("lidar_far", [](LidarPoint* p) { p->x = 1e13f; },
                "m is beyond the 330 m the Velodyne Alpha-Prime (Boreas) can return");
  ExpectRefused("lidar_far_y", [](LidarPoint* p) { p->y = -331.f; }, "beyond the 330 m");
  // A sensor declared with a shorter reach refuses what the Alpha-Prime may return.
  sensors::LidarModel hdl32 = kAlphaPrime;
  hdl32.name = "HDL-32E";
  hdl32.max_range_m = 120.0;
  ExpectRefused("lidar_far_hdl", [](LidarPoint* p) { p->x = 0, p->y = 0, p->z = 150.f; },
                "range 150 m is beyond the 120 m the HDL-32E can return", hdl32);
}

TEST_CASE("an intensity outside one byte of reflectivity is refused (mutation: 4.9e6)") {
  ExpectRefused("lidar_intensity", [](LidarPoint* p) { p->intensity = 4.9e6f; },
                "intensity 4.9e+06 outside 0..255");
  ExpectRefused("lidar_intensity_neg", [](LidarPoint* p) { p->intensity = -1.f; },
                "intensity -1 outside 0..255");
}

TEST_CASE("a laser id that is not an integer below the ring count is refused") {
  ExpectRefused("lidar_id_frac", [](LidarPoint* p) { p->laser_id = 40.0002f; },
                "laser id 40.0002 is not an integer in 0..127");
  ExpectRefused("lidar_id_big", [](LidarPoint* p) { p->laser_id = 128.f; },
                "laser id 128 is not an integer in 0..127");
  ExpectRefused("lidar_id_tiny", [](LidarPoint* p) { p->laser_id = -1e-30f; }, "laser id");
  // A sensor with no declared ring count still needs a non-negative integer.
  sensors::LidarModel any = kAlphaPrime;
  any.num_rings = 0;
  ExpectRefused("lidar_id_any", [](LidarPoint* p) { p->laser_id = 3.5f; },
                "laser id 3.5 is not a non-negative integer", any);
}

TEST_CASE("a point time outside the sweep is refused") {
  // Alpha-Prime: 0.1 s turn stamped at its middle, so -0.1..0.1 s with the margin.
  ExpectRefused("lidar_time_late", [](LidarPoint* p) { p->t = 0.25f; },
                "time 0.25 s from the stamp is outside the sweep (-0.1..0.1 s");
  ExpectRefused("lidar_time_early", [](LidarPoint* p) { p->t = -3e4f; }, "outside the sweep");
}

TEST_CASE("valid sweeps at the edges of the model still read") {
  const fs::path dir = TempDir("lidar_edges");
  LidarScan scan = RandomScan(1628184886518266, 500, 12);
  scan.points[0] = {329.f, 0.f, 0.f, 255.f, 127.f, -0.05f};
  scan.points[1] = {0.f, 0.f, -0.5f, 0.f, 0.f, 0.05f};
  const auto path = WriteLidarBin(scan, dir);
  REQUIRE(path.ok());
  const auto r = ReadLidarBin(*path, kAlphaPrime);
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  CHECK(r->points[0].x == 329.f);
}

}  // namespace
}  // namespace whiteout::boreas
