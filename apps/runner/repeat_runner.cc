#include "apps/runner/repeat_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <memory>
#include <string>
#include <utility>

#include "apps/runner/teach_runner.h"
#include "core/cloud/voxel_hash_map.h"
#include "core/map/uncertain_transform.h"

namespace whiteout::runner {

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

Result<RepeatConfig> RepeatConfig::For(sensors::Sensor live, const std::string& map_sensor) {
  RepeatConfig c;
  const bool lidar = live == sensors::Sensor::kLidar;
  c.odometry = lidar ? OdometryConfig::Lidar() : OdometryConfig::Radar();
  if (lidar && map_sensor == "lidar") {
    c.localization = LocalizationConfig::LidarToLidar();
  } else if (!lidar && map_sensor == "radar") {
    c.localization = LocalizationConfig::RadarToRadar();
  } else if (!lidar && map_sensor == "lidar") {
    c.localization = LocalizationConfig::RadarToLidar();
  } else {
    return Error{"repeat: no pipeline localizes " + std::string(lidar ? "lidar" : "radar") +
                 " against a " + map_sensor + " map (lidar-to-lidar, radar-to-radar, "
                 "radar-to-lidar)"};
  }
  return c;
}

cloud::PointCloud FlattenToRadarPlane(const cloud::PointCloud& lidar_submap,
                                      const SE3& T_vertex_radar, double max_elevation_rad,
                                      double max_normal_z) {
  const SE3& T_robot_radar = T_vertex_radar;
  const cloud::PointCloud& lidar_submap_r = lidar_submap;
  cloud::PointCloud out;
  out.stamp_us = lidar_submap_r.stamp_us;
  const SE3 T_radar_robot = T_robot_radar.Inverse();
  const Eigen::Matrix3d C_rs = T_robot_radar.Rotation().Matrix();
  const Eigen::Matrix3d C_sr = C_rs.transpose();
  for (const cloud::CloudPoint& p : lidar_submap_r.points) {
    Eigen::Vector3d q = T_radar_robot * p.position.cast<double>();
    Eigen::Vector3d n = C_sr * p.normal.cast<double>();
    const double range_xy = std::hypot(q.x(), q.y());
    if (range_xy < 1e-3 || std::abs(std::atan2(q.z(), range_xy)) >= max_elevation_rad) continue;
    if (std::abs(n.z()) >= max_normal_z) continue;
    q.z() = 0.0;
    n.z() = 0.0;
    if (n.norm() < 1e-6) continue;
    n.normalize();
    cloud::CloudPoint f = p;
    f.score = 1.0f;  // the lidar planarity says nothing of how the radar sees the surface
    f.position = (T_robot_radar * q).cast<float>();
    f.normal = (C_rs * n).cast<float>();
    out.points.push_back(f);
  }
  return out;
}

namespace {

// Search grids of the submaps in use, built on first use (the live drive moves along the
// chain, so a handful suffices).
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

class SubmapGrids {
 public:
  SubmapGrids(const map::PoseGraph& graph, double voxel_m) : graph_(graph), voxel_m_(voxel_m) {}

  const cloud::VoxelHashMap& For(map::VertexId m) {
    for (const auto& [id, grid] : grids_)
      if (id == m) return *grid;
    if (grids_.size() >= 4) grids_.pop_front();
    auto grid = MakeGrid(graph_.vertex(m).submap, voxel_m_);
    grids_.emplace_back(m, std::move(grid));
    return *grids_.back().second;
  }

 private:
  const map::PoseGraph& graph_;
  double voxel_m_;
  std::deque<std::pair<map::VertexId, std::unique_ptr<cloud::VoxelHashMap>>> grids_;
};

Matrix6d Symmetric(const Matrix6d& m) { return 0.5 * (m + m.transpose()); }

}  // namespace

Result<RepeatResult> RunRepeat(const sensors::Sequence& seq, const map::PoseGraph& map,
                               const RepeatConfig& config,
                               const std::function<void(const OdometryProgress&)>& progress) {
  if (!map.sensor()) return Error{"repeat: the map does not say which sensor built it"};
  const std::vector<map::VertexId> teach = map.RunVertices(map::kTeachRun);
  if (teach.empty()) return Error{"repeat: the map has no teach vertices"};
  const bool live_lidar = config.odometry.sensor == sensors::Sensor::kLidar;
  const std::string& map_sensor = map.sensor()->name;
  if (live_lidar && map_sensor != "lidar")
    return Error{"repeat: lidar scans cannot be localized against a " + map_sensor + " map"};
  const bool flatten = !live_lidar && map_sensor == "lidar";
  auto T_rs_live = RobotFromSensor(seq, config.odometry.sensor);
  if (!T_rs_live.ok()) return T_rs_live.error();
  const SE3 T_s1_r = map.sensor()->T_robot_sensor.Inverse();
  const LocalizationConfig& lc = config.localization;
  SubmapGrids grids(map, lc.map_voxel_size_m);
  SubmapGrids wide_grids(map, std::max(lc.map_voxel_size_m, lc.initial_gates.max_pairing_dist_m));
  estimation::IcpConfig wide_icp = lc.icp;
  wide_icp.initial_gates = lc.initial_gates;
  wide_icp.first_num_steps = std::max(wide_icp.first_num_steps, 10);
  // Far from the answer, Cauchy's k = 0.5 m would ignore the very pairs that pull it in.
  if (wide_icp.loss.kind == estimation::LossKind::kCauchy)
    wide_icp.loss = estimation::RobustLoss::Huber(lc.initial_gates.max_pairing_dist_m / 2);
  bool localized_once = false;

  RepeatResult out;
  map::VertexId m_prime = teach.front();
  Matrix6d initial = Matrix6d::Zero();
  initial.diagonal().head<3>().setConstant(lc.initial_sigma_m * lc.initial_sigma_m);
  initial.diagonal().tail<3>().setConstant(lc.initial_sigma_rad * lc.initial_sigma_rad);
  map::UncertainTransform T_rprime_mprime{SE3(), initial};  // last localized frame r'
  OdometrySince since_rprime;  // T_r,r': the live frame relative to r'
  bool first = true;
  std::vector<Eigen::Vector3d> source;

  auto observer = [&](const OdometryFrame& f, const cloud::PointCloud& scan_r) -> Status {
    if (first) {
      since_rprime.Reset(f);
      first = false;
    } else {
      since_rprime.Add(f);
    }
    ++out.num_frames;
    // The first scan is not motion compensated (its motion is unknown until the second):
    // the first localization waits for a compensated one.
    if (!localized_once && !f.registered) return Ok{};
    const auto t0 = std::chrono::steady_clock::now();
    auto prior = map::FindClosestMapVertex(map, m_prime, map::Compose(since_rprime.T_ra(), T_rprime_mprime),
                                           lc.prior);
    if (!prior.ok()) return Error{seq.Name() + ": localization prior: " + prior.error().message};
    const map::UncertainTransform T_mr_check = map::Invert(prior->T_rm_check);
    // Radar-to-lidar: the lidar submap cut along the live radar's plane as the prior puts
    // it in the vertex frame (on a grade the vertex's own radar plane is metres off).
    std::unique_ptr<cloud::VoxelHashMap> flat_grid;
    if (flatten) {
      const double voxel_m = localized_once
                                 ? lc.map_voxel_size_m
                                 : std::max(lc.map_voxel_size_m, lc.initial_gates.max_pairing_dist_m);
      flat_grid = MakeGrid(FlattenToRadarPlane(map.vertex(prior->m).submap,
                                               T_mr_check.T * (*T_rs_live),
                                               lc.max_elevation_rad, lc.max_normal_z),
                           voxel_m);
    }
    const cloud::VoxelHashMap& target = flatten          ? *flat_grid
                                        : localized_once ? grids.For(prior->m)
                                                         : wide_grids.For(prior->m);
    source.clear();
    for (const cloud::CloudPoint& p : scan_r.points) source.push_back(p.position.cast<double>());
    estimation::PosePrior pose_prior{T_mr_check.T,
                                     Symmetric(T_mr_check.covariance) + 1e-9 * Matrix6d::Identity()};
    Result<estimation::IcpResult> solved = Error{"empty submap or scan"};
    if (!target.empty() && !source.empty()) {
      if (localized_once) {
        solved = estimation::RunIcp(lc.icp, source, target, T_mr_check.T, &pose_prior);
      } else {
        // Where along the road the drive starts is known only roughly, and point-to-plane
        // ICP barely slides along facades: start from offsets along the robot's heading,
        // each widely gated first and then regularly, and keep the one most points agree
        // with.
        const cloud::VoxelHashMap& regular = flatten ? target : grids.For(prior->m);
        for (int k = -lc.initial_offsets; k <= lc.initial_offsets; ++k) {
          const SE3 shift(geometry::SO3(), Eigen::Vector3d(k * lc.initial_offset_step_m, 0, 0));
          auto wide = estimation::RunIcp(wide_icp, source, target, T_mr_check.T * shift,
                                         &pose_prior);
          if (!wide.ok()) continue;
          auto fine = estimation::RunIcp(lc.icp, source, regular, wide->T_ts, &pose_prior);
          if (fine.ok() && (!solved.ok() || fine->matched_fraction > solved->matched_fraction))
            solved = std::move(fine);
        }
      }
    }
    out.seconds_localization +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!solved.ok() || solved->matched_fraction < lc.min_matched_fraction) return Ok{};
    const map::UncertainTransform T_rm = map::Invert({solved->T_ts, Symmetric(solved->covariance)});
    localized_once = true;
    m_prime = prior->m;
    T_rprime_mprime = T_rm;
    since_rprime.Reset(f);
    eval::LocalizationEstimate e;
    e.t_test_us = f.stamp_us;
    e.t_ref_us = map.vertex(prior->m).timestamp_us;
    e.T_s1_s2 = T_s1_r * solved->T_ts * (*T_rs_live);
    out.estimates.push_back(e);
    ++out.num_localized;
    return Ok{};
  };

  auto run = RunOdometry(seq, config.odometry, 0, 0, progress, observer);
  if (!run.ok()) return run.error();
  out.odometry = std::move(*run);
  return out;
}

}  // namespace whiteout::runner
