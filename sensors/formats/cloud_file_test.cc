#include "sensors/formats/cloud_file.h"

#include <doctest/doctest.h>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/test_dir.h"

namespace whiteout::sensors {
namespace {

using testing::Contains;

std::filesystem::path Write(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

template <typename T>
void Append(std::string* s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s->append(b, sizeof(T));
}

std::string ErrorOf(const std::filesystem::path& path) {
  const auto r = ReadCloudFile(path);
  REQUIRE_FALSE(r.ok());
  CHECK(Contains(r.error().message, path.string()));
  return r.error().message;
}

TEST_CASE("ASCII and binary PLY: float and double coordinates, normals, skipped properties") {
  const auto dir = testing::FreshTestDir("cloud_file_ply");
  const auto ascii = Write(dir / "a.ply",
                           "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 2\n"
                           "property double x\nproperty double y\nproperty double z\n"
                           "property uchar red\nproperty float nx\nproperty float ny\nproperty float nz\n"
                           "element face 0\nproperty list uchar int vertex_indices\nend_header\n"
                           "1.5 -2 3e-1 255 0 0 1\n\n4 5 6 7 0 1 0\n");
  auto a = ReadCloudFile(ascii);
  REQUIRE(a.ok());
  REQUIRE(a->points.size() == 2);
  CHECK(a->points[0].isApprox(Eigen::Vector3d(1.5, -2, 0.3)));
  CHECK(a->points[1].isApprox(Eigen::Vector3d(4, 5, 6)));
  REQUIRE(a->normals.size() == 2);
  CHECK(a->normals[1].isApprox(Eigen::Vector3d(0, 1, 0)));

  std::string bin =
      "ply\r\nformat binary_little_endian 1.0\r\nelement vertex 2\r\nproperty float x\r\n"
      "property int intensity\r\nproperty float y\r\nproperty double z\r\nend_header\r\n";
  for (int i = 0; i < 2; ++i) {
    Append(&bin, 1.25f + i);
    Append(&bin, int32_t{7});
    Append(&bin, -0.5f);
    Append(&bin, 100.0 + i);
  }
  auto b = ReadCloudFile(Write(dir / "b.PLY", bin));
  REQUIRE(b.ok());
  REQUIRE(b->points.size() == 2);
  CHECK(b->normals.empty());
  CHECK(b->points[1].isApprox(Eigen::Vector3d(2.25, -0.5, 101.0)));

  SUBCASE("round trip through the writer") {
    CloudFile c;
    c.points = {{1, 2, 3}, {-4, 5.5, 0}};
    c.normals = {{0, 0, 1}, {1, 0, 0}};
    REQUIRE(WriteCloudPly(dir / "w.ply", c).ok());
    auto r = ReadCloudFile(dir / "w.ply");
    REQUIRE(r.ok());
    CHECK(r->points[1].isApprox(c.points[1]));
    CHECK(r->normals[0].isApprox(c.normals[0]));
  }
}

TEST_CASE("bad PLY files are errors naming the file and the fault") {
  const auto dir = testing::FreshTestDir("cloud_file_bad_ply");
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                           "property float x\nproperty float y\nproperty float z\nend_header\n";
  std::string short_body = head;
  for (int i = 0; i < 8; ++i) Append(&short_body, 1.0f);
  CHECK(Contains(ErrorOf(Write(dir / "short.ply", short_body)), "cut short"));
  std::string nan_body = head;
  for (int i = 0; i < 9; ++i) Append(&nan_body, i == 4 ? std::nanf("") : 1.0f);
  CHECK(Contains(ErrorOf(Write(dir / "nan.ply", nan_body)), "vertex 1 has a non-finite"));
  CHECK(Contains(ErrorOf(Write(dir / "big.ply", "ply\nformat binary_big_endian 1.0\nend_header\n")),
                 "binary_big_endian"));
  CHECK(Contains(ErrorOf(Write(dir / "noz.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"
                                                "property float x\nproperty float y\nend_header\n1 2\n")),
                 "no x, y and z"));
  CHECK(Contains(ErrorOf(Write(dir / "intx.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"
                                                 "property int x\nproperty float y\nproperty float z\n"
                                                 "end_header\n1 2 3\n")),
                 "must be float or double"));
  CHECK(Contains(ErrorOf(Write(dir / "word.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"
                                                 "property float x\nproperty float y\nproperty float z\n"
                                                 "end_header\n1 two 3\n")),
                 "'two' is not a number"));
  CHECK(Contains(ErrorOf(Write(dir / "few.ply", "ply\nformat ascii 1.0\nelement vertex 2\n"
                                                "property float x\nproperty float y\nproperty float z\n"
                                                "end_header\n1 2 3\n")),
                 "cut short"));
  CHECK(Contains(ErrorOf(Write(dir / "empty.ply", "ply\nformat ascii 1.0\nelement vertex 0\n"
                                                  "property float x\nproperty float y\nproperty float z\n"
                                                  "end_header\n")),
                 "no points"));
  CHECK(Contains(ErrorOf(Write(dir / "text.ply", "hello\n")), "not a PLY file"));
  CHECK(Contains(ErrorOf(dir / "missing.ply"), "no such file"));
  CHECK(Contains(ErrorOf(Write(dir / "cloud.las", "x")), "unknown cloud format"));
}

TEST_CASE("PCD ascii and binary; NaN points of organized clouds are dropped") {
  const auto dir = testing::FreshTestDir("cloud_file_pcd");
  auto a = ReadCloudFile(Write(dir / "a.pcd",
                               "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\n"
                               "TYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
                               "POINTS 3\nDATA ascii\n1 2 3 0.5\nnan nan nan 0\n-1 -2 -3.5 1\n"));
  REQUIRE(a.ok());
  REQUIRE(a->points.size() == 2);
  CHECK(a->points[1].isApprox(Eigen::Vector3d(-1, -2, -3.5)));

  std::string bin = "VERSION 0.7\nFIELDS x y z normal_x normal_y normal_z rgb\nSIZE 8 8 8 4 4 4 4\n"
                    "TYPE F F F F F F U\nCOUNT 1 1 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
  for (int i = 0; i < 2; ++i) {
    Append(&bin, 10.0 * i);
    Append(&bin, 1.0);
    Append(&bin, 2.0);
    Append(&bin, 0.0f);
    Append(&bin, 0.0f);
    Append(&bin, 1.0f);
    Append(&bin, uint32_t{0xffffff});
  }
  auto b = ReadCloudFile(Write(dir / "b.pcd", bin));
  REQUIRE(b.ok());
  REQUIRE(b->points.size() == 2);
  CHECK(b->points[1].isApprox(Eigen::Vector3d(10, 1, 2)));
  REQUIRE(b->normals.size() == 2);
  CHECK(b->normals[0].isApprox(Eigen::Vector3d(0, 0, 1)));

  CHECK(Contains(ErrorOf(Write(dir / "c.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                              "WIDTH 1\nPOINTS 1\nDATA binary_compressed\n")),
                 "binary_compressed"));
  CHECK(Contains(ErrorOf(Write(dir / "d.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\n"
                                              "WIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n")),
                 "same number of fields"));
  CHECK(Contains(ErrorOf(Write(dir / "e.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                              "WIDTH 2\nPOINTS 2\nDATA binary\nabcdefghijkl")),
                 "cut short"));
}

TEST_CASE(".xyz text and KITTI / Boreas float32 .bin") {
  const auto dir = testing::FreshTestDir("cloud_file_xyz_bin");
  auto x = ReadCloudFile(Write(dir / "a.xyz", "# x y z\n1 2 3\n4,5,6\n\n"));
  REQUIRE(x.ok());
  CHECK(x->points.size() == 2);
  CHECK(x->points[1].isApprox(Eigen::Vector3d(4, 5, 6)));
  CHECK(Contains(ErrorOf(Write(dir / "b.xyz", "1 2 3\n1 2 3 4 5 6\n")), "line 2"));
  CHECK(Contains(ErrorOf(Write(dir / "c.xyz", "1 2\n")), "expected x y z"));

  std::string kitti;  // 3 records of 16 bytes = 48 bytes, also 2 records of 24
  for (int i = 0; i < 3; ++i)
    for (float v : {1.0f * i, 2.0f, 3.0f, 0.37f}) Append(&kitti, v);
  auto k = ReadCloudFile(Write(dir / "k.bin", kitti));
  REQUIRE(k.ok());
  REQUIRE(k->points.size() == 3);
  CHECK(k->points[2].isApprox(Eigen::Vector3d(2, 2, 3)));

  std::string boreas;  // 2 records of 24 bytes = 48 bytes, also 3 records of 16
  for (int i = 0; i < 2; ++i)
    for (float v : {5.0f, 1.0f * i, -1.0f, 12.0f, 31.0f, -0.04f}) Append(&boreas, v);
  auto b = ReadCloudFile(Write(dir / "b.bin", boreas));
  REQUIRE(b.ok());
  REQUIRE(b->points.size() == 2);
  CHECK(b->points[1].isApprox(Eigen::Vector3d(5, 1, -1)));

  CHECK(Contains(ErrorOf(Write(dir / "odd.bin", std::string(20, '\0'))), "20 bytes"));
  CHECK(Contains(ErrorOf(Write(dir / "empty.bin", "")), "empty"));
}

}  // namespace
}  // namespace whiteout::sensors
