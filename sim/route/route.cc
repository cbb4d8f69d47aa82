#include "sim/route/route.h"

#include <optional>

#include <algorithm>
#include <cmath>
#include <ctime>

#include "sensors/boreas/calib_file.h"
#include "sensors/boreas/pose_csv.h"

namespace whiteout::sim {

namespace fs = std::filesystem;
using geometry::SE3;
using geometry::SO3;

namespace {

// Half-open extent of a frame's sweep around its stamp.
int64_t LidarSweepBeforeUs() { return kLidarSweepUs / 2; }
int64_t RadarSweepBeforeUs() { return (kRadarAzimuths / 2 - 1) * kRadarSweepUs / kRadarAzimuths; }
int64_t RadarSweepAfterUs() { return kRadarSweepUs - RadarSweepBeforeUs(); }

// Distance along the trajectory at t (linear between samples' cumulative distance).
double DistanceAt(const Trajectory& tr, const std::vector<double>& cum, int64_t t_us) {
  const auto& s = tr.samples();
  if (t_us <= s.front().t_us) return cum.front();
  if (t_us >= s.back().t_us) return cum.back();
  auto it = std::upper_bound(s.begin(), s.end(), t_us,
                             [](int64_t t, const TrajectorySample& x) { return t < x.t_us; });
  const size_t i1 = static_cast<size_t>(it - s.begin()), i0 = i1 - 1;
  const double f = double(t_us - s[i0].t_us) / double(s[i1].t_us - s[i0].t_us);
  return cum[i0] + f * (cum[i1] - cum[i0]);
}

std::vector<Eigen::Vector3d> Centerline(const Trajectory& tr, int64_t t0, int64_t t1) {
  std::vector<Eigen::Vector3d> out;
  for (const TrajectorySample& s : tr.samples()) {
    if (s.t_us < t0 || s.t_us > t1) continue;
    const Eigen::Vector3d& p = s.T_enu_lidar.Translation();
    if (out.empty() || (p - out.back()).norm() >= 2.0) out.push_back(p);
  }
  const Eigen::Vector3d last = tr.LidarStateAt(t1).T_enu_sensor.Translation();
  if (out.empty() || (last - out.back()).norm() > 0.1) out.push_back(last);
  return out;
}

}  // namespace

std::string BoreasSequenceName(int64_t t_us) {
  const std::time_t t = static_cast<std::time_t>(t_us / 1000000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "boreas-%Y-%m-%d-%H-%M", &tm);
  return buf;
}

Result<boreas::Calibration> LoadBoreasCalibration(const fs::path& calib_folder) {
  auto a = boreas::ReadTransform(calib_folder / "T_applanix_lidar.txt");
  if (!a) return a.error();
  auto r = boreas::ReadTransform(calib_folder / "T_radar_lidar.txt");
  if (!r) return r.error();
  boreas::Calibration c;
  c.T_applanix_lidar = *a;
  c.T_radar_lidar = *r;
  c.has_radar_lidar = true;
  return c;
}

Result<Route> LoadBoreasRoute(const fs::path& gt_folder, const fs::path& calib_folder,
                              double start_m, double length_m) {
  if (!(start_m >= 0) || !(length_m > 0))
    return Error{"route " + gt_folder.string() + ": start_m must be >= 0 and length_m > 0"};
  auto calib = LoadBoreasCalibration(calib_folder);
  if (!calib) return calib.error();
  // A drive's own lidar-to-applanix extrinsic wins over the generic one.
  if (fs::exists(gt_folder / "calib" / "T_applanix_lidar.txt")) {
    auto a = boreas::ReadTransform(gt_folder / "calib" / "T_applanix_lidar.txt");
    if (!a) return a.error();
    calib->T_applanix_lidar = *a;
  }
  auto lidar = boreas::ReadPoseCsv(gt_folder / "applanix" / "lidar_poses.csv");
  if (!lidar) return lidar.error();
  auto radar = boreas::ReadPoseCsv(gt_folder / "applanix" / "radar_poses.csv");
  if (!radar) return radar.error();

  std::vector<TrajectorySample> samples;
  samples.reserve(lidar->size());
  for (const boreas::PoseRecord& r : *lidar) {
    if (!samples.empty() && r.t_us <= samples.back().t_us) continue;  // duplicate stamps
    samples.push_back({r.t_us, r.T_enu_sensor, r.velocity_enu, r.angular_velocity_sensor});
  }
  auto traj = Trajectory::FromSamples(std::move(samples));
  if (!traj) return Error{gt_folder.string() + ": " + traj.error().message};

  const std::vector<double> cum = traj->CumulativeDistanceM();
  const double end_m = start_m + length_m;
  if (start_m >= cum.back())
    return Error{gt_folder.string() + ": start_m " + std::to_string(start_m) +
                 " is beyond the drive's length " + std::to_string(cum.back()) + " m"};

  Route route;
  route.name = gt_folder.filename().string();
  // The drive's own radar extrinsic: the generic calib/T_radar_lidar.txt belongs to a
  // later mounting (about 44 deg of yaw away from these drives' radar ground truth), so
  // the extrinsic written with the sequence is the one the real radar poses imply.
  {
    Eigen::Matrix3d sum_C = Eigen::Matrix3d::Zero();
    Eigen::Vector3d sum_t = Eigen::Vector3d::Zero();
    int n = 0;
    for (const boreas::PoseRecord& r : *radar) {
      if (r.t_us < traj->begin_us() || r.t_us > traj->end_us()) continue;
      const SE3 T_lidar_radar = traj->LidarStateAt(r.t_us).T_enu_sensor.Inverse() * r.T_enu_sensor;
      sum_C += T_lidar_radar.Rotation().Matrix();
      sum_t += T_lidar_radar.Translation();
      ++n;
    }
    if (n < 10) return Error{gt_folder.string() + ": radar_poses.csv does not overlap lidar_poses.csv"};
    calib->T_radar_lidar = SE3(SO3::FromMatrix(sum_C / n), sum_t / n).Inverse();
  }
  if (route.name.empty()) route.name = gt_folder.parent_path().filename().string();
  route.calibration = *calib;
  const int64_t t_lo = traj->begin_us(), t_hi = traj->end_us();
  for (const boreas::PoseRecord& r : *lidar) {
    if (r.t_us - LidarSweepBeforeUs() < t_lo || r.t_us + LidarSweepBeforeUs() > t_hi) continue;
    const double d = DistanceAt(*traj, cum, r.t_us);
    if (d >= start_m && d <= end_m &&
        (route.lidar_times_us.empty() || r.t_us > route.lidar_times_us.back()))
      route.lidar_times_us.push_back(r.t_us);
  }
  for (const boreas::PoseRecord& r : *radar) {
    if (r.t_us - RadarSweepBeforeUs() < t_lo || r.t_us + RadarSweepAfterUs() > t_hi) continue;
    const double d = DistanceAt(*traj, cum, r.t_us);
    if (d >= start_m && d <= end_m &&
        (route.radar_times_us.empty() || r.t_us > route.radar_times_us.back()))
      route.radar_times_us.push_back(r.t_us);
  }
  if (route.lidar_times_us.empty() && route.radar_times_us.empty())
    return Error{gt_folder.string() + ": no lidar or radar frame between " +
                 std::to_string(start_m) + " and " + std::to_string(end_m) + " m"};

  // Keep only the samples the window needs (plus a margin) so the route stays small.
  int64_t f0 = INT64_MAX, f1 = INT64_MIN;
  for (auto* v : {&route.lidar_times_us, &route.radar_times_us}) {
    if (v->empty()) continue;
    f0 = std::min(f0, v->front());
    f1 = std::max(f1, v->back());
  }
  f0 -= 2 * kRadarSweepUs;
  f1 += 2 * kRadarSweepUs;
  std::vector<TrajectorySample> kept;
  const auto& all = traj->samples();
  for (size_t i = 0; i < all.size(); ++i) {
    const bool next_in = i + 1 < all.size() && all[i + 1].t_us >= f0;
    const bool prev_in = i > 0 && all[i - 1].t_us <= f1;
    if ((all[i].t_us >= f0 && all[i].t_us <= f1) || (next_in && all[i].t_us < f0) ||
        (prev_in && all[i].t_us > f1))
      kept.push_back(all[i]);
  }
  auto window = Trajectory::FromSamples(std::move(kept));
  if (!window) return Error{gt_folder.string() + ": " + window.error().message};
  route.trajectory = std::move(*window);
  route.centerline_enu = Centerline(route.trajectory, f0, f1);
  return route;
}

Result<Route> MakeSyntheticRoute(const SyntheticRouteConfig& cfg) {
  const auto& w = cfg.waypoints_en;
  if (w.size() < 2) return Error{"synthetic route: needs at least two waypoints"};
  if (!(cfg.cruise_speed_mps > 0) || !(cfg.accel_mps2 > 0))
    return Error{"synthetic route: cruise_speed_mps and accel_mps2 must be positive"};
  for (size_t i = 1; i < w.size(); ++i)
    if ((w[i] - w[i - 1]).norm() < 0.5)
      return Error{"synthetic route: waypoints " + std::to_string(i - 1) + " and " +
                   std::to_string(i) + " are closer than 0.5 m"};

  // Dense Catmull-Rom polyline through the waypoints (ends duplicated).
  std::vector<Eigen::Vector2d> dense;
  for (size_t i = 0; i + 1 < w.size(); ++i) {
    const Eigen::Vector2d p0 = w[i == 0 ? 0 : i - 1], p1 = w[i], p2 = w[i + 1];
    const Eigen::Vector2d p3 = w[std::min(i + 2, w.size() - 1)];
    const int n = std::max(2, int((p2 - p1).norm() / 0.05));
    for (int k = 0; k < n; ++k) {
      const double t = double(k) / n, t2 = t * t, t3 = t2 * t;
      dense.push_back(0.5 * ((2 * p1) + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t2 +
                             (-p0 + 3 * p1 - 3 * p2 + p3) * t3));
    }
  }
  dense.push_back(w.back());
  std::vector<double> arc(dense.size(), 0.0);
  for (size_t i = 1; i < dense.size(); ++i) arc[i] = arc[i - 1] + (dense[i] - dense[i - 1]).norm();
  const double length = arc.back();

  // Trapezoidal speed profile from rest to rest.
  const double vmax = std::min(cfg.cruise_speed_mps, std::sqrt(cfg.accel_mps2 * length));
  const double t_acc = vmax / cfg.accel_mps2, d_acc = 0.5 * vmax * t_acc;
  const double t_cruise = (length - 2 * d_acc) / vmax;
  const double total_s = 2 * t_acc + t_cruise;
  auto profile = [&](double t, double* s, double* v) {
    if (t < t_acc) { *v = cfg.accel_mps2 * t; *s = 0.5 * cfg.accel_mps2 * t * t; }
    else if (t < t_acc + t_cruise) { *v = vmax; *s = d_acc + vmax * (t - t_acc); }
    else {
      const double r = std::max(0.0, total_s - t);
      *v = cfg.accel_mps2 * r;
      *s = length - 0.5 * cfg.accel_mps2 * r * r;
    }
  };
  auto at_arc = [&](double s, Eigen::Vector2d* p, Eigen::Vector2d* dir) {
    s = std::clamp(s, 0.0, length);
    size_t i = size_t(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
    i = std::clamp<size_t>(i, 1, dense.size() - 1);
    const double seg = arc[i] - arc[i - 1];
    const double f = seg > 0 ? (s - arc[i - 1]) / seg : 0.0;
    *p = dense[i - 1] + f * (dense[i] - dense[i - 1]);
    // Tangent from a +-1 m chord: smooth heading without curvature noise.
    auto point = [&](double q) {
      q = std::clamp(q, 0.0, length);
      size_t j = size_t(std::upper_bound(arc.begin(), arc.end(), q) - arc.begin());
      j = std::clamp<size_t>(j, 1, dense.size() - 1);
      const double sg = arc[j] - arc[j - 1];
      const double g = sg > 0 ? (q - arc[j - 1]) / sg : 0.0;
      return Eigen::Vector2d(dense[j - 1] + g * (dense[j] - dense[j - 1]));
    };
    *dir = (point(s + 1.0) - point(s - 1.0)).normalized();
  };

  const SE3& T_app_lidar = cfg.calibration.T_applanix_lidar;
  const int64_t step_us = 20000;
  const int64_t n = int64_t(total_s * 1e6 / step_us) + 1;
  std::vector<double> yaw(n);
  std::vector<Eigen::Vector3d> pos(n), vel(n);
  for (int64_t k = 0; k < n; ++k) {
    const double t = k * step_us * 1e-6;
    double s, v;
    profile(t, &s, &v);
    Eigen::Vector2d p, d;
    at_arc(s, &p, &d);
    const Eigen::Vector2d right(d.y(), -d.x());
    p += cfg.lateral_offset_m * right;
    pos[k] = {p.x(), p.y(), cfg.altitude_m};
    vel[k] = {v * d.x(), v * d.y(), 0.0};
    yaw[k] = std::atan2(d.y(), d.x());
    if (k > 0) yaw[k] = yaw[k - 1] + std::remainder(yaw[k] - yaw[k - 1], 2 * M_PI);
  }
  std::vector<TrajectorySample> samples(n);
  for (int64_t k = 0; k < n; ++k) {
    const double psi = yaw[k];
    // Applanix frame: x right, y forward, z up.
    Eigen::Matrix3d C;
    C.col(0) = Eigen::Vector3d(std::sin(psi), -std::cos(psi), 0);
    C.col(1) = Eigen::Vector3d(std::cos(psi), std::sin(psi), 0);
    C.col(2) = Eigen::Vector3d::UnitZ();
    const SE3 T_enu_app(SO3::FromMatrix(C), pos[k]);
    const int64_t kp = std::min(k + 1, n - 1), km = std::max<int64_t>(k - 1, 0);
    const double yaw_rate = (yaw[kp] - yaw[km]) / ((kp - km) * step_us * 1e-6);
    const Eigen::Vector3d w_app(0, 0, yaw_rate);
    TrajectorySample& smp = samples[k];
    smp.t_us = cfg.start_us + k * step_us;
    smp.T_enu_lidar = T_enu_app * T_app_lidar;
    smp.velocity_enu = vel[k] + C * w_app.cross(T_app_lidar.Translation());
    smp.angular_velocity_lidar = T_app_lidar.Rotation().Inverse() * w_app;
  }
  auto traj = Trajectory::FromSamples(std::move(samples));
  if (!traj) return Error{"synthetic route: " + traj.error().message};

  Route route;
  route.name = BoreasSequenceName(cfg.start_us);
  route.calibration = cfg.calibration;
  route.trajectory = std::move(*traj);
  const int64_t t0 = route.trajectory.begin_us(), t1 = route.trajectory.end_us();
  for (int64_t t = t0 + kLidarSweepUs; t + kLidarSweepUs <= t1; t += kLidarSweepUs)
    route.lidar_times_us.push_back(t);
  for (int64_t t = t0 + kRadarSweepUs; t + kRadarSweepUs <= t1; t += kRadarSweepUs)
    route.radar_times_us.push_back(t);
  if (route.lidar_times_us.empty() || route.radar_times_us.empty())
    return Error{"synthetic route: too short for one radar sweep (" + std::to_string(total_s) +
                 " s)"};
  route.centerline_enu = Centerline(route.trajectory, t0, t1);
  return route;
}

Result<Route> CropRoute(const Route& route, double start_m, double length_m) {
  if (!(start_m >= 0) || !(length_m > 0))
    return Error{"route " + route.name + ": start_m must be >= 0 and length_m > 0"};
  const std::vector<double> cum = route.trajectory.CumulativeDistanceM();
  if (start_m >= cum.back())
    return Error{"route " + route.name + ": start_m " + std::to_string(start_m) +
                 " is beyond the route's length " + std::to_string(cum.back()) + " m"};
  Route out = route;
  auto keep = [&](const std::vector<int64_t>& in, std::vector<int64_t>* kept) {
    kept->clear();
    for (int64_t t : in) {
      const double d = DistanceAt(route.trajectory, cum, t);
      if (d >= start_m && d <= start_m + length_m) kept->push_back(t);
    }
  };
  keep(route.lidar_times_us, &out.lidar_times_us);
  keep(route.radar_times_us, &out.radar_times_us);
  if (out.lidar_times_us.empty() && out.radar_times_us.empty())
    return Error{"route " + route.name + ": no frame between " + std::to_string(start_m) +
                 " and " + std::to_string(start_m + length_m) + " m"};
  int64_t f0 = INT64_MAX, f1 = INT64_MIN;
  for (auto* v : {&out.lidar_times_us, &out.radar_times_us}) {
    if (v->empty()) continue;
    f0 = std::min(f0, v->front());
    f1 = std::max(f1, v->back());
  }
  out.centerline_enu = Centerline(route.trajectory, f0 - 2 * kRadarSweepUs, f1 + 2 * kRadarSweepUs);
  return out;
}

namespace {

// Horizontal distance from p to the polyline and the arc length of its closest point;
// nullopt where that point is the polyline's start or end reached from beyond it.
std::optional<std::pair<double, double>> ProjectOntoPath(const std::vector<Eigen::Vector3d>& path,
                                                         const Eigen::Vector3d& p) {
  double best_d = INFINITY, best_s = 0.0, s0 = 0.0;
  bool best_outside = true;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a = path[i].head<2>(), ab = path[i + 1].head<2>() - a;
    const double len = ab.norm();
    if (len > 1e-9) {
      const double f = (p.head<2>() - a).dot(ab) / (len * len);
      const double fc = std::clamp(f, 0.0, 1.0);
      const double d = (a + fc * ab - p.head<2>()).norm();
      if (d < best_d) {
        best_d = d;
        best_s = s0 + fc * len;
        best_outside = (i == 0 && f < 0.0) || (i + 2 == path.size() && f > 1.0);
      }
    }
    s0 += len;
  }
  if (best_outside) return std::nullopt;
  return std::make_pair(best_d, best_s);
}

}  // namespace

std::vector<Eigen::Vector3d> LidarFramePath(const Route& route) {
  std::vector<Eigen::Vector3d> path;
  path.reserve(route.lidar_times_us.size());
  for (int64_t t : route.lidar_times_us)
    path.push_back(route.trajectory.LidarStateAt(t).T_enu_sensor.Translation());
  return path;
}

Result<Route> CropRouteAlong(const Route& route, const std::vector<Eigen::Vector3d>& path_enu,
                             double max_offset_m) {
  if (path_enu.size() < 2) return Error{"route " + route.name + ": the path to follow has < 2 points"};
  if (!(max_offset_m > 0)) return Error{"route " + route.name + ": max_offset_m must be > 0"};
  // Sample the drive every 0.1 s: the longest run of samples along the path sets the window.
  struct Run { int64_t t0, t1; };
  std::optional<Run> best, current;
  const int64_t step_us = 100000;
  for (int64_t t = route.trajectory.begin_us(); t <= route.trajectory.end_us(); t += step_us) {
    const Eigen::Vector3d p = route.trajectory.LidarStateAt(t).T_enu_sensor.Translation();
    const auto proj = ProjectOntoPath(path_enu, p);
    if (proj && proj->first <= max_offset_m) {
      if (!current) current = Run{t, t};
      current->t1 = t;
    } else if (current) {
      if (!best || current->t1 - current->t0 > best->t1 - best->t0) best = current;
      current.reset();
    }
  }
  if (current && (!best || current->t1 - current->t0 > best->t1 - best->t0)) best = current;
  if (!best) return Error{"route " + route.name + ": no part of the drive follows the path within " +
                          std::to_string(max_offset_m) + " m"};
  Route out = route;
  auto keep = [&](const std::vector<int64_t>& in, std::vector<int64_t>* kept) {
    kept->clear();
    for (int64_t t : in)
      if (t >= best->t0 && t <= best->t1) kept->push_back(t);
  };
  keep(route.lidar_times_us, &out.lidar_times_us);
  keep(route.radar_times_us, &out.radar_times_us);
  if (out.lidar_times_us.empty() && out.radar_times_us.empty())
    return Error{"route " + route.name + ": no frame follows the path"};
  out.centerline_enu = Centerline(route.trajectory, best->t0 - 2 * kRadarSweepUs, best->t1 + 2 * kRadarSweepUs);
  return out;
}

}  // namespace whiteout::sim
