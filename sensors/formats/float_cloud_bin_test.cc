#include "sensors/formats/float_cloud_bin.h"

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <vector>

#include "tests/support/test_dir.h"

namespace whiteout::sensors {
namespace {

using testing::Contains;

// A clockwise 10 Hz sweep of n points written to the format's spec.
void WriteSweep(const std::filesystem::path& path, int n, FloatCloudLayout layout, int keep = -1) {
  std::vector<float> xyzi(size_t(4) * n);
  for (int i = 0; i < n; ++i) {
    const double az = -2 * std::numbers::pi * i / n;
    const float v[4] = {float(8 * std::cos(az)), float(8 * std::sin(az)), float(0.1 * (i % 64)), float(i % 100)};
    for (int k = 0; k < 4; ++k) (layout == FloatCloudLayout::kInterleaved ? xyzi[4 * i + k] : xyzi[k * n + i]) = v[k];
  }
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(xyzi.data()), keep < 0 ? std::streamsize(xyzi.size() * 4) : keep);
}

TEST_CASE("KITTI-style and Oxford-style float32 clouds read with times from azimuth") {
  const auto dir = testing::FreshTestDir("float_cloud_bin");
  const LidarModel ouster = SpinningLidarModel("Ouster OS1-64", 64, 100000, 0.5);
  for (FloatCloudLayout layout : {FloatCloudLayout::kInterleaved, FloatCloudLayout::kPlanar}) {
    const auto path = dir / "000001.bin";
    WriteSweep(path, 4000, layout);
    auto scan = ReadFloatCloudBin(path, 123456, layout, ouster);
    REQUIRE_MESSAGE(scan.ok(), scan.error().message);
    REQUIRE(scan->points.size() == 4000);
    CHECK(scan->stamp_us == 123456);
    CHECK(scan->points[1].x == doctest::Approx(8 * std::cos(-2 * std::numbers::pi / 4000)));
    CHECK(scan->points[5].intensity == 5.0f);
    CHECK(scan->points[5].z == doctest::Approx(0.5));
    CHECK(scan->points.front().t == doctest::Approx(-0.05));
    CHECK(scan->points[2000].t == doctest::Approx(0.0).epsilon(1e-4));
  }
  const auto odd = dir / "odd.bin";
  WriteSweep(odd, 100, FloatCloudLayout::kInterleaved, 100 * 16 - 4);
  auto r = ReadFloatCloudBin(odd, 0, FloatCloudLayout::kInterleaved, ouster);
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "odd.bin: size 1596 bytes is not a multiple of 16"));
  // Truncated on a point boundary: 200 of 4000 points, a twentieth of the turn.
  const auto cut = dir / "cut.bin";
  WriteSweep(cut, 4000, FloatCloudLayout::kInterleaved, 200 * 16);
  r = ReadFloatCloudBin(cut, 0, FloatCloudLayout::kInterleaved, ouster);
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "cut.bin"));
  CHECK(Contains(r.error().message, "cut short"));
  std::ofstream(dir / "empty.bin").close();
  CHECK_FALSE(ReadFloatCloudBin(dir / "empty.bin", 0, FloatCloudLayout::kPlanar, ouster).ok());
  const float nan[4] = {NAN, 0, 0, 0};
  std::ofstream(dir / "nan.bin", std::ios::binary).write(reinterpret_cast<const char*>(nan), 16);
  r = ReadFloatCloudBin(dir / "nan.bin", 0, FloatCloudLayout::kInterleaved, ouster);
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, "non-finite"));
  CHECK_FALSE(ReadFloatCloudBin(dir / "absent.bin", 0, FloatCloudLayout::kPlanar, ouster).ok());
}

}  // namespace
}  // namespace whiteout::sensors
