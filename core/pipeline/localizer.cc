#include "core/pipeline/localizer.h"

#include <algorithm>
#include <string>

#include "core/pipeline/radar_plane.h"

namespace whiteout::pipeline {

using geometry::Matrix6d;
using geometry::SE3;

LocalizationConfig LocalizationConfig::LidarToLidar() {
  LocalizationConfig c;
  c.icp.residual = estimation::IcpResidual::kPointToPlane;
  c.icp.gates = {1.0, 0.3};
  c.icp.initial_gates = {1.0, 0.3};
  c.map_voxel_size_m = 1.0;
  c.initial_gates = {3.0, 1.0};
  return c;
}

LocalizationConfig LocalizationConfig::RadarToRadar() {
  LocalizationConfig c;
  c.icp.residual = estimation::IcpResidual::kPointToPoint;
  c.icp.planar_motion = true;
  c.icp.loss = estimation::RobustLoss::Cauchy(0.5);
  c.icp.gates = {2.0, 2.0};
  c.icp.initial_gates = {2.0, 2.0};
  c.icp.convergence = {0.001, 0.01, 5};  // as radar odometry: Cauchy steps shrink early
  c.map_voxel_size_m = 2.0;
  c.initial_gates = {5.0, 5.0};
  return c;
}

LocalizationConfig LocalizationConfig::RadarToLidar() {
  LocalizationConfig c = RadarToRadar();
  c.icp.residual = estimation::IcpResidual::kPointToPlane;
  c.icp.gates = {2.0, 1.0};
  c.icp.initial_gates = {2.0, 1.0};
  c.initial_gates = {5.0, 2.0};
  c.min_matched_fraction = 0.2;  // the radar sees past and beyond what the lidar mapped
  return c;
}

Result<LocalizationConfig> LocalizationConfig::For(const std::string& live,
                                                   const std::string& map) {
  if (live == "lidar" && map == "lidar") return LidarToLidar();
  if (live == "radar" && map == "radar") return RadarToRadar();
  if (live == "radar" && map == "lidar") return RadarToLidar();
  return Error{"repeat: no pipeline localizes " + live + " against a " + map +
               " map (lidar-to-lidar, radar-to-radar, radar-to-lidar)"};
}

const char* LocalizationStatusName(LocalizationStatus status) {
  switch (status) {
    case LocalizationStatus::kLocalized: return "localized";
    case LocalizationStatus::kWaitingForMotion: return "waiting for a motion-compensated scan";
    case LocalizationStatus::kNoData: return "no data";
    case LocalizationStatus::kNotConverged: return "not converged";
    case LocalizationStatus::kTooFewMatches: return "too few matches";
  }
  return "unknown";
}

namespace {

// Lidar submaps hold a point every 0.3 m: a 3 m cell of a facade holds ~100.
constexpr int kMaxPointsPerCell = 256;

std::unique_ptr<cloud::VoxelHashMap> MakeGrid(const cloud::PointCloud& points, double voxel_m) {
  auto grid = std::make_unique<cloud::VoxelHashMap>(
      cloud::VoxelHashMapConfig{voxel_m, kMaxPointsPerCell, 0.0});
  for (const cloud::CloudPoint& p : points.points) {
    cloud::MapPoint mp;
    mp.position = p.position;
    mp.normal = p.normal;
    mp.score = p.score;
    grid->Add(mp);
  }
  return grid;
}

Matrix6d Symmetric(const Matrix6d& m) { return 0.5 * (m + m.transpose()); }

}  // namespace

const cloud::VoxelHashMap& Localizer::SubmapGrids::For(map::VertexId m) {
  for (const auto& [id, grid] : grids_)
    if (id == m) return *grid;
  if (grids_.size() >= 4) grids_.pop_front();
  grids_.emplace_back(m, MakeGrid(graph_->vertex(m).submap, voxel_m_));
  return *grids_.back().second;
}

Localizer::Localizer(const LocalizationConfig& config, const map::PoseGraph& map,
                     const map::MapSensor& live)
    : config_(config),
      map_(&map),
      T_rs_live_(live.T_robot_sensor),
      T_s1_r_(map.sensor()->T_robot_sensor.Inverse()),
      flatten_(live.name == "radar" && map.sensor()->name == "lidar"),
      wide_icp_(config.icp),
      grids_(&map, config.map_voxel_size_m),
      wide_grids_(&map, std::max(config.map_voxel_size_m, config.initial_gates.max_pairing_dist_m)) {
  wide_icp_.initial_gates = config.initial_gates;
  wide_icp_.first_num_steps = std::max(wide_icp_.first_num_steps, 10);
  // Far from the answer, Cauchy's k = 0.5 m would ignore the very pairs that pull it in.
  if (wide_icp_.loss.kind == estimation::LossKind::kCauchy)
    wide_icp_.loss = estimation::RobustLoss::Huber(config.initial_gates.max_pairing_dist_m / 2);
}

Result<Localizer> Localizer::Create(const LocalizationConfig& config, const map::PoseGraph& map,
                                    const map::MapSensor& live) {
  if (!map.sensor()) return Error{"repeat: the map does not say which sensor built it"};
  if (live.name == "lidar" && map.sensor()->name != "lidar")
    return Error{"repeat: lidar scans cannot be localized against a " + map.sensor()->name +
                 " map"};
  if (live.name != "lidar" && live.name != "radar")
    return Error{"repeat: the live sensor must be lidar or radar, not '" + live.name + "'"};
  if (!(config.map_voxel_size_m > 0.0) || !(config.min_matched_fraction >= 0.0) ||
      !(config.min_matched_fraction <= 1.0) || config.initial_offsets < 0)
    return Error{"repeat: localization needs map_voxel_size_m > 0, min_matched_fraction in "
                 "[0, 1] and initial_offsets >= 0"};
  return Localizer(config, map, live);
}

Localization Localizer::Localize(const cloud::PointCloud& scan_r, map::VertexId m,
                                 const map::UncertainTransform& T_rm_check, bool search) {
  const LocalizationConfig& lc = config_;
  Localization out;
  out.vertex = m;
  out.vertex_stamp_us = map_->vertex(m).timestamp_us;
  out.T_rm = T_rm_check;
  const map::UncertainTransform T_mr_check = map::Invert(T_rm_check);
  // Radar-to-lidar: the lidar submap cut along the live radar's plane as the prior puts it
  // in the vertex frame (on a grade the vertex's own radar plane is metres off).
  std::unique_ptr<cloud::VoxelHashMap> flat_grid;
  if (flatten_) {
    const double voxel_m = search ? std::max(lc.map_voxel_size_m, lc.initial_gates.max_pairing_dist_m)
                                  : lc.map_voxel_size_m;
    flat_grid = MakeGrid(FlattenToRadarPlane(map_->vertex(m).submap, T_mr_check.T * T_rs_live_,
                                             lc.max_elevation_rad, lc.max_normal_z),
                         voxel_m);
  }
  const cloud::VoxelHashMap& target = flatten_ ? *flat_grid
                                      : search ? wide_grids_.For(m)
                                               : grids_.For(m);
  source_.clear();
  for (const cloud::CloudPoint& p : scan_r.points) source_.push_back(p.position.cast<double>());
  if (target.empty() || source_.empty()) {
    out.status = LocalizationStatus::kNoData;
    out.reason = source_.empty() ? "the live scan has no features"
                                 : "vertex " + std::to_string(m) + "'s submap is empty";
    return out;
  }
  estimation::PosePrior pose_prior{T_mr_check.T,
                                   Symmetric(T_mr_check.covariance) + 1e-9 * Matrix6d::Identity()};
  Result<estimation::IcpResult> solved = Error{"no start converged"};
  if (!search) {
    solved = estimation::RunIcp(lc.icp, source_, target, T_mr_check.T, &pose_prior);
  } else {
    // Where along the road the drive starts is known only roughly, and point-to-plane ICP
    // barely slides along facades: start from offsets along the robot's heading, each
    // widely gated first and then regularly, and keep the one most points agree with.
    const cloud::VoxelHashMap& regular = flatten_ ? target : grids_.For(m);
    for (int k = -lc.initial_offsets; k <= lc.initial_offsets; ++k) {
      const SE3 shift(geometry::SO3(), Eigen::Vector3d(k * lc.initial_offset_step_m, 0, 0));
      auto wide = estimation::RunIcp(wide_icp_, source_, target, T_mr_check.T * shift, &pose_prior);
      if (!wide.ok()) continue;
      auto fine = estimation::RunIcp(lc.icp, source_, regular, wide->T_ts, &pose_prior);
      if (fine.ok() && (!solved.ok() || fine->matched_fraction > solved->matched_fraction))
        solved = std::move(fine);
    }
  }
  if (!solved.ok()) {
    out.status = LocalizationStatus::kNotConverged;
    out.reason = solved.error().message;
    return out;
  }
  out.matched_fraction = solved->matched_fraction;
  if (solved->matched_fraction < lc.min_matched_fraction) {
    out.status = LocalizationStatus::kTooFewMatches;
    out.reason = std::to_string(static_cast<int>(100 * solved->matched_fraction + 0.5)) +
                 " % of the points matched, the acceptance test asks " +
                 std::to_string(static_cast<int>(100 * lc.min_matched_fraction + 0.5)) + " %";
    return out;
  }
  out.status = LocalizationStatus::kLocalized;
  out.T_rm = map::Invert({solved->T_ts, Symmetric(solved->covariance)});
  out.T_s1_s2 = T_s1_r_ * solved->T_ts * T_rs_live_;
  return out;
}

}  // namespace whiteout::pipeline
