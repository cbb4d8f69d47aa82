#include "core/geometry/boreas_convention.h"

#include <algorithm>
#include <cmath>

namespace whiteout::geometry {

Eigen::Matrix3d BoreasR1(double r) {
  const double c = std::cos(r), s = std::sin(r);
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, c, s, 0, -s, c;
  return m;
}

Eigen::Matrix3d BoreasR2(double p) {
  const double c = std::cos(p), s = std::sin(p);
  Eigen::Matrix3d m;
  m << c, 0, -s, 0, 1, 0, s, 0, c;
  return m;
}

Eigen::Matrix3d BoreasR3(double y) {
  const double c = std::cos(y), s = std::sin(y);
  Eigen::Matrix3d m;
  m << c, s, 0, -s, c, 0, 0, 0, 1;
  return m;
}

SO3 RotationFromBoreasRollPitchYaw(double roll_rad, double pitch_rad, double yaw_rad) {
  return SO3::FromMatrix(BoreasR1(roll_rad) * BoreasR2(pitch_rad) * BoreasR3(yaw_rad));
}

SE3 PoseFromBoreas(const Eigen::Vector3d& position_enu, double roll_rad, double pitch_rad,
                   double yaw_rad) {
  return SE3(RotationFromBoreasRollPitchYaw(roll_rad, pitch_rad, yaw_rad), position_enu);
}

RollPitchYaw BoreasRollPitchYawFromRotation(const SO3& C_enu_sensor) {
  // C = R1(r) R2(p) R3(y) expands to
  //   [ cp cy,              cp sy,             -sp   ]
  //   [ sr sp cy - cr sy,   sr sp sy + cr cy,   sr cp]
  //   [ cr sp cy + sr sy,   cr sp sy - sr cy,   cr cp]
  const Eigen::Matrix3d& C = C_enu_sensor.Matrix();
  RollPitchYaw out;
  out.pitch_rad = std::asin(std::clamp(-C(0, 2), -1.0, 1.0));
  out.roll_rad = std::atan2(C(1, 2), C(2, 2));
  out.yaw_rad = std::atan2(C(0, 1), C(0, 0));
  return out;
}

}  // namespace whiteout::geometry
