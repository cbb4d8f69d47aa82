// Synthetic scenes and sensors for estimator tests and benchmarks: a walled yard with a
// floor and box pillars, cast analytically, sampled by a moving lidar or radar whose true
// trajectory is a WNOA interpolation (so the estimator can represent it exactly).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/cloud/point_cloud.h"
#include "core/cloud/voxel_hash_map.h"
#include "core/estimation/wnoa_trajectory.h"

namespace whiteout::estimation::internal {

// An axis-aligned rectangle: coordinate `axis` equals `value`, the other two lie in [lo, hi].
struct Rect {
  int axis;
  double value;
  Eigen::Vector2d lo, hi;  // bounds on the remaining axes, in increasing axis order
};

class SyntheticScene {
 public:
  // Floor z = 0, walls at x = +-25 and y = +-18 (6 m tall), and box pillars.
  static SyntheticScene Yard();

  // Distance along unit direction d from o to the first surface (or a negative value) and
  // the surface normal.
  double Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, Eigen::Vector3d* n) const;
  // Surface points on a grid of the given spacing, with normals (score 1). Only surfaces
  // with z_max >= z_min_m are sampled, and only points with z in [z_min_m, z_max_m].
  std::vector<cloud::MapPoint> Sample(double spacing_m, double z_min_m = -1e9,
                                      double z_max_m = 1e9) const;

  std::vector<Rect> rects;
};

struct LidarModel {
  int num_azimuths = 1024;
  int num_beams = 16;
  double min_elevation_rad = -0.35;
  double max_elevation_rad = 0.17;
  double sweep_s = 0.1;  // stamp is mid-sweep
  double max_range_m = 60.0;
  double beam_time_offset_s = 0.0;  // beam k fires k * this after its azimuth's time
};

struct RadarModel {
  int num_azimuths = 400;
  double period_s = 0.25;  // stamp is mid-scan
  double max_range_m = 80.0;
  double doppler_beta = 0.049;  // measured q = q_true - dq(q_true, w)
  int rays_per_azimuth = 1;     // spread across the 0.9 deg beam, all at the azimuth's time
};

cloud::PointCloud SimulateLidar(const SyntheticScene& scene, const WnoaInterpolator& truth,
                                const SE3& T_rs, int64_t stamp_us, const LidarModel& model);
// Horizontal scan in the sensor plane, one time per azimuth, Doppler-distorted.
cloud::PointCloud SimulateRadar(const SyntheticScene& scene, const WnoaInterpolator& truth,
                                const SE3& T_rs, int64_t stamp_us, const RadarModel& model);

cloud::VoxelHashMap MakeMap(const std::vector<cloud::MapPoint>& points,
                            const cloud::VoxelHashMapConfig& config);

}  // namespace whiteout::estimation::internal
