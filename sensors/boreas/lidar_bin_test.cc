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

LidarScan RandomScan(int64_t stamp_us, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> xyz(-120.f, 120.f), unit(0.f, 1.f), dt(-0.05f, 0.05f);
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
  const auto back = ReadLidarBin(*path);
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
  const auto scan = ReadLidarBin(dir / "1000000.bin");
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
  const auto r = ReadLidarBin(dir / "1628184886518266.bin");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "1628184886518266.bin"));
  CHECK(Contains(r.error().message, "82 bytes is not a multiple of 24"));
}

TEST_CASE("NaN point in .bin names the file, the point and the field") {
  const fs::path dir = TempDir("lidar_nan");
  float rec[12] = {1, 2, 3, 0, 0, 0, 4, 5, 6, 0, 0, 0};
  rec[6 + 2] = std::numeric_limits<float>::quiet_NaN();
  WriteRaw(dir / "5.bin", rec, sizeof(rec));
  auto r = ReadLidarBin(dir / "5.bin");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "5.bin"));
  CHECK(Contains(r.error().message, "point 1 has a non-finite (NaN/inf) z field"));
  rec[6 + 2] = 6;
  rec[5] = std::numeric_limits<float>::infinity();
  WriteRaw(dir / "5.bin", rec, sizeof(rec));
  r = ReadLidarBin(dir / "5.bin");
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
  const auto r = ReadLidarBin(dir / "1628184886518266.bin");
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
  auto r = ReadLidarBin(dir / "1628184886518266.bin");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "1628184886518266.bin: file does not exist"));
  const float rec[6] = {1, 2, 3, 4, 5, 0};
  WriteRaw(dir / "scan_0001.bin", rec, sizeof(rec));
  r = ReadLidarBin(dir / "scan_0001.bin");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "scan_0001.bin"));
  CHECK(Contains(r.error().message, "bad file name"));
  fs::create_directories(dir / "77.bin");
  r = ReadLidarBin(dir / "77.bin");
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "77.bin: is a directory"));
}

}  // namespace
}  // namespace whiteout::boreas
