#include "eval/report/scan_deskew.h"

#include <doctest/doctest.h>

#include "core/estimation/doppler.h"
#include "core/geometry/se3.h"

namespace whiteout::eval::report {
namespace {

using geometry::SE3;

// The sensor drives at 10 m/s along its x (heading 30 deg in ENU) turning at 0.2 rad/s; a
// static point measured 0.1 s after the stamp must land where it lies in the stamp's frame.
TEST_CASE("a point measured during the sweep is moved to the sensor frame at the stamp") {
  boreas::PoseRecord rec;
  rec.T_enu_sensor = SE3(geometry::SO3::Exp(Eigen::Vector3d(0, 0, 0.5236)), Eigen::Vector3d(5, 7, 0));
  rec.velocity_enu = rec.T_enu_sensor.Rotation().Matrix() * Eigen::Vector3d(10, 0, 0);
  rec.angular_velocity_sensor = Eigen::Vector3d(0, 0, 0.2);
  const Eigen::Vector3d p_stamp(20, 4, 0);  // the point in the stamp's sensor frame
  geometry::Vector6d xi;
  xi << 10, 0, 0, 0, 0, 0.2;
  const double dt = 0.1;
  const Eigen::Vector3d q = SE3::Exp(dt * xi).Inverse() * p_stamp;  // as measured at dt
  const TimedPoint tp{q, dt};
  const auto out = DeskewScan(std::span(&tp, 1), rec, 0.0);
  REQUIRE(out.size() == 1);
  CHECK((out[0] - p_stamp).norm() < 1e-9);
  // Without the motion the point would be a metre off.
  CHECK((q - p_stamp).norm() > 0.9);
}

TEST_CASE("a radar target ahead, measured farther by its Doppler shift, comes back to its range") {
  boreas::PoseRecord rec;
  rec.velocity_enu = Eigen::Vector3d(12, 0, 0);  // heading east, sensor x = east
  const double beta = 0.049;
  const Eigen::Vector3d truth(30, 0, 0);
  // Driving toward it, the target ahead is reported beta * 12 m/s = 0.588 m farther.
  const TimedPoint measured{Eigen::Vector3d(30 + beta * 12, 0, 0), 0.0};
  const auto out = DeskewScan(std::span(&measured, 1), rec, beta);
  REQUIRE(out.size() == 1);
  CHECK(out[0].x() == doctest::Approx(truth.x()).epsilon(1e-9));
  CHECK(std::abs(out[0].y()) < 1e-12);
}

}  // namespace
}  // namespace whiteout::eval::report
