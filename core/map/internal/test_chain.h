// Synthetic teach/repeat graphs for core/map's tests.
#pragma once

#include <cmath>
#include <vector>

#include "core/geometry/se3.h"
#include "core/map/pose_graph.h"

namespace whiteout::map::internal {

// Pose in the world of a point `s_m` along an arc of radius `radius_m` starting at the origin
// heading +x (left turn), displaced `lateral_m` to the left of the path.
inline geometry::SE3 ArcPose(double s_m, double radius_m, double lateral_m) {
  const double yaw = s_m / radius_m;
  const double r = radius_m - lateral_m;
  return geometry::SE3(geometry::SO3::RotZ(yaw),
                       Eigen::Vector3d(r * std::sin(yaw), radius_m - r * std::cos(yaw), 0.0));
}

inline geometry::Matrix6d EdgeCovariance(double scale) {
  geometry::Vector6d d;
  d << 0.01, 0.004, 0.002, 1e-5, 1e-5, 4e-5;
  return geometry::Matrix6d(d.asDiagonal()) * scale;
}

// A run of vertices at the given world poses, chained by exact temporal edges
// T_{i+1,i} = T_w(i+1)^-1 T_w(i); returns their ids.
inline std::vector<VertexId> AddRun(PoseGraph* graph, RunId run,
                                    const std::vector<geometry::SE3>& T_world_vertex,
                                    int64_t first_stamp_us) {
  std::vector<VertexId> ids;
  for (size_t i = 0; i < T_world_vertex.size(); ++i) {
    ids.push_back(graph->AddVertex(run, first_stamp_us + static_cast<int64_t>(i) * 1'000'000));
    if (i == 0) continue;
    Edge e;
    e.from = ids[i - 1];
    e.to = ids[i];
    e.kind = EdgeKind::kTemporal;
    e.T_to_from = T_world_vertex[i].Inverse() * T_world_vertex[i - 1];
    e.covariance = EdgeCovariance(1.0 + 0.1 * static_cast<double>(i));
    (void)graph->AddEdge(e);
  }
  return ids;
}

}  // namespace whiteout::map::internal
