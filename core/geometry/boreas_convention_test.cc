#include "core/geometry/boreas_convention.h"

#include <doctest/doctest.h>

#include <fstream>
#include <string>

#include "tests/support/shared_data.h"

namespace whiteout::geometry {
namespace {

// First data row of the real 2021-08-05 lidar_poses.csv, checked against the file below.
constexpr char kFirstRow[] =
    "1628184886518266,623425.5423358922,4848821.001065103,153.8522774607978,"
    "-0.0007490547842665253,0.0006796076110307553,-0.00045132016231723356,"
    "-0.010260319255352897,-0.019729407017131072,0.5777889820736111,";

TEST_CASE("Boreas convention reproduces a hand-worked pose of the real ground truth") {
  std::ifstream in(whiteout::testing::SharedDataPath(
      "boreas-gt/boreas-2021-08-05-13-34/applanix/lidar_poses.csv"));
  REQUIRE(in.good());
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  REQUIRE(row.rfind(kFirstRow, 0) == 0);

  const SE3 T = PoseFromBoreas(Eigen::Vector3d(623425.5423358922, 4848821.001065103,
                                               153.8522774607978),
                               -0.010260319255352897, -0.019729407017131072,
                               0.5777889820736111);
  // R1(roll) R2(pitch) R3(yaw) multiplied out by hand (independent of the implementation).
  Eigen::Matrix3d expected;
  expected << 0.837509268638, 0.546066869483, 0.019728127098,  //
      -0.545974860105, 0.837738755608, -0.010258142420,        //
      -0.022128648364, -0.002179772077, 0.999752755193;
  CHECK((T.Rotation().Matrix() - expected).norm() < 1e-11);
  CHECK(T.Translation().x() == 623425.5423358922);
  CHECK(T.Matrix()(2, 3) == 153.8522774607978);
}

TEST_CASE("Boreas convention: a moving vehicle's ENU velocity points along applanix +y") {
  // Row 913 of the same file, at about 10 m/s; T_applanix_lidar from its calib folder.
  const SO3 C_enu_lidar =
      RotationFromBoreasRollPitchYaw(0.009814389449221049, -0.009400571432794488,
                                     -1.7882948387538486);
  Eigen::Matrix3d C_applanix_lidar;
  C_applanix_lidar << 0.7353640198707580566, -0.6776720285415649414, 0.0,  //
      0.6776720285415649414, 0.7353640198707580566, 0.001000000047497451305,  //
      -0.0006776719819754362106, -0.0007353639812208712101, 1.0;
  const Eigen::Matrix3d C_enu_applanix = C_enu_lidar.Matrix() * C_applanix_lidar.transpose();
  const Eigen::Vector3d v_enu(-8.65539272520666, 5.107420005336776, 0.05208910739452802);
  const Eigen::Vector3d v_applanix = C_enu_applanix.transpose() * v_enu;
  CHECK(v_applanix.y() > 0.99 * v_enu.norm());  // forward
  CHECK(std::abs(v_applanix.x()) < 0.1 * v_enu.norm());
}

TEST_CASE("roll/pitch/yaw extraction inverts the Boreas rotation") {
  for (double r : {-0.3, 0.0, 0.02, 3.1})
    for (double p : {-1.2, -0.01, 0.4})
      for (double y : {-3.0, -0.9, 0.0, 0.57, 2.5}) {
        const SO3 C = RotationFromBoreasRollPitchYaw(r, p, y);
        const RollPitchYaw rpy = BoreasRollPitchYawFromRotation(C);
        CHECK((RotationFromBoreasRollPitchYaw(rpy.roll_rad, rpy.pitch_rad, rpy.yaw_rad)
                   .Matrix() -
               C.Matrix())
                  .norm() < 1e-12);
      }
}

}  // namespace
}  // namespace whiteout::geometry
