// A route to simulate: a continuous trajectory plus the sensor frame times along it
// and the extrinsics that place each sensor on the vehicle.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "sensors/boreas/calibration.h"
#include "sim/route/trajectory.h"

namespace whiteout::sim {

inline constexpr int64_t kLidarSweepUs = 100000;  // 10 Hz
inline constexpr int64_t kRadarSweepUs = 250000;  // 4 Hz
inline constexpr int kRadarAzimuths = 400;

struct Route {
  std::string name;        // Boreas folder name, e.g. "boreas-2021-08-05-13-34"
  Trajectory trajectory;   // lidar frame; covers every sweep of every frame below
  std::vector<int64_t> lidar_times_us;  // mid-sweep stamps, ascending
  std::vector<int64_t> radar_times_us;  // stamps of azimuth floor(M/2) - 1, ascending
  boreas::Calibration calibration;      // T_applanix_lidar and T_radar_lidar
  // Lidar positions every ~2 m over the simulated span (what the world is built along).
  std::vector<Eigen::Vector3d> centerline_enu;

  geometry::SE3 T_lidar_radar() const { return calibration.T_radar_lidar.Inverse(); }
};

// A window of a real Boreas drive: `gt_folder` holds applanix/lidar_poses.csv and
// applanix/radar_poses.csv (optionally calib/T_applanix_lidar.txt); `calib_folder` holds
// the real T_applanix_lidar.txt / T_radar_lidar.txt. Frames are the real lidar and radar
// timestamps whose vehicle position lies between start_m and start_m + length_m of path.
// T_radar_lidar is the drive's own, estimated from its lidar and radar ground truth
// (the generic file is from a later radar mounting); T_applanix_lidar is the drive's
// calib/T_applanix_lidar.txt when present.
Result<Route> LoadBoreasRoute(const std::filesystem::path& gt_folder,
                              const std::filesystem::path& calib_folder, double start_m,
                              double length_m);

// A spline through waypoints for small tests: accelerate from rest, cruise, stop.
struct SyntheticRouteConfig {
  std::vector<Eigen::Vector2d> waypoints_en;  // east, north (metres); at least two
  double altitude_m = 150.0;
  double cruise_speed_mps = 8.0;
  double accel_mps2 = 2.0;
  double lateral_offset_m = 0.0;  // to the right of the path (a repeat's lane offset)
  int64_t start_us = 1628184900000000;  // 2021-08-05, before the radar upgrade
  boreas::Calibration calibration;      // usually the real one (LoadBoreasCalibration)
};
Result<Route> MakeSyntheticRoute(const SyntheticRouteConfig& config);

// The frames of `route` whose vehicle position lies between start_m and start_m + length_m
// of path (the centerline is cut to match); an error if none do.
Result<Route> CropRoute(const Route& route, double start_m, double length_m);

// The lidar positions at the route's lidar frames: the path a repeat follows so that it
// starts at the teach's first frame (the centerline reaches half a second further).
std::vector<Eigen::Vector3d> LidarFramePath(const Route& route);

// The frames of `route` (a repeat drive) whose vehicle position projects inside `path_enu`
// (another drive's centerline, the teach) within max_offset_m of it, horizontally; of
// several such passes, the longest. An error if no frame does.
Result<Route> CropRouteAlong(const Route& route, const std::vector<Eigen::Vector3d>& path_enu,
                             double max_offset_m);

// The real Boreas extrinsics from a folder with T_applanix_lidar.txt and T_radar_lidar.txt.
Result<boreas::Calibration> LoadBoreasCalibration(const std::filesystem::path& calib_folder);

// "boreas-YYYY-MM-DD-HH-MM" for a UTC time.
std::string BoreasSequenceName(int64_t t_us);

}  // namespace whiteout::sim
