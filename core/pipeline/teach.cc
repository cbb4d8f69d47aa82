#include "core/pipeline/teach.h"

#include <fmt/core.h>

#include <string>
#include <utility>

#include "core/map/map_io.h"

namespace whiteout::pipeline {

using geometry::SE3;

TeachConfig TeachConfig::Lidar() {
  TeachConfig c;
  c.submap.voxel_size_m = 0.3;  // lidar preprocessing's voxel (sensors/lidar)
  return c;
}

TeachConfig TeachConfig::Radar() {
  TeachConfig c;
  c.submap.voxel_size_m = OdometryConfig::Radar().map.min_point_spacing_m;
  return c;
}

Teach::Teach(Odometry odometry, const TeachConfig& config, map::MapSensor sensor)
    : odometry_(std::move(odometry)), config_(config), policy_(config.vertex),
      scans_(config.submap) {
  graph_.SetSensor(std::move(sensor));
}

Result<Teach> Teach::Create(const OdometryConfig& odometry, const TeachConfig& config,
                            map::MapSensor sensor) {
  if (config.submap.num_scans < 1) return Error{"teach: submap.num_scans must be >= 1"};
  if (!(config.vertex.max_translation_m > 0.0) || !(config.vertex.max_rotation_deg > 0.0))
    return Error{"teach: vertex.max_translation_m and vertex.max_rotation_deg must be positive"};
  if (!(config.max_unregistered_fraction >= 0.0 && config.max_unregistered_fraction <= 1.0))
    return Error{"teach: max_unregistered_fraction must lie in [0, 1]"};
  if (sensor.name != "lidar" && sensor.name != "radar")
    return Error{"teach: the map's sensor must be lidar or radar, not '" + sensor.name + "'"};
  auto odom = Odometry::Create(odometry, sensor.T_robot_sensor);
  if (!odom.ok()) return odom.error();
  return Teach(std::move(*odom), config, std::move(sensor));
}

// Vertex 0 has no scans before it: its submap is the first n scans (or fewer, if the next
// vertex or the end comes sooner).
void Teach::FinishFirstSubmap() {
  if (!first_submap_pending_) return;
  map::Vertex& v0 = graph_.mutable_vertex(k_);
  v0.submap = scans_.Build(since_k_.T_a0().Inverse(), v0.timestamp_us);
  first_submap_pending_ = false;
}

Result<TeachFrame> Teach::Push(cloud::PointCloud features) {
  auto out = odometry_.Push(std::move(features));
  if (!out.ok()) return Error{"teach: " + out.error().message};
  const OdometryEstimate& f = out->estimate;
  TeachFrame frame;
  frame.odometry = f;
  const SE3 T_0r = f.T_r0.Inverse();
  scans_.AddScan(std::move(out->scan_r), T_0r);
  if (odometry_.num_scans() == 1) {
    k_ = graph_.AddVertex(map::kTeachRun, f.stamp_us);
    since_k_.Reset(f);
    first_submap_pending_ = true;
    frame.vertex = k_;
    frame.new_vertex = true;
    return frame;
  }
  since_k_.Add(f);
  if (static_cast<int>(scans_.num_scans()) >= config_.submap.num_scans) FinishFirstSubmap();
  const map::UncertainTransform& T_rk = since_k_.T_ra();
  frame.vertex = k_;
  if (!policy_.ShouldCreateVertex(T_rk.T)) return frame;
  const Status valid_edge = map::CheckCovariance(T_rk.covariance).ok()
                                ? map::CheckTransform(T_rk.T)
                                : map::CheckCovariance(T_rk.covariance);
  if (!valid_edge.ok())
    return Error{"teach: the odometry since vertex " + std::to_string(k_) +
                 " is unusable: " + valid_edge.error().message};
  FinishFirstSubmap();
  const map::VertexId next =
      graph_.AddVertex(map::kTeachRun, f.stamp_us, scans_.Build(T_0r, f.stamp_us));
  map::Edge edge;
  edge.from = k_;
  edge.to = next;
  edge.kind = map::EdgeKind::kTemporal;
  edge.T_to_from = T_rk.T;
  edge.covariance = 0.5 * (T_rk.covariance + T_rk.covariance.transpose());
  if (Status st = graph_.AddEdge(edge); !st.ok())
    return Error{"teach: edge " + std::to_string(k_) + " -> " + std::to_string(next) + ": " +
                 st.error().message};
  k_ = next;
  since_k_.Reset(f);
  frame.vertex = k_;
  frame.new_vertex = true;
  return frame;
}

map::PoseGraph Teach::Snapshot() const {
  map::PoseGraph graph = graph_;
  if (first_submap_pending_)
    graph.mutable_vertex(k_).submap =
        scans_.Build(since_k_.T_a0().Inverse(), graph.vertex(k_).timestamp_us);
  return graph;
}

Status Teach::CheckRegistered() const {
  const size_t after_first = odometry_.num_scans() > 0 ? odometry_.num_scans() - 1 : 0;
  if (after_first == 0) return Ok{};
  const double unregistered =
      static_cast<double>(odometry_.num_failed()) / static_cast<double>(after_first);
  if (unregistered > config_.max_unregistered_fraction)
    return Error{fmt::format("teach: odometry registered only {} of {} scans after the first "
                             "({:.0f} % on the motion prior alone, the limit is {:.0f} %): the "
                             "map would not follow the drive",
                             after_first - odometry_.num_failed(), after_first,
                             100 * unregistered, 100 * config_.max_unregistered_fraction)};
  return Ok{};
}

Status Teach::Save(const std::filesystem::path& dir) const {
  if (graph_.num_vertices() == 0) return Error{"teach: no scan yet, no map to save to " + dir.string()};
  if (Status registered = CheckRegistered(); !registered.ok())
    return Error{registered.error().message + "; nothing written to " + dir.string()};
  return map::SaveMap(Snapshot(), dir);
}

}  // namespace whiteout::pipeline
