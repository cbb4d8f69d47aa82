#include "eval/odometry_ground_truth.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>

#include "core/geometry/boreas_convention.h"
#include "sensors/boreas/pose_csv.h"
#include "tests/support/shared_data.h"

namespace whiteout::eval {
namespace {

using geometry::SE3;
namespace fs = std::filesystem;

boreas::PoseRecord Record(int64_t t_us, const Eigen::Vector3d& p, double roll, double pitch,
                          double yaw) {
  boreas::PoseRecord r;
  r.t_us = t_us;
  r.T_enu_sensor = geometry::PoseFromBoreas(p, roll, pitch, yaw);
  r.roll_rad = roll;
  r.pitch_rad = pitch;
  r.yaw_rad = yaw;
  return r;
}

TEST_CASE("SE(3) ground truth is T_applanix_lidar inv(T_enu_lidar), cropped like searchsorted") {
  std::vector<boreas::PoseRecord> lidar;
  for (int k = 1; k <= 10; ++k)
    lidar.push_back(Record(100 * k, {10.0 * k, 2.0, 150.0}, 0.01, -0.02, 0.1 * k));
  const SE3 T_al = SE3::Exp((geometry::Vector6d() << 0.02, -0.01, 0.3, 0, 0, 0.82).finished());
  // Camera span [250, 800]: the first lidar stamp >= 250 is 300; the stamp 800 itself
  // is excluded (numpy's left searchsorted for the end index).
  const auto gt = OdometryGroundTruthSE3(lidar, T_al, CameraSpan{250, 800});
  REQUIRE(gt.size() == 5);
  CHECK(gt.front().t_us == 300);
  CHECK(gt.back().t_us == 700);
  const SE3 expected = T_al * lidar[2].T_enu_sensor.Inverse();
  CHECK((gt.front().T_vi.Matrix() - expected.Matrix()).cwiseAbs().maxCoeff() < 1e-12);
  // The applanix frame's position: p_lidar - C_enu_lidar C_al^T t_al.
  const Eigen::Vector3d p_applanix =
      lidar[2].T_enu_sensor.Translation() -
      lidar[2].T_enu_sensor.Rotation().Matrix() * T_al.Rotation().Matrix().transpose() *
          T_al.Translation();
  CHECK((gt.front().T_vi.Inverse().Translation() - p_applanix).norm() < 1e-9);

  CHECK(OdometryGroundTruthSE3(lidar, T_al, CameraSpan{300, 1000}).size() == 7);
  CHECK(OdometryGroundTruthSE3(lidar, T_al, std::nullopt).size() == 10);
}

TEST_CASE("SE(2) ground truth drops z and rounds roll and pitch to multiples of pi") {
  const std::vector<boreas::PoseRecord> radar = {
      Record(5, {623425.5, 4848821.0, 154.06}, 3.131351979919707, 0.019720866887263266, 0.2368)};
  const auto gt = OdometryGroundTruthSE2(radar);
  REQUIRE(gt.size() == 1);
  const SE3 T_enu_radar = gt[0].T_vi.Inverse();
  CHECK(T_enu_radar.Translation().z() == 0.0);
  CHECK(T_enu_radar.Translation().x() == doctest::Approx(623425.5));
  const Eigen::Matrix3d expected =
      geometry::BoreasR1(std::numbers::pi) * geometry::BoreasR3(0.2368);
  CHECK((T_enu_radar.Rotation().Matrix() - expected).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("real Boreas folders: lidar cropped to the camera span, radar used whole") {
  // From the files' first and last rows: 2021-09-02's first camera stamp
  // 1630597331027681 falls after the first lidar stamp 1630597330954834, so the crop
  // starts at lidar row 2 (1630597331058472); its last camera stamp is after the last
  // lidar stamp, so all remaining 9966 of the 9967 lidar poses are kept.
  const auto gt = LoadOdometryGroundTruth(
      testing::SharedDataPath("boreas-gt/boreas-2021-09-02-11-42"), OdometryDim::kSE3);
  REQUIRE_MESSAGE(gt.ok(), gt.error().message);
  CHECK(gt->cropped_to_camera);
  REQUIRE(gt->poses.size() == 9966);
  CHECK(gt->poses.front().t_us == 1630597331058472);
  CHECK(gt->poses.back().t_us == 1630598364474854);

  // 2021-08-05's radar file stores nanoseconds; stamps come out in microseconds.
  const auto radar = LoadOdometryGroundTruth(
      testing::SharedDataPath("boreas-gt/boreas-2021-08-05-13-34"), OdometryDim::kSE2);
  REQUIRE_MESSAGE(radar.ok(), radar.error().message);
  REQUIRE(radar->poses.size() == 4477);
  CHECK(radar->poses.front().t_us == 1628184886551599);
  for (const auto& p : radar->poses) {
    // Radar z points down: the rotation is R1(pi) R3(yaw), its z axis exactly -z of ENU.
    const Eigen::Matrix3d C = p.T_vi.Rotation().Matrix();
    CHECK(C(2, 2) == doctest::Approx(-1.0).epsilon(1e-12));
    if (std::abs(p.T_vi.Inverse().Translation().z()) > 1e-9) FAIL("radar z not dropped");
  }
}

TEST_CASE("a missing folder or file is an error naming it") {
  const auto none = LoadOdometryGroundTruth("/nonexistent/boreas-x", OdometryDim::kSE3);
  REQUIRE_FALSE(none.ok());
  CHECK(none.error().message == "/nonexistent/boreas-x: no such sequence folder");

  const char* tmp = std::getenv("TEST_TMPDIR");
  const fs::path dir = fs::path(tmp ? tmp : "/tmp") / "boreas-no-calib";
  fs::create_directories(dir / "applanix");
  fs::copy_file(testing::SharedDataPath("boreas-gt/boreas-2021-09-02-11-42/applanix/lidar_poses.csv"),
                dir / "applanix" / "lidar_poses.csv", fs::copy_options::overwrite_existing);
  const auto no_calib = LoadOdometryGroundTruth(dir, OdometryDim::kSE3);
  REQUIRE_FALSE(no_calib.ok());
  CHECK(no_calib.error().message.find("T_applanix_lidar.txt: file does not exist") != std::string::npos);

  fs::create_directories(dir / "calib");
  std::ofstream(dir / "calib" / "T_applanix_lidar.txt") << "1 0 0 0\n0 1 0 0\n0 0 1 0\n";
  const auto short_calib = LoadOdometryGroundTruth(dir, OdometryDim::kSE3);
  REQUIRE_FALSE(short_calib.ok());
  CHECK(short_calib.error().message.find("T_applanix_lidar.txt: found 12") != std::string::npos);

  // No camera stamps at all: the lidar poses are used whole.
  std::ofstream(dir / "calib" / "T_applanix_lidar.txt") << "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  const auto whole = LoadOdometryGroundTruth(dir, OdometryDim::kSE3);
  REQUIRE_MESSAGE(whole.ok(), whole.error().message);
  CHECK_FALSE(whole->cropped_to_camera);
  CHECK(whole->poses.size() == 9967);
}

}  // namespace
}  // namespace whiteout::eval
