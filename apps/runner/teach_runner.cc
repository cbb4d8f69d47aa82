#include "apps/runner/teach_runner.h"

#include <deque>
#include <string>

#include "core/map/uncertain_transform.h"

namespace whiteout::runner {

using geometry::Matrix6d;
using geometry::SE3;

TeachConfig TeachConfig::Lidar() {
  TeachConfig c;
  c.odometry = OdometryConfig::Lidar();
  c.submap.voxel_size_m = c.odometry.lidar.voxel_size_m;
  return c;
}

TeachConfig TeachConfig::Radar() {
  TeachConfig c;
  c.odometry = OdometryConfig::Radar();
  c.submap.voxel_size_m = c.odometry.map.min_point_spacing_m;
  return c;
}

Matrix6d FrameIncrementCovariance(const OdometryFrame& frame) {
  if (frame.registered && frame.covariance.allFinite()) return frame.covariance;
  // Unregistered: the motion prior alone carried the frame; 1 m and ~6 deg, 1 sigma.
  Matrix6d wide = Matrix6d::Zero();
  wide.diagonal() << 1.0, 1.0, 1.0, 0.01, 0.01, 0.01;
  return wide;
}

Result<TeachResult> RunTeach(const sensors::Sequence& seq, const TeachConfig& config,
                             const std::function<void(const OdometryProgress&)>& progress) {
  if (config.submap.num_scans < 1) return Error{"teach: submap.num_scans must be >= 1"};
  TeachResult out;
  const map::VertexPolicy policy(config.vertex);
  map::SubmapAccumulator scans(config.submap);
  SE3 T_k0;  // latest vertex relative to the odometry frame
  map::VertexId k = 0;
  bool first_submap_pending = false;
  map::UncertainTransform T_rk{SE3(), Matrix6d::Zero()};  // live frame relative to k
  SE3 T_prev0;
  size_t frame_index = 0;

  auto observer = [&](const OdometryFrame& f, const cloud::PointCloud& scan_r) -> Status {
    const SE3 T_0r = f.T_r0.Inverse();
    scans.AddScan(scan_r, T_0r);
    if (frame_index++ == 0) {
      k = out.graph.AddVertex(map::kTeachRun, f.stamp_us);
      T_k0 = f.T_r0;
      T_prev0 = f.T_r0;
      first_submap_pending = true;
      return Ok{};
    }
    // T_rk <- T_{r,prev} T_{prev,k}, the increment carrying the frame's own covariance.
    T_rk = map::Compose({f.T_r0 * T_prev0.Inverse(), FrameIncrementCovariance(f)}, T_rk);
    T_rk.T = f.T_r0 * T_k0.Inverse();
    T_prev0 = f.T_r0;
    if (first_submap_pending &&
        static_cast<int>(scans.num_scans()) >= config.submap.num_scans) {
      // Vertex 0 has no scans before it: its submap is the first n scans.
      map::Vertex& v0 = out.graph.mutable_vertex(k);
      v0.submap = scans.Build(T_k0.Inverse(), v0.timestamp_us);
      first_submap_pending = false;
    }
    if (!policy.ShouldCreateVertex(T_rk.T)) return Ok{};
    if (first_submap_pending) {  // the first vertex was followed by fewer than n scans
      map::Vertex& v0 = out.graph.mutable_vertex(k);
      v0.submap = scans.Build(T_k0.Inverse(), v0.timestamp_us);
      first_submap_pending = false;
    }
    const map::VertexId next =
        out.graph.AddVertex(map::kTeachRun, f.stamp_us, scans.Build(T_0r, f.stamp_us));
    map::Edge edge;
    edge.from = k;
    edge.to = next;
    edge.kind = map::EdgeKind::kTemporal;
    edge.T_to_from = T_rk.T;
    edge.covariance = 0.5 * (T_rk.covariance + T_rk.covariance.transpose());
    if (Status st = out.graph.AddEdge(edge); !st.ok())
      return Error{seq.Name() + ": teach edge " + std::to_string(k) + " -> " +
                   std::to_string(next) + ": " + st.error().message};
    k = next;
    T_k0 = f.T_r0;
    T_rk = {SE3(), Matrix6d::Zero()};
    return Ok{};
  };

  auto run = RunOdometry(seq, config.odometry, 0, 0, progress, observer);
  if (!run.ok()) return run.error();
  if (first_submap_pending) {
    map::Vertex& v0 = out.graph.mutable_vertex(k);
    v0.submap = scans.Build(T_k0.Inverse(), v0.timestamp_us);
  }
  out.odometry = std::move(*run);
  out.graph.SetSensor({config.odometry.sensor == sensors::Sensor::kLidar ? "lidar" : "radar",
                       out.odometry.T_rs});
  return out;
}

}  // namespace whiteout::runner
