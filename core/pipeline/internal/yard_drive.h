// Test drives for the pipeline: a robot driving at constant velocity through the synthetic
// walled yard (core/estimation/internal/synthetic_scene.h), sampled by a lidar or a radar,
// with the true pose of every scan.
#pragma once

#include <cstdint>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/geometry/se3.h"

namespace whiteout::pipeline::internal {

struct YardScan {
  cloud::PointCloud features;  // sensor frame, per-point times
  geometry::SE3 T_r_yard;      // true robot pose at the stamp (maps yard points into r)
};

struct YardDrive {
  geometry::SE3 T_robot_sensor;
  std::vector<YardScan> scans;
};

enum class Place {
  kYard,   // SyntheticScene::Yard(): 50 x 36 m, nine pillars
  kHall,   // somewhere else: a long 80 x 24 m hall with other pillars
};

// Starts at (x0, y0) heading yaw0 in the yard (or the hall), drives at speed_mps turning at yaw_rate_rps;
// a 10 Hz lidar (16 beams) or a 4 Hz radar (planar, Doppler-distorted). Stamps start at
// t0_us.
YardDrive LidarYardDrive(int num_scans, double x0, double y0, double yaw0, double speed_mps,
                         double yaw_rate_rps, int64_t t0_us = 1'600'000'000'000'000,
                         Place place = Place::kYard);
YardDrive RadarYardDrive(int num_scans, double x0, double y0, double yaw0, double speed_mps,
                         double yaw_rate_rps, int64_t t0_us = 1'600'000'000'000'000,
                         Place place = Place::kYard);

// Translation / rotation (rad) distance between two poses.
double TranslationError(const geometry::SE3& a, const geometry::SE3& b);
double RotationError(const geometry::SE3& a, const geometry::SE3& b);

}  // namespace whiteout::pipeline::internal
