#include "eval/report/scan_deskew.h"

#include "core/estimation/doppler.h"
#include "core/geometry/se3.h"

namespace whiteout::eval::report {

std::vector<Eigen::Vector3d> DeskewScan(std::span<const TimedPoint> points,
                                        const boreas::PoseRecord& at_stamp, double doppler_beta) {
  // The sensor's body twist [v; omega] in its own frame: T_enu_s(t + dt) = T_enu_s(t) Exp(dt xi).
  geometry::Vector6d xi;
  xi.head<3>() = at_stamp.T_enu_sensor.Rotation().Matrix().transpose() * at_stamp.velocity_enu;
  xi.tail<3>() = at_stamp.angular_velocity_sensor;
  // A static point's apparent velocity in the sensor frame is -(v + omega x q): varpi = -xi.
  const geometry::Vector6d varpi = -xi;
  const geometry::Matrix6d identity = geometry::Matrix6d::Identity();
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const TimedPoint& p : points) {
    Eigen::Vector3d q = p.q_s;
    if (doppler_beta != 0.0)
      q += estimation::ComputeDopplerCorrection(q, identity, varpi, doppler_beta).dq_s;
    out.push_back(geometry::SE3::Exp(p.dt_s * xi) * q);
  }
  return out;
}

}  // namespace whiteout::eval::report
