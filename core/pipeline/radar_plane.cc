#include "core/pipeline/radar_plane.h"

#include <cmath>

namespace whiteout::pipeline {

cloud::PointCloud FlattenToRadarPlane(const cloud::PointCloud& lidar_submap,
                                      const geometry::SE3& T_vertex_radar,
                                      double max_elevation_rad, double max_normal_z) {
  cloud::PointCloud out;
  out.stamp_us = lidar_submap.stamp_us;
  const geometry::SE3 T_radar_vertex = T_vertex_radar.Inverse();
  const Eigen::Matrix3d C_vs = T_vertex_radar.Rotation().Matrix();
  const Eigen::Matrix3d C_sv = C_vs.transpose();
  for (const cloud::CloudPoint& p : lidar_submap.points) {
    Eigen::Vector3d q = T_radar_vertex * p.position.cast<double>();
    Eigen::Vector3d n = C_sv * p.normal.cast<double>();
    const double range_xy = std::hypot(q.x(), q.y());
    if (range_xy < 1e-3 || std::abs(std::atan2(q.z(), range_xy)) >= max_elevation_rad) continue;
    if (std::abs(n.z()) >= max_normal_z) continue;
    q.z() = 0.0;
    n.z() = 0.0;
    if (n.norm() < 1e-6) continue;
    n.normalize();
    cloud::CloudPoint f = p;
    f.score = 1.0f;  // the lidar planarity says nothing of how the radar sees the surface
    f.position = (T_vertex_radar * q).cast<float>();
    f.normal = (C_vs * n).cast<float>();
    out.points.push_back(f);
  }
  return out;
}

}  // namespace whiteout::pipeline
