#include "core/pipeline/internal/yard_drive.h"

#include "core/estimation/internal/synthetic_scene.h"
#include "core/estimation/wnoa_trajectory.h"

namespace whiteout::pipeline::internal {
namespace {

using estimation::TrajectoryState;
using geometry::SE3;

enum class Kind { kLidar, kRadar };

estimation::internal::SyntheticScene Hall() {
  using estimation::internal::Rect;
  estimation::internal::SyntheticScene s;
  s.rects.push_back({2, 0.0, Eigen::Vector2d(-40, -12), Eigen::Vector2d(40, 12)});  // floor
  s.rects.push_back({0, -40.0, Eigen::Vector2d(-12, 0), Eigen::Vector2d(12, 8)});
  s.rects.push_back({0, 40.0, Eigen::Vector2d(-12, 0), Eigen::Vector2d(12, 8)});
  s.rects.push_back({1, -12.0, Eigen::Vector2d(-40, 0), Eigen::Vector2d(40, 8)});
  s.rects.push_back({1, 12.0, Eigen::Vector2d(-40, 0), Eigen::Vector2d(40, 8)});
  // Columns (one face each way is enough for the lidar to see them).
  for (double x = -30.0; x <= 30.0; x += 15.0) {
    s.rects.push_back({0, x, Eigen::Vector2d(5.0, 0.0), Eigen::Vector2d(6.0, 8.0)});
    s.rects.push_back({1, 5.0, Eigen::Vector2d(x, 0.0), Eigen::Vector2d(x + 1.0, 8.0)});
  }
  return s;
}

YardDrive Drive(Kind kind, int num_scans, double x0, double y0, double yaw0, double speed_mps,
                double yaw_rate_rps, int64_t t0_us, Place place) {
  const estimation::internal::SyntheticScene yard =
      place == Place::kYard ? estimation::internal::SyntheticScene::Yard() : Hall();
  YardDrive drive;
  drive.T_robot_sensor = kind == Kind::kLidar
                             ? SE3(geometry::SO3(), Eigen::Vector3d(0.2, 0.0, 1.8))
                             : SE3(geometry::SO3::RotZ(0.02), Eigen::Vector3d(-0.1, 0.0, 1.5));
  const double period_s = kind == Kind::kLidar ? 0.1 : 0.25;
  geometry::Vector6d twist = geometry::Vector6d::Zero();
  twist[0] = speed_mps;
  twist[5] = yaw_rate_rps;
  const geometry::Vector6d w = estimation::VarpiFromRobotTwist(twist);
  const SE3 T_r0_yard = SE3(geometry::SO3::RotZ(yaw0), Eigen::Vector3d(x0, y0, 0.0)).Inverse();
  auto state_at = [&](double t_s, double since_start_s) {
    TrajectoryState s;
    s.t_s = t_s;
    s.w = w;
    s.T_rk = SE3::Exp(since_start_s * w) * T_r0_yard;
    return s;
  };
  estimation::internal::LidarModel lidar;
  lidar.num_azimuths = 512;
  estimation::internal::RadarModel radar;
  for (int i = 0; i < num_scans; ++i) {
    const int64_t stamp_us = t0_us + static_cast<int64_t>(i * period_s * 1e6);
    const double t_s = static_cast<double>(stamp_us) * 1e-6;
    const double since_s = i * period_s;
    // Constant velocity: the WNOA interpolation between two states is exact.
    const estimation::WnoaInterpolator truth(state_at(t_s, since_s),
                                             state_at(t_s + period_s, since_s + period_s));
    YardScan scan;
    scan.T_r_yard = state_at(t_s, since_s).T_rk;
    scan.features =
        kind == Kind::kLidar
            ? estimation::internal::SimulateLidar(yard, truth, drive.T_robot_sensor, stamp_us, lidar)
            : estimation::internal::SimulateRadar(yard, truth, drive.T_robot_sensor, stamp_us, radar);
    drive.scans.push_back(std::move(scan));
  }
  return drive;
}

}  // namespace

YardDrive LidarYardDrive(int n, double x0, double y0, double yaw0, double v, double wz,
                         int64_t t0_us, Place place) {
  return Drive(Kind::kLidar, n, x0, y0, yaw0, v, wz, t0_us, place);
}

YardDrive RadarYardDrive(int n, double x0, double y0, double yaw0, double v, double wz,
                         int64_t t0_us, Place place) {
  return Drive(Kind::kRadar, n, x0, y0, yaw0, v, wz, t0_us, place);
}

double TranslationError(const SE3& a, const SE3& b) {
  return (a * b.Inverse()).Translation().norm();
}

double RotationError(const SE3& a, const SE3& b) {
  return (a * b.Inverse()).Rotation().Log().norm();
}

}  // namespace whiteout::pipeline::internal
