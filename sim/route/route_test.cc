#include "sim/route/route.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "sensors/boreas/pose_csv.h"
#include "tests/support/shared_data.h"

namespace whiteout::sim {
namespace {

using testing::SharedDataPath;

const auto kDrive = [] { return SharedDataPath("boreas-gt/boreas-2021-08-05-13-34"); };
const auto kCalib = [] { return SharedDataPath("boreas-calib"); };

TEST_CASE("a window of the real drive uses the real stamps and reproduces the real radar poses") {
  auto route = LoadBoreasRoute(kDrive(), kCalib(), 1000.0, 150.0);
  REQUIRE_MESSAGE(route.ok(), route.error().message);
  CHECK(route->name == "boreas-2021-08-05-13-34");
  auto lidar = boreas::ReadPoseCsv(kDrive() / "applanix/lidar_poses.csv");
  auto radar = boreas::ReadPoseCsv(kDrive() / "applanix/radar_poses.csv");
  REQUIRE(lidar.ok());
  REQUIRE(radar.ok());
  REQUIRE(route->lidar_times_us.size() > 10);
  REQUIRE(route->radar_times_us.size() > 4);
  // Roughly 10 / 4 frames per second over the window's duration.
  const double dur_s = (route->lidar_times_us.back() - route->lidar_times_us.front()) * 1e-6;
  // The real Velodyne runs slightly under 10 Hz (about 103.7 ms a sweep).
  const double lidar_hz = (route->lidar_times_us.size() - 1) / dur_s;
  CHECK(lidar_hz > 9.3);
  CHECK(lidar_hz < 10.1);
  CHECK(std::abs(route->radar_times_us.size() - 4 * dur_s) < 3);
  // The drive's radar extrinsic: z down, 0.21 m above the lidar.
  const geometry::SE3 T_lr = route->T_lidar_radar();
  CHECK((T_lr.Rotation() * Eigen::Vector3d::UnitZ()).z() < -0.999);
  CHECK(T_lr.Translation().z() == doctest::Approx(0.21).epsilon(0.02));
  // Window length along the path.
  double path = 0;
  for (size_t i = 1; i < route->lidar_times_us.size(); ++i)
    path += (route->trajectory.LidarStateAt(route->lidar_times_us[i]).T_enu_sensor.Translation() -
             route->trajectory.LidarStateAt(route->lidar_times_us[i - 1]).T_enu_sensor.Translation())
                .norm();
  CHECK(path == doctest::Approx(150.0).epsilon(0.05));

  // Every stamp is a real one, and at real lidar stamps the pose is the real pose.
  for (int64_t t : route->lidar_times_us) {
    auto it = std::find_if(lidar->begin(), lidar->end(), [&](auto& r) { return r.t_us == t; });
    REQUIRE(it != lidar->end());
    const auto s = route->trajectory.LidarStateAt(t);
    CHECK((s.T_enu_sensor.Translation() - it->T_enu_sensor.Translation()).norm() < 1e-6);
  }
  // The radar poses derived through the real extrinsic match the real radar ground truth:
  // this checks the extrinsic direction, the interpolation between lidar stamps and the
  // angular velocity convention together.
  double max_p = 0, max_r = 0, max_v = 0, sum_v = 0;
  for (int64_t t : route->radar_times_us) {
    auto it = std::find_if(radar->begin(), radar->end(), [&](auto& r) { return r.t_us == t; });
    REQUIRE(it != radar->end());
    const SensorState s = route->trajectory.StateAt(t, route->T_lidar_radar());
    max_p = std::max(max_p, (s.T_enu_sensor.Translation() - it->T_enu_sensor.Translation()).norm());
    max_r = std::max(max_r, (s.T_enu_sensor.Rotation().Inverse() * it->T_enu_sensor.Rotation()).Log().norm());
    max_v = std::max(max_v, (s.velocity_enu - it->velocity_enu).norm());
    sum_v += (s.velocity_enu - it->velocity_enu).norm();
  }
  const double mean_v = sum_v / route->radar_times_us.size();
  MESSAGE("radar pose vs real: max position ", max_p, " m, rotation ", max_r, " rad, velocity ", max_v, " (mean ", mean_v, ")");
  CHECK(max_p < 0.05);
  CHECK(max_r < 0.01);
  // Velocity between 10 Hz samples: the Hermite derivative misses jerks (bumps) of a
  // few m/s^2 over 0.1 s, so individual stamps can be off by ~0.2 m/s; the mean cannot.
  CHECK(max_v < 0.35);
  CHECK(mean_v < 0.08);
  CHECK(route->centerline_enu.size() > 50);
}

TEST_CASE("the file angular velocities are body rates consistent with the attitudes") {
  auto lidar = boreas::ReadPoseCsv(kDrive() / "applanix/lidar_poses.csv");
  REQUIRE(lidar.ok());
  int good = 0, n = 0;
  for (size_t i = 3000; i < 3400; ++i) {
    const auto& a = (*lidar)[i];
    const auto& b = (*lidar)[i + 1];
    const double dt = (b.t_us - a.t_us) * 1e-6;
    const Eigen::Vector3d w_fd = (a.T_enu_sensor.Rotation().Inverse() * b.T_enu_sensor.Rotation()).Log() / dt;
    const Eigen::Vector3d w_file = 0.5 * (a.angular_velocity_sensor + b.angular_velocity_sensor);
    ++n;
    if ((w_fd - w_file).norm() < 0.02 + 0.1 * w_fd.norm()) ++good;
  }
  // A few rows disagree (GNSS/INS rate noise at near standstill); most must agree.
  CHECK(good > 0.8 * n);
}

TEST_CASE("bad windows and folders are errors naming the input") {
  auto r = LoadBoreasRoute(kDrive(), kCalib(), 1e6, 100);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("beyond") != std::string::npos);
  auto missing = LoadBoreasRoute("/nonexistent/drive", kCalib(), 0, 100);
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message.find("/nonexistent/drive") != std::string::npos);
  CHECK_FALSE(LoadBoreasRoute(kDrive(), kCalib(), 0, -5).ok());
}

TEST_CASE("a synthetic route follows its waypoints with the lateral offset and speed profile") {
  auto calib = LoadBoreasCalibration(kCalib());
  REQUIRE(calib.ok());
  SyntheticRouteConfig cfg;
  cfg.waypoints_en = {{0, 0}, {30, 0}, {60, 0}, {100, 30}};
  cfg.cruise_speed_mps = 8;
  cfg.lateral_offset_m = 1.5;
  cfg.calibration = *calib;
  auto route = MakeSyntheticRoute(cfg);
  REQUIRE_MESSAGE(route.ok(), route.error().message);
  CHECK(route->name.rfind("boreas-2021-08-05-", 0) == 0);
  // On the straight first leg the applanix origin sits 1.5 m to the right (south) of y = 0.
  const geometry::SE3 T_lidar_app = calib->T_applanix_lidar.Inverse();
  const int64_t t = route->trajectory.begin_us() + 3000000;
  const SensorState app = route->trajectory.StateAt(t, T_lidar_app);
  CHECK(app.T_enu_sensor.Translation().y() == doctest::Approx(-1.5).epsilon(0.01));
  // Applanix y axis points along the direction of travel (east here).
  CHECK((app.T_enu_sensor.Rotation() * Eigen::Vector3d::UnitY()).x() > 0.999);
  CHECK(app.velocity_enu.x() > 0);
  // Cruise speed is reached and the drive ends at rest.
  double vmax = 0;
  for (int64_t tt : route->lidar_times_us)
    vmax = std::max(vmax, route->trajectory.StateAt(tt, T_lidar_app).velocity_enu.norm());
  CHECK(vmax == doctest::Approx(8.0).epsilon(0.02));
  CHECK(route->trajectory.StateAt(route->trajectory.end_us(), T_lidar_app).velocity_enu.norm() < 0.1);
  CHECK(route->radar_times_us.size() > 20);
  CHECK_FALSE(MakeSyntheticRoute(SyntheticRouteConfig{}).ok());

  // A window of it: only frames between 20 and 50 m of path.
  auto crop = CropRoute(*route, 20.0, 30.0);
  REQUIRE(crop.ok());
  REQUIRE(crop->lidar_times_us.size() > 3);
  const auto p0 = crop->trajectory.LidarStateAt(crop->lidar_times_us.front()).T_enu_sensor.Translation();
  const auto p1 = crop->trajectory.LidarStateAt(crop->lidar_times_us.back()).T_enu_sensor.Translation();
  CHECK((p1 - p0).norm() == doctest::Approx(30.0).epsilon(0.1));
  CHECK(crop->radar_times_us.size() < route->radar_times_us.size());
  CHECK_FALSE(CropRoute(*route, 1e5, 10).ok());
}

}  // namespace
}  // namespace whiteout::sim

namespace whiteout::sim {
namespace {

TEST_CASE("a second drive cropped along the first one's window follows it from its start") {
  auto teach = LoadBoreasRoute(kDrive(), kCalib(), 1000.0, 200.0);
  REQUIRE_MESSAGE(teach.ok(), teach.error().message);
  auto whole = LoadBoreasRoute(SharedDataPath("boreas-gt/boreas-2021-09-02-11-42"), kCalib(), 0.0, 1e6);
  REQUIRE_MESSAGE(whole.ok(), whole.error().message);
  auto repeat = CropRouteAlong(*whole, teach->centerline_enu, 5.0);
  REQUIRE_MESSAGE(repeat.ok(), repeat.error().message);
  REQUIRE(repeat->lidar_times_us.size() > 20);
  const auto& path = teach->centerline_enu;
  double path_len = 0.0;
  for (size_t i = 1; i < path.size(); ++i) path_len += (path[i] - path[i - 1]).head<2>().norm();
  double max_offset = 0.0, driven = 0.0;
  Eigen::Vector3d prev = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < repeat->lidar_times_us.size(); ++i) {
    const Eigen::Vector3d p =
        repeat->trajectory.LidarStateAt(repeat->lidar_times_us[i]).T_enu_sensor.Translation();
    double d = INFINITY;
    for (size_t k = 0; k + 1 < path.size(); ++k) {
      const Eigen::Vector2d a = path[k].head<2>(), ab = path[k + 1].head<2>() - a;
      const double f = std::clamp((p.head<2>() - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (a + f * ab - p.head<2>()).norm());
    }
    max_offset = std::max(max_offset, d);
    if (i > 0) driven += (p - prev).head<2>().norm();
    prev = p;
  }
  CHECK(max_offset <= 5.0);
  // The same stretch of road: its start within a frame's travel of the teach start.
  const Eigen::Vector3d first =
      repeat->trajectory.LidarStateAt(repeat->lidar_times_us.front()).T_enu_sensor.Translation();
  CHECK((first - path.front()).head<2>().norm() < 3.0);
  CHECK(driven == doctest::Approx(path_len).epsilon(0.05));

  std::vector<Eigen::Vector3d> far = path;
  for (auto& p : far) p.x() += 500.0;
  auto none = CropRouteAlong(*whole, far, 5.0);
  REQUIRE_FALSE(none.ok());
  CHECK(none.error().message.find("boreas-2021-09-02-11-42") != std::string::npos);
}

}  // namespace
}  // namespace whiteout::sim
