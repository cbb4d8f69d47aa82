#include "apps/runner/teach_runner.h"

#include <deque>
#include <string>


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

namespace {

Matrix6d FrameIncrementCovariance(const OdometryFrame& frame) {
  if (frame.registered && frame.covariance.allFinite()) return frame.covariance;
  // Unregistered: the motion prior alone carried the frame; 1 m and ~6 deg, 1 sigma.
  Matrix6d wide = Matrix6d::Zero();
  wide.diagonal() << 1.0, 1.0, 1.0, 0.01, 0.01, 0.01;
  return wide;
}

}  // namespace

void OdometrySince::Reset(const OdometryFrame& a) {
  T_a0_ = a.T_r0;
  T_prev0_ = a.T_r0;
  T_ra_ = {SE3(), Matrix6d::Zero()};
}

void OdometrySince::Add(const OdometryFrame& f) {
  T_ra_ = map::Compose({f.T_r0 * T_prev0_.Inverse(), FrameIncrementCovariance(f)}, T_ra_);
  T_ra_.T = f.T_r0 * T_a0_.Inverse();  // the mean straight from the odometry, no round-off
  T_prev0_ = f.T_r0;
}

Result<TeachResult> RunTeach(const sensors::Sequence& seq, const TeachConfig& config,
                             const std::function<void(const OdometryProgress&)>& progress) {
  if (config.submap.num_scans < 1) return Error{"teach: submap.num_scans must be >= 1"};
  TeachResult out;
  const map::VertexPolicy policy(config.vertex);
  map::SubmapAccumulator scans(config.submap);
  map::VertexId k = 0;
  OdometrySince since_k;  // T_rk: the live frame relative to the latest vertex k
  bool first_submap_pending = false;
  size_t frame_index = 0;
  // Vertex 0 has no scans before it: its submap is the first n scans (or fewer, if the next
  // vertex or the end comes sooner).
  auto finish_first_submap = [&] {
    if (!first_submap_pending) return;
    map::Vertex& v0 = out.graph.mutable_vertex(k);
    v0.submap = scans.Build(since_k.T_a0().Inverse(), v0.timestamp_us);
    first_submap_pending = false;
  };

  auto observer = [&](const OdometryFrame& f, const cloud::PointCloud& scan_r) -> Status {
    const SE3 T_0r = f.T_r0.Inverse();
    scans.AddScan(scan_r, T_0r);
    if (frame_index++ == 0) {
      k = out.graph.AddVertex(map::kTeachRun, f.stamp_us);
      since_k.Reset(f);
      first_submap_pending = true;
      return Ok{};
    }
    since_k.Add(f);
    if (static_cast<int>(scans.num_scans()) >= config.submap.num_scans) finish_first_submap();
    const map::UncertainTransform& T_rk = since_k.T_ra();
    if (!policy.ShouldCreateVertex(T_rk.T)) return Ok{};
    finish_first_submap();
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
    since_k.Reset(f);
    return Ok{};
  };

  auto run = RunOdometry(seq, config.odometry, 0, 0, progress, observer);
  if (!run.ok()) return run.error();
  finish_first_submap();
  out.odometry = std::move(*run);
  out.graph.SetSensor({config.odometry.sensor == sensors::Sensor::kLidar ? "lidar" : "radar",
                       out.odometry.T_rs});
  return out;
}

}  // namespace whiteout::runner
