// Repeat (paper, Sec. III-A): odometry over a new drive, and each live scan localized
// against the submap of the spatially closest map vertex m with a pose prior
//   T_rm_check = T_r,r' T_r'm'  T_m'm
// (r' the last localized frame, m' its map vertex; covariances compounded), by rigid ICP:
// lidar-to-lidar point-to-plane in SE(3); radar-to-radar point-to-point in SE(2);
// radar-to-lidar point-to-plane in SE(2) against the lidar submap's points near the radar
// plane, flattened into it. The results are Boreas localization estimates T_s1_s2
// (s1: map sensor at the vertex's stamp, s2: live sensor).
#pragma once

#include <functional>
#include <vector>

#include "apps/runner/odometry_config.h"
#include "apps/runner/odometry_runner.h"
#include "core/base/result.h"
#include "core/estimation/icp.h"
#include "core/map/localization_prior.h"
#include "core/map/pose_graph.h"
#include "eval/localization_file.h"
#include "sensors/sequence/sequence.h"

namespace whiteout::runner {

struct LocalizationConfig {
  estimation::IcpConfig icp;
  double map_voxel_size_m = 1.0;       // the submap's search grid; >= the pairing distance
  double min_matched_fraction = 0.3;   // the paper's acceptance test (lidar)
  // Radar-to-lidar: lidar map points kept near the radar plane.
  double max_elevation_rad = 0.05;
  double max_normal_z = 0.5;
  map::LocalizationPriorConfig prior;
  // The first frame's prior: at the first map vertex, within these standard deviations.
  // Until the first success the search reaches as far as initial_gates (on a grid of that
  // cell size): the drive starts near, not at, the map's first vertex.
  double initial_sigma_m = 10.0;
  double initial_sigma_rad = 0.1;
  estimation::AssociationGates initial_gates{3.0, 1.0};
  int initial_offsets = 3;             // starts at 0, +-1, ..., +-3 steps along the heading
  double initial_offset_step_m = 1.0;

  static LocalizationConfig LidarToLidar();
  static LocalizationConfig RadarToRadar();
  static LocalizationConfig RadarToLidar();
};

struct RepeatConfig {
  OdometryConfig odometry;
  LocalizationConfig localization;

  // The pipeline for a live sensor against a map built by `map_sensor`.
  static Result<RepeatConfig> For(sensors::Sensor live, const std::string& map_sensor);
};

struct RepeatResult {
  std::vector<eval::LocalizationEstimate> estimates;  // one per localized live frame
  size_t num_frames = 0, num_localized = 0;
  OdometryRun odometry;
  double seconds_localization = 0.0;
};

// `map` must carry its sensor (teach sets it). The drive is assumed to start at the map's
// first vertex (within the initial prior).
Result<RepeatResult> RunRepeat(const sensors::Sequence& seq, const map::PoseGraph& map,
                               const RepeatConfig& config,
                               const std::function<void(const OdometryProgress&)>& progress = {});

// Radar-to-lidar: the lidar submap (vertex frame) reduced to points within
// max_elevation_rad of the radar plane whose normals are within max_normal_z of
// horizontal, moved into the plane with normals renormalized in it; T_vertex_radar is the
// live radar's pose in the vertex frame (under the localization prior).
cloud::PointCloud FlattenToRadarPlane(const cloud::PointCloud& lidar_submap,
                                      const geometry::SE3& T_vertex_radar,
                                      double max_elevation_rad, double max_normal_z);

}  // namespace whiteout::runner
