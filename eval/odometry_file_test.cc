#include "eval/odometry_file.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace whiteout::eval {
namespace {

std::filesystem::path TempDir() {
  const char* d = std::getenv("TEST_TMPDIR");
  return d ? std::filesystem::path(d) : std::filesystem::temp_directory_path();
}

std::filesystem::path WriteText(const std::string& name, const std::string& text) {
  const auto path = TempDir() / name;
  std::ofstream(path) << text;
  return path;
}

constexpr char kIdentityTail[] = " 1 0 0 0 0 1 0 0 0 0 1 0\n";

TEST_CASE("odometry files round-trip every digit") {
  std::vector<StampedPose> poses;
  for (int k = 0; k < 5; ++k) {
    geometry::Vector6d xi;
    xi << 0.1 * k, -3.7 + k, 1e-3 * k, 0.01 * k, -0.02 * k, 0.3 + 0.1 * k;
    poses.push_back({1628184886518266 + 103700 * k, geometry::SE3::Exp(xi)});
  }
  const auto path = TempDir() / "round_trip.txt";
  REQUIRE(WriteOdometryFile(path, poses).ok());
  const auto read = ReadOdometryFile(path);
  REQUIRE_MESSAGE(read.ok(), read.error().message);
  REQUIRE(read->size() == poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    CHECK((*read)[k].t_us == poses[k].t_us);
    CHECK(((*read)[k].T_vi.Matrix() - poses[k].T_vi.Matrix()).cwiseAbs().maxCoeff() < 1e-15);
  }
}

TEST_CASE("a devkit line is timestamp then the row-major top 3x4") {
  const auto path =
      WriteText("layout.txt", "\n1000 0 -1 0 5   1 0 0 6   0 0 1 7\n  \n2000" +
                                  std::string(kIdentityTail));
  const auto read = ReadOdometryFile(path);
  REQUIRE_MESSAGE(read.ok(), read.error().message);
  REQUIRE(read->size() == 2);  // blank lines skipped
  const Eigen::Matrix4d m = (*read)[0].T_vi.Matrix();
  CHECK((*read)[0].t_us == 1000);
  CHECK(m(0, 1) == doctest::Approx(-1.0));
  CHECK(m(1, 0) == doctest::Approx(1.0));
  CHECK(m(0, 3) == 5.0);
  CHECK(m(1, 3) == 6.0);
  CHECK(m(2, 3) == 7.0);
}

void CheckError(const std::string& name, const std::string& text, const std::string& expected) {
  const auto path = WriteText(name, text);
  const auto read = ReadOdometryFile(path);
  REQUIRE_FALSE(read.ok());
  INFO(read.error().message);
  CHECK(read.error().message.find(path.string()) == 0);
  CHECK(read.error().message.find(expected) != std::string::npos);
}

TEST_CASE("malformed prediction files give errors naming file and line") {
  const std::string good = "1000" + std::string(kIdentityTail);
  CheckError("short.txt", good + "2000 1 0 0 0 0 1 0 0 0 0 1\n",
             ":2: expected 13 fields (timestamp_us and 12 pose values), got 12");
  CheckError("long.txt", good + "2000 1 0 0 0 0 1 0 0 0 0 1 0 1\n", ":2: expected 13 fields");
  CheckError("word.txt", good + good.substr(0, 4) + "5 1 0 0 x 0 1 0 0 0 0 1 0\n",
             ":2: pose value 4 ('x') is not a finite number");
  CheckError("nan.txt", "1000 1 0 0 nan 0 1 0 0 0 0 1 0\n", ":1: pose value 4 ('nan')");
  CheckError("time.txt", "1.5e3" + std::string(kIdentityTail),
             ":1: timestamp '1.5e3' is not an integer number of microseconds");
  CheckError("order.txt", good + good, ":2: timestamp 1000 is not after the previous line's 1000");
  CheckError("rot.txt", "1000 2 0 0 0 0 1 0 0 0 0 1 0\n", ":1: the 3x3 block is not a rotation");
  CheckError("mirror.txt", "1000 -1 0 0 0 0 1 0 0 0 0 1 0\n", ":1: the 3x3 block is not a rotation");
  CheckError("empty.txt", "\n\n", "no poses in odometry file");
  // A 1e300 translation gave drift `inf` with exit 0.
  CheckError("huge.txt", "1000 1 0 0 1e300 0 1 0 0 0 0 1 0\n",
             ":1: a translation component is 1e+300 m, beyond the 2e+07 m of any drive");
  const auto missing = ReadOdometryFile(TempDir() / "does_not_exist.txt");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message.find("cannot open odometry file") != std::string::npos);
}

TEST_CASE("writing into a missing folder fails without leaving a file") {
  const auto path = TempDir() / "no_such_dir_file" / "x.txt";
  std::filesystem::create_directories(TempDir());
  std::ofstream(TempDir() / "no_such_dir_file") << "a plain file, not a folder";
  const std::vector<StampedPose> one = {{1, geometry::SE3()}};
  CHECK_FALSE(WriteOdometryFile(path, one).ok());
  CHECK_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace whiteout::eval
